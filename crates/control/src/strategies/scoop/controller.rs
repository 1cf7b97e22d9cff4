//! The high-speed scoop as a phase machine ("High-Speed Scooping through Dynamic Manipulation:
//! Model and Practice" (Cha, Lee, Seo), sections III-V).
//!
//! Construct from a validated [`ScoopPlan`], then [`update`](Controller::update) once per
//! tick with the encoder readings and the time in integer nanoseconds (the first tick, or
//! a [`reset`](Controller::reset), starts the scoop). Each tick
//! returns the four motor torques, the arm's reference (position and velocity relative
//! to where it started) and the phase. The controller sees the encoders and its own
//! commands only.

use nalgebra::SVector;
use regrasp_rtloop::Period;

use super::config::ScoopConfig;
use super::error::{Result, ScoopError, finite};
use super::phase::{ArmSegment, ScoopPhase};
use super::plan::ScoopPlan;
use crate::controller::Controller;
use crate::impedance::{Collision, ReflexController, ReflexPhase};

/// The encoder readings of the four motors (rad): thumb m0, m1, finger m0, m1.
pub type Encoders = SVector<f64, 4>;

/// Reference for the arm's vertical motion controller: position (m, relative to the
/// start, z up) and velocity (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmCommand {
    pub position: f64,
    pub velocity: f64,
}

/// One tick's output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoopCommand {
    /// Motor torques (N m), thumb motors 0 and 1 then finger motors 0 and 1.
    pub torque: SVector<f64, 4>,
    /// Which motors hit their torque limit.
    pub saturated: [bool; 4],
    pub arm: ArmCommand,
    pub phase: ScoopPhase,
    /// The collision detected on this tick, if any.
    pub fired: Option<Collision>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScoopController {
    plan: ScoopPlan,
    reflex: ReflexController<4>,
    phase: ScoopPhase,
    t_start: Option<f64>,
    arm: ArmSegment,
    t_collision: Option<f64>,
    lift_target: f64,
    braking: bool,
    t_hold: f64,
}

impl ScoopController {
    pub fn new(plan: ScoopPlan) -> Result<Self> {
        let reflex = ReflexController::new(plan.reflex_config()?)?;
        Ok(Self {
            plan,
            reflex,
            phase: ScoopPhase::Approach,
            t_start: None,
            arm: ArmSegment::constant(0.0, 0.0, 0.0),
            t_collision: None,
            lift_target: 0.0,
            braking: false,
            t_hold: 0.0,
        })
    }

    /// Starts the scoop at `t` (s): the arm starts descending, the detector is armed.
    fn start(&mut self, t: f64) {
        self.t_start = Some(t);
        self.arm = ArmSegment::constant(t, 0.0, -self.plan.config().approach_speed);
        self.reflex.arm();
    }

    fn step(&mut self, t_ns: i64, encoders: &Encoders) -> Result<ScoopCommand> {
        // Seconds once, here: the laws below keep f64 seconds (`t_ns * 1e-9`, as the
        // experiments computed it before the controller took nanoseconds).
        let t = t_ns as f64 * 1e-9;
        let c = *self.plan.config();
        let t_start = match self.t_start {
            Some(t0) => t0,
            None => {
                self.start(t);
                t
            }
        };
        let out = self.reflex.update(t, encoders)?;
        let (z, v) = self.arm.at(t);
        match self.phase {
            ScoopPhase::Approach if out.phase == ReflexPhase::Reflex => {
                self.phase = ScoopPhase::Strike;
                self.t_collision = Some(t);
                self.arm = ArmSegment::ramp(t, z, v, 0.0, c.stop_deceleration);
            }
            ScoopPhase::Approach if t - t_start > c.approach_timeout => {
                self.phase = ScoopPhase::Missed;
                self.arm = ArmSegment::ramp(t, z, v, 0.0, c.stop_deceleration);
            }
            ScoopPhase::Strike if self.t_collision.is_some_and(|tc| t - tc >= c.close_time) => {
                self.phase = ScoopPhase::Lift;
                self.lift_target = z + c.lift_height;
                self.braking = false;
                self.arm = ArmSegment::ramp(t, z, v, c.lift_speed, c.lift_acceleration);
            }
            ScoopPhase::Lift if !self.braking && self.lift_target - z <= v * v / (2.0 * c.lift_acceleration) => {
                // Brake so as to come to rest at the target (within one tick's travel).
                self.braking = true;
                self.arm = ArmSegment::ramp(t, z, v, 0.0, c.lift_acceleration);
            }
            ScoopPhase::Lift if self.braking && v <= 0.0 => {
                self.phase = ScoopPhase::Hold;
                self.t_hold = t;
                self.arm = ArmSegment::constant(t, z, 0.0);
            }
            ScoopPhase::Hold if t - self.t_hold >= c.hold_time => {
                self.phase = ScoopPhase::Done;
            }
            _ => {}
        }
        let (position, velocity) = self.arm.at(t);
        Ok(ScoopCommand {
            torque: out.command.torque,
            saturated: out.command.saturated,
            arm: ArmCommand { position, velocity },
            phase: self.phase,
            fired: out.fired,
        })
    }

    #[inline]
    pub fn plan(&self) -> &ScoopPlan {
        &self.plan
    }
    /// The collision that triggered the reflex, if any.
    #[inline]
    pub fn collision(&self) -> Option<&Collision> {
        self.reflex.collision()
    }
    #[inline]
    pub fn reflex(&self) -> &ReflexController<4> {
        &self.reflex
    }
    /// When the scoop started (s): at the reset, or at the first tick of a controller never reset.
    #[inline]
    pub fn start_time(&self) -> Option<f64> {
        self.t_start
    }
}

impl Controller for ScoopController {
    type Config = ScoopConfig;
    type Measurements = Encoders;
    type Command = ScoopCommand;
    type Phase = ScoopPhase;
    type Error = ScoopError;

    fn config(&self) -> &ScoopConfig {
        self.plan.config()
    }
    /// Starts the scoop at `t_ns` with the gripper in its approach configuration: the arm
    /// starts descending, the detector is armed. A controller never reset starts at its
    /// first update.
    fn reset(&mut self, t_ns: i64, encoders: &Encoders) -> Result<()> {
        for (i, name) in ["encoders[0]", "encoders[1]", "encoders[2]", "encoders[3]"].into_iter().enumerate() {
            finite(name, encoders[i])?;
        }
        self.reflex.reset();
        self.phase = ScoopPhase::Approach;
        self.t_collision = None;
        self.lift_target = 0.0;
        self.braking = false;
        self.t_hold = 0.0;
        self.start(t_ns as f64 * 1e-9);
        Ok(())
    }
    /// The command for the encoder readings `encoders` (rad, thumb m0, m1, finger m0, m1)
    /// sampled at `t_ns` (the loop's clock). `t_ns` must increase from tick to tick; the
    /// reflex filters over the measured `dt` (from `t_ns`), `period.elapsed_ns` in a loop.
    /// The first tick of a controller never reset starts the scoop. A refused tick (an
    /// error) leaves the controller as it was before the call: the velocity estimate keeps
    /// the last accepted encoders, not a glitch.
    fn update(&mut self, t_ns: i64, _period: Period, encoders: &Encoders) -> Result<ScoopCommand> {
        let before = *self;
        let out = self.step(t_ns, encoders);
        if out.is_err() {
            *self = before;
        }
        out
    }
    fn phase(&self) -> ScoopPhase {
        self.phase
    }
}
