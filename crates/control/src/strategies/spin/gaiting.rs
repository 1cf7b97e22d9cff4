//! Finger gaiting, the paper's baseline ("Nonprehensile Manipulation for Rapid Object
//! Spinning via Multisensory Learning from Demonstration", section 5.2, Table 3): the disk
//! is turned by repeated force-closure steps of at most `max_step`, the fingers opening
//! and moving back between them. The camera measures the disk at rest after each step,
//! and the next step is the measured remainder (clamped), until it is below the
//! tolerance; then the fingers close and hold the disk.
//!
//! Each tip follows a path in polar coordinates about the disk's centre (radius, angle
//! `beta`, see [`SpinHand::pose`]), blended smoothly between the phases' end points and
//! turned into joint references by closed-form inverse kinematics every tick.

use nalgebra::Vector4;
use regrasp_rtloop::Period;

use super::config::GaitingConfig;
use super::controller::{check_joints, restart, target_in_turn};
use super::disk_tracker::DiskTracker;
use super::error::{Result, SpinError};
use super::hand::SpinHand;
use super::measurements::SpinMeasurements;
use super::pd::JointPd;
use super::phase::GaitingPhase;
use crate::controller::Controller;
use crate::error::{ControlError, in_range, positive};

/// One tick's output of the gaiting controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitingCommand {
    pub torque: Vector4<f64>,
    pub saturated: [bool; 4],
    pub reference: Vector4<f64>,
    pub phase: GaitingPhase,
    /// Turns commanded so far.
    pub steps: u32,
}

/// A tip path segment: from (radius, beta) to (radius, beta) over `duration` s from `t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    t0: f64,
    duration: f64,
    from: (f64, f64),
    to: (f64, f64),
}

