//! The high-speed scoop as a phase machine (seed 004, sections III-V).
//!
//! Construct from a validated [`ScoopPlan`], [`reset`](ScoopController::reset), then
//! [`update`](ScoopController::update) once per tick with the encoder readings. Each tick
//! returns the four motor torques, the arm's reference (position and velocity relative
//! to where it started) and the phase. The controller sees the encoders and its own
//! commands only.

use nalgebra::SVector;

use super::error::{Result, finite};
use super::phase::{ArmSegment, ScoopPhase};
use super::plan::ScoopPlan;
use crate::impedance::{Collision, ReflexController, ReflexPhase};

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
        let mut controller = Self {
            plan,
            reflex,
            phase: ScoopPhase::Approach,
            t_start: None,
            arm: ArmSegment::constant(0.0, 0.0, 0.0),
            t_collision: None,
            lift_target: 0.0,
            braking: false,
            t_hold: 0.0,
        };
        controller.reset();
        Ok(controller)
    }

    /// Ready for a new scoop; the next update is its first tick (its time is the start).
    pub fn reset(&mut self) {
        self.reflex.reset();
        self.phase = ScoopPhase::Approach;
        self.t_start = None;
        self.t_collision = None;
        self.lift_target = 0.0;
        self.braking = false;
        self.t_hold = 0.0;
    }

    /// The command for the encoder readings `encoders` (rad, thumb m0, m1, finger m0, m1)
    /// sampled at `t` (s). `t` must increase from tick to tick; the period is measured.
    pub fn update(&mut self, t: f64, encoders: &SVector<f64, 4>) -> Result<ScoopCommand> {
        finite("t", t)?;
        let c = *self.plan.config();
        let t_start = match self.t_start {
            Some(t0) => t0,
            None => {
                self.t_start = Some(t);
                self.arm = ArmSegment::constant(t, 0.0, -c.approach_speed);
                self.reflex.arm();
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
    #[inline]
    pub fn phase(&self) -> ScoopPhase {
        self.phase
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
    /// Time of the first tick since the reset, if it has run.
    #[inline]
    pub fn start_time(&self) -> Option<f64> {
        self.t_start
    }
}
