//! The reflex of "High-Speed Scooping through Dynamic Manipulation: Model and Practice" (Cha, Lee,
//! Seo), section IV-B: approach with low gains holding a setpoint;
//! on a detected collision command the goal configuration with step-increased gains
//! (stepped at the law's rate bound).

use nalgebra::SVector;

use super::collision::{Collision, CollisionConfig, CollisionDetector};
use super::error::Result;
use super::gains::JointGains;
use super::law::{ImpedanceConfig, ImpedanceLaw, ImpedanceOutput, Setpoint};
use super::velocity::VelocityEstimator;

/// Everything the reflex needs, validated piece by piece.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReflexConfig<const N: usize> {
    pub impedance: ImpedanceConfig<N>,
    pub collision: CollisionConfig<N>,
    /// Low-pass time constant of the velocity estimate (s).
    pub velocity_time_constant: f64,
    /// Setpoint and gains held while approaching.
    pub approach: Setpoint<N>,
    pub approach_gains: JointGains<N>,
    /// Setpoint and gains commanded on collision.
    pub goal: Setpoint<N>,
    pub reflex_gains: JointGains<N>,
}

/// Before or after the collision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ReflexPhase {
    Approach,
    Reflex,
}

/// One tick of the reflex controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReflexOutput<const N: usize> {
    pub command: ImpedanceOutput<N>,
    pub phase: ReflexPhase,
    /// The joint velocity estimate used (rad/s).
    pub velocity: SVector<f64, N>,
    /// The collision detected on this very tick, if any.
    pub fired: Option<Collision>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReflexController<const N: usize> {
    config: ReflexConfig<N>,
    law: ImpedanceLaw<N>,
    detector: CollisionDetector<N>,
    velocity: VelocityEstimator<N>,
    phase: ReflexPhase,
    last_effort: SVector<f64, N>,
}

impl<const N: usize> ReflexController<N> {
    pub fn new(config: ReflexConfig<N>) -> Result<Self> {
        let velocity = VelocityEstimator::new(config.velocity_time_constant)?;
        Ok(Self {
            config,
            law: ImpedanceLaw::new(config.impedance, config.approach_gains, config.approach),
            detector: CollisionDetector::new(config.collision),
            velocity,
            phase: ReflexPhase::Approach,
            last_effort: SVector::zeros(),
        })
    }

    /// Back to the approach: approach setpoint and gains in force, detector disarmed.
    pub fn reset(&mut self) {
        self.law.reset(self.config.approach_gains, self.config.approach);
        self.detector.disarm();
        self.velocity.reset();
        self.phase = ReflexPhase::Approach;
        self.last_effort = SVector::zeros();
    }

    /// Start watching for the collision; the next sample is the baseline.
    pub fn arm(&mut self) {
        self.detector.arm();
    }

    /// Trigger the reflex without a detected collision (a timeout, say).
    pub fn trigger(&mut self) {
        self.detector.disarm();
        self.enter_reflex();
    }

    fn enter_reflex(&mut self) {
        self.phase = ReflexPhase::Reflex;
        self.law.set_setpoint(self.config.goal);
        self.law.set_target_gains(self.config.reflex_gains);
    }

    /// The command for encoder positions `q` (rad) sampled at `t` (s). Collision
    /// detection sees the encoders and the effort the drive applied since the last tick
    /// (the previous command); a collision switches setpoint and gains on this tick.
    /// A refused sample (an error) leaves the controller as it was before the call.
    pub fn update(&mut self, t: f64, q: &SVector<f64, N>) -> Result<ReflexOutput<N>> {
        let before = *self;
        let out = self.step(t, q);
        if out.is_err() {
            *self = before;
        }
        out
    }

    fn step(&mut self, t: f64, q: &SVector<f64, N>) -> Result<ReflexOutput<N>> {
        let qd = self.velocity.update(t, q)?;
        let mut fired = None;
        if self.phase == ReflexPhase::Approach {
            fired = self.detector.update(t, q, &self.last_effort)?;
            if fired.is_some() {
                self.enter_reflex();
            }
        }
        let command = self.law.update(t, q, &qd)?;
        self.last_effort = command.torque;
        Ok(ReflexOutput { command, phase: self.phase, velocity: qd, fired })
    }

    #[inline]
    pub fn phase(&self) -> ReflexPhase {
        self.phase
    }
    #[inline]
    pub fn collision(&self) -> Option<&Collision> {
        self.detector.detected()
    }
    #[inline]
    pub fn law(&self) -> &ImpedanceLaw<N> {
        &self.law
    }
    /// The joint velocity estimate of the last tick (rad/s).
    #[inline]
    pub fn velocity_estimate(&self) -> &SVector<f64, N> {
        self.velocity.estimate()
    }
    #[inline]
    pub fn config(&self) -> &ReflexConfig<N> {
        &self.config
    }
}