impl Segment {
    fn at(&self, t: f64) -> (f64, f64) {
        let u = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let w = u * u * (3.0 - 2.0 * u);
        (self.from.0 + w * (self.to.0 - self.from.0), self.from.1 + w * (self.to.1 - self.from.1))
    }
    fn done(&self, t: f64) -> bool {
        t - self.t0 >= self.duration
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct GaitingController {
    config: GaitingConfig,
    hand: SpinHand,
    pd: JointPd,
    tracker: DiskTracker,
    phase: GaitingPhase,
    segment: Segment,
    step: f64,
    steps: u32,
    measured_sum: f64,
    measured_count: u32,
    holding: bool,
    started: bool,
    t_last: Option<i64>,
    previous_reference: Option<(f64, Vector4<f64>)>,
    reference: Vector4<f64>,
}

impl GaitingController {
    pub fn new(config: GaitingConfig) -> Result<Self> {
        let hand = SpinHand::new(config.hand)?;
        let pd = JointPd::new(config.gains)?;
        target_in_turn("target", config.target)?;
        in_range("max_step", config.max_step, 1e-3, 1.0, "in [0.001, 1] rad")?;
        in_range("turn_ratio", config.turn_ratio, 0.1, 10.0, "in [0.1, 10]")?;
        in_range("tolerance", config.tolerance, 1e-5, 0.5, "in [1e-5, 0.5] rad")?;
        in_range("grip_force", config.grip_force, 0.0, 100.0, "in [0, 100] N")?;
        in_range("open_clearance", config.open_clearance, 0.0, 0.1, "in [0, 0.1] m")?;
        in_range("squeeze", config.squeeze, 0.0, config.hand.tip_radius, "in [0, tip_radius] m")?;
        for (name, v) in [
            ("reposition_time", config.reposition_time),
            ("close_time", config.close_time),
            ("turn_time", config.turn_time),
            ("open_time", config.open_time),
            ("measure_time", config.measure_time),
        ] {
            positive(name, v)?;
        }
        // Every pose of a turn must be reachable: check both ends of the largest one.
        let open = hand.contact_radius() + config.open_clearance;
        let grip = hand.contact_radius() - config.squeeze;
        for beta in [config.max_step / config.turn_ratio / 2.0, -config.max_step / config.turn_ratio / 2.0] {
            hand.pose(open, beta)?;
            hand.pose(grip, beta)?;
        }
        let rest = (open, 0.0);
        let reference = hand.pose(open, 0.0)?;
        Ok(Self {
            config,
            hand,
            pd,
            tracker: DiskTracker::default(),
            phase: GaitingPhase::Measure,
            segment: Segment { t0: 0.0, duration: config.measure_time, from: rest, to: rest },
            step: 0.0,
            steps: 0,
            measured_sum: 0.0,
            measured_count: 0,
            holding: false,
            started: false,
            t_last: None,
            previous_reference: None,
            reference,
        })
    }

    #[inline]
    pub fn hand(&self) -> &SpinHand {
        &self.hand
    }
    #[inline]
    pub fn steps(&self) -> u32 {
        self.steps
    }

    fn radii(&self) -> (f64, f64) {
        let r = self.hand.contact_radius();
        (r + self.config.open_clearance, r - self.config.squeeze)
    }

    fn advance(&mut self, t: f64, new_frame: bool) {
        let (open, grip) = self.radii();
        let c = self.config;
        let here = self.segment.to;
        let holding = self.holding;
        let next = |duration: f64, to: (f64, f64)| Segment { t0: t, duration, from: here, to };
        // The tips' arc that turns the disk by `step` (rolling tips turn it further than their arc).
        let arc = self.step / c.turn_ratio;
        match self.phase {
            GaitingPhase::Measure => {
                // Frames from the second half of the wait, when the disk has settled.
                let settled = new_frame && t - self.segment.t0 >= 0.5 * self.segment.duration;
                if let Some((_, phi)) = self.tracker.newest().filter(|_| settled) {
                    self.measured_sum += phi;
                    self.measured_count += 1;
                }
                if self.segment.done(t) && self.measured_count > 0 {
                    let phi = self.measured_sum / self.measured_count as f64;
                    self.measured_sum = 0.0;
                    self.measured_count = 0;
                    let remaining = c.target - phi;
                    if remaining.abs() < c.tolerance || self.steps >= c.max_steps {
                        self.phase = GaitingPhase::Hold;
                        self.holding = true;
                        self.segment = next(c.close_time, (grip, here.1));
                    } else {
                        self.step = remaining.clamp(-c.max_step, c.max_step);
                        let arc = self.step / c.turn_ratio;
                        if holding {
                            self.phase = GaitingPhase::Open;
                            self.holding = false;
                            self.segment = next(c.open_time, (open, here.1));
                        } else {
                            self.phase = GaitingPhase::Reposition;
                            self.segment = next(c.reposition_time, (open, arc / 2.0));
                        }
                    }
                }
            }
            GaitingPhase::Open if self.segment.done(t) => {
                self.phase = GaitingPhase::Reposition;
                self.segment = next(c.reposition_time, (open, arc / 2.0));
            }
            GaitingPhase::Reposition if self.segment.done(t) => {
                self.phase = GaitingPhase::Close;
                self.holding = true;
                self.segment = next(c.close_time, (grip, here.1));
            }
            GaitingPhase::Close if self.segment.done(t) => {
                self.phase = GaitingPhase::Turn;
                self.steps += 1;
                self.segment = next(c.turn_time, (grip, here.1 - arc));
            }
            GaitingPhase::Turn if self.segment.done(t) => {
                // Measure while the force-closure grasp holds the disk still.
                self.phase = GaitingPhase::Measure;
                self.segment = next(c.measure_time, here);
            }
            _ => {}
        }
    }

    fn step_tick(&mut self, t_ns: i64, m: &SpinMeasurements) -> Result<GaitingCommand> {
        if let Some(previous_ns) = self.t_last.filter(|p| t_ns <= *p) {
            return Err(ControlError::NonMonotonicTime { t_ns, previous_ns }.into());
        }
        check_joints(m)?;
        let t = t_ns as f64 * 1e-9;
        if !self.started {
            self.reset(t_ns, m)?;
        }
        self.t_last = Some(t_ns);
        let q = m.joints;
        self.pd.observe(t, &q);
        let new_frame = self.tracker.observe(m.camera.as_ref())?;
        if self.phase != GaitingPhase::Fault {
            self.advance(t, new_frame);
        }
        let (theta_d, grip) = if self.phase == GaitingPhase::Fault {
            (self.reference, 0.0)
        } else {
            let (radius, beta) = self.segment.at(t);
            let grip = if self.holding { self.config.grip_force } else { 0.0 };
            (self.hand.pose(radius, beta)?, grip)
        };
        let rate_d = match self.previous_reference {
            Some((tp, qp)) if t > tp && self.phase != GaitingPhase::Fault => (theta_d - qp) / (t - tp),
            _ => Vector4::zeros(),
        };
        self.previous_reference = Some((t, theta_d));
        self.reference = theta_d;
        let feedforward = self.hand.feedforward(&q, &[0.0, 0.0], grip)?;
        let (torque, saturated) = self.pd.torque(&q, &theta_d, &rate_d, &feedforward)?;
        Ok(GaitingCommand { torque, saturated, reference: theta_d, phase: self.phase, steps: self.steps })
    }
}

impl Controller for GaitingController {
    type Config = GaitingConfig;
    type Measurements = SpinMeasurements;
    type Command = GaitingCommand;
    type Phase = GaitingPhase;
    type Error = SpinError;

    fn config(&self) -> &GaitingConfig {
        &self.config
    }
    /// Starts the gait at `t_ns` from the joints `m.joints`: the fingers open, measuring.
    fn reset(&mut self, t_ns: i64, m: &SpinMeasurements) -> Result<()> {
        let t = restart(&mut self.pd, &mut self.tracker, t_ns, m)?;
        let rest = (self.radii().0, 0.0);
        self.phase = GaitingPhase::Measure;
        self.segment = Segment { t0: t, duration: self.config.measure_time, from: rest, to: rest };
        self.steps = 0;
        self.measured_sum = 0.0;
        self.measured_count = 0;
        self.holding = false;
        self.started = true;
        self.t_last = None;
        self.previous_reference = None;
        Ok(())
    }
    /// One tick at `t_ns` (strictly increasing); the first of a controller never reset
    /// starts the gait. An unusable measurement is an error and leaves the controller in
    /// [`GaitingPhase::Fault`].
    fn update(&mut self, t_ns: i64, _period: Period, m: &SpinMeasurements) -> Result<GaitingCommand> {
        self.step_tick(t_ns, m).inspect_err(|_| self.phase = GaitingPhase::Fault)
    }
    fn phase(&self) -> GaitingPhase {
        self.phase
    }
}
