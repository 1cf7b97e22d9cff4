//! Stiffness scheduling with a bound on how fast gains may change.
//!
//! A schedule holds the gains in force and the gains it is heading to. Each tick it
//! moves every stiffness and damping toward its target by at most `rate * dt`, so that
//! a "step" of the gains (the reflex of "High-Speed Scooping through Dynamic Manipulation: Model
//! and Practice" (Cha, Lee, Seo), section IV-B) is a ramp whose slope
//! the user bounds; an infinite rate makes it a true step.

use nalgebra::SVector;

use super::error::{Element, Result, each, non_negative, positive_or_inf};
use super::gains::JointGains;

/// Largest rate of change of stiffness (N m/rad per s) and damping (N m s/rad per s)
/// per joint; `+inf` removes the bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainRateLimit<const N: usize> {
    stiffness_rate: SVector<f64, N>,
    damping_rate: SVector<f64, N>,
}

impl<const N: usize> GainRateLimit<N> {
    pub fn new(stiffness_rate: SVector<f64, N>, damping_rate: SVector<f64, N>) -> Result<Self> {
        each("max_stiffness_rate", &stiffness_rate, positive_or_inf)?;
        each("max_damping_rate", &damping_rate, positive_or_inf)?;
        Ok(Self { stiffness_rate, damping_rate })
    }

    /// The same bound on every joint.
    pub fn uniform(stiffness_rate: f64, damping_rate: f64) -> Result<Self> {
        positive_or_inf("max_stiffness_rate", Element(None), stiffness_rate)?;
        positive_or_inf("max_damping_rate", Element(None), damping_rate)?;
        Self::new(SVector::repeat(stiffness_rate), SVector::repeat(damping_rate))
    }

    /// No bound: gain changes take effect at once.
    pub fn unbounded() -> Self {
        Self { stiffness_rate: SVector::repeat(f64::INFINITY), damping_rate: SVector::repeat(f64::INFINITY) }
    }

    #[inline]
    pub fn stiffness_rate(&self) -> &SVector<f64, N> {
        &self.stiffness_rate
    }

    #[inline]
    pub fn damping_rate(&self) -> &SVector<f64, N> {
        &self.damping_rate
    }
}

/// The gains in force, the gains scheduled next, and the bound between them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessSchedule<const N: usize> {
    current: JointGains<N>,
    target: JointGains<N>,
    limit: GainRateLimit<N>,
}

impl<const N: usize> StiffnessSchedule<N> {
    /// A schedule resting at `gains`.
    pub fn new(gains: JointGains<N>, limit: GainRateLimit<N>) -> Self {
        Self { current: gains, target: gains, limit }
    }

    /// Head for `gains`, at the bounded rate.
    #[inline]
    pub fn set_target(&mut self, gains: JointGains<N>) {
        self.target = gains;
    }

    /// Put `gains` in force at once (at reset, before the loop runs).
    #[inline]
    pub fn jump_to(&mut self, gains: JointGains<N>) {
        self.current = gains;
        self.target = gains;
    }

    /// Move the gains in force toward the target over `dt` seconds (`dt >= 0`).
    pub fn advance(&mut self, dt: f64) -> Result<&JointGains<N>> {
        non_negative("dt", Element(None), dt)?;
        let k = step_toward(self.current.stiffness(), self.target.stiffness(), self.limit.stiffness_rate(), dt);
        let d = step_toward(self.current.damping(), self.target.damping(), self.limit.damping_rate(), dt);
        self.current = JointGains::from_valid(k, d);
        Ok(&self.current)
    }

    #[inline]
    pub fn current(&self) -> &JointGains<N> {
        &self.current
    }

    #[inline]
    pub fn target(&self) -> &JointGains<N> {
        &self.target
    }

    #[inline]
    pub fn limit(&self) -> &GainRateLimit<N> {
        &self.limit
    }

    /// Whether the gains in force have reached the target.
    pub fn settled(&self) -> bool {
        self.current == self.target
    }
}

/// Each element of `from` moved toward `to` by at most `rate * dt`, landing exactly on
/// `to` when within reach (so that the schedule settles to the target bit for bit).
fn step_toward<const N: usize>(
    from: &SVector<f64, N>,
    to: &SVector<f64, N>,
    rate: &SVector<f64, N>,
    dt: f64,
) -> SVector<f64, N> {
    let mut out = *from;
    for i in 0..N {
        let gap = to[i] - from[i];
        let reach = rate[i] * dt; // inf * 0 is NaN: treat an unbounded rate as reaching
        out[i] = if rate[i].is_infinite() || gap.abs() <= reach { to[i] } else { from[i] + reach.copysign(gap) };
    }
    out
}
