//! The joint-space impedance law with torque limits and a rate-bounded stiffness
//! schedule:
//!
//! `tau = sat( K (q* - q) + D (qd* - qd) + tau_ff )`, saturated per joint at
//! `+-torque_limit`, with `K`, `D` the gains in force (see [`StiffnessSchedule`]).

use nalgebra::SVector;

use super::error::{Element, ImpedanceError, Result, each, finite, positive_or_inf};
use super::gains::JointGains;
use super::schedule::{GainRateLimit, StiffnessSchedule};

/// Desired joint position (rad), velocity (rad/s) and feedforward torque (N m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint<const N: usize> {
    position: SVector<f64, N>,
    velocity: SVector<f64, N>,
    feedforward: SVector<f64, N>,
}

impl<const N: usize> Setpoint<N> {
    /// A setpoint with every element finite.
    pub fn new(position: SVector<f64, N>, velocity: SVector<f64, N>, feedforward: SVector<f64, N>) -> Result<Self> {
        each("setpoint position", &position, finite)?;
        each("setpoint velocity", &velocity, finite)?;
        each("feedforward torque", &feedforward, finite)?;
        Ok(Self { position, velocity, feedforward })
    }

    /// Hold `position` at rest with no feedforward.
    pub fn hold(position: SVector<f64, N>) -> Result<Self> {
        Self::new(position, SVector::zeros(), SVector::zeros())
    }

    #[inline]
    pub fn position(&self) -> &SVector<f64, N> {
        &self.position
    }
    #[inline]
    pub fn velocity(&self) -> &SVector<f64, N> {
        &self.velocity
    }
    #[inline]
    pub fn feedforward(&self) -> &SVector<f64, N> {
        &self.feedforward
    }
}

/// The fixed part of an impedance law: torque limits and the gain rate bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceConfig<const N: usize> {
    torque_limit: SVector<f64, N>,
    rate_limit: GainRateLimit<N>,
}

impl<const N: usize> ImpedanceConfig<N> {
    /// `torque_limit` per joint (N m, `> 0`; `+inf` for none).
    pub fn new(torque_limit: SVector<f64, N>, rate_limit: GainRateLimit<N>) -> Result<Self> {
        each("torque_limit", &torque_limit, positive_or_inf)?;
        Ok(Self { torque_limit, rate_limit })
    }

    #[inline]
    pub fn torque_limit(&self) -> &SVector<f64, N> {
        &self.torque_limit
    }
    #[inline]
    pub fn rate_limit(&self) -> &GainRateLimit<N> {
        &self.rate_limit
    }
}

/// One tick's command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceOutput<const N: usize> {
    /// Torque to apply (N m), within the limits.
    pub torque: SVector<f64, N>,
    /// Which joints were clipped at their torque limit.
    pub saturated: [bool; N],
    /// The gains used for this command.
    pub gains: JointGains<N>,
}

/// `K (q* - q) + D (qd* - qd) + tau_ff` before saturation: the law itself, for tests and
/// for anyone who wants the unclipped value.
#[inline]
pub fn impedance_torque<const N: usize>(
    gains: &JointGains<N>,
    setpoint: &Setpoint<N>,
    position: &SVector<f64, N>,
    velocity: &SVector<f64, N>,
) -> SVector<f64, N> {
    gains.stiffness().component_mul(&(setpoint.position() - position))
        + gains.damping().component_mul(&(setpoint.velocity() - velocity))
        + setpoint.feedforward()
}

/// A joint-space impedance controller: construct, [`reset`](Self::reset), then
/// [`update`](Self::update) once per tick. Setting the setpoint and the gains is
/// separate from computing the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceLaw<const N: usize> {
    config: ImpedanceConfig<N>,
    schedule: StiffnessSchedule<N>,
    setpoint: Setpoint<N>,
    last_t: Option<f64>,
}

impl<const N: usize> ImpedanceLaw<N> {
    pub fn new(config: ImpedanceConfig<N>, gains: JointGains<N>, setpoint: Setpoint<N>) -> Self {
        Self { config, schedule: StiffnessSchedule::new(gains, config.rate_limit), setpoint, last_t: None }
    }

    /// Start over with `gains` in force (no ramp) and `setpoint`; the next update is the
    /// first tick.
    pub fn reset(&mut self, gains: JointGains<N>, setpoint: Setpoint<N>) {
        self.schedule.jump_to(gains);
        self.setpoint = setpoint;
        self.last_t = None;
    }

    /// Command a new setpoint from the next tick on.
    #[inline]
    pub fn set_setpoint(&mut self, setpoint: Setpoint<N>) {
        self.setpoint = setpoint;
    }

    /// Schedule new gains; they are reached at the configured rate bound.
    #[inline]
    pub fn set_target_gains(&mut self, gains: JointGains<N>) {
        self.schedule.set_target(gains);
    }

    /// The command at time `t` (s) for measured joint positions `q` (rad) and velocities
    /// `qd` (rad/s). The period used by the gain ramp is the measured `t - t_previous`
    /// (zero on the first tick after a reset); `t` must increase strictly.
    pub fn update(&mut self, t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Result<ImpedanceOutput<N>> {
        finite("t", Element(None), t)?;
        each("joint position", q, finite)?;
        each("joint velocity", qd, finite)?;
        let dt = match self.last_t {
            Some(previous) if t <= previous => return Err(ImpedanceError::TimeNotIncreasing { t, previous }),
            Some(previous) => t - previous,
            None => 0.0,
        };
        let gains = *self.schedule.advance(dt)?;
        self.last_t = Some(t);
        let raw = impedance_torque(&gains, &self.setpoint, q, qd);
        let limit = self.config.torque_limit();
        let mut torque = raw;
        let mut saturated = [false; N];
        for i in 0..N {
            if raw[i].abs() > limit[i] {
                torque[i] = limit[i].copysign(raw[i]);
                saturated[i] = true;
            }
        }
        Ok(ImpedanceOutput { torque, saturated, gains })
    }

    #[inline]
    pub fn config(&self) -> &ImpedanceConfig<N> {
        &self.config
    }
    #[inline]
    pub fn setpoint(&self) -> &Setpoint<N> {
        &self.setpoint
    }
    #[inline]
    pub fn gains(&self) -> &JointGains<N> {
        self.schedule.current()
    }
    #[inline]
    pub fn schedule(&self) -> &StiffnessSchedule<N> {
        &self.schedule
    }
}
