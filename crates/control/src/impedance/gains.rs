//! Joint stiffness and damping.

use nalgebra::SVector;

use super::error::{Result, each, non_negative};

/// Diagonal joint-space impedance: stiffness `K` (N m/rad) and damping `D` (N m s/rad),
/// each finite and non-negative (checked at construction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointGains<const N: usize> {
    stiffness: SVector<f64, N>,
    damping: SVector<f64, N>,
}

impl<const N: usize> JointGains<N> {
    /// Gains from stiffness and damping per joint.
    pub fn new(stiffness: SVector<f64, N>, damping: SVector<f64, N>) -> Result<Self> {
        each("stiffness", &stiffness, non_negative)?;
        each("damping", &damping, non_negative)?;
        Ok(Self { stiffness, damping })
    }

    /// The impedance a position-velocity cascade realises (the loop of common
    /// direct-drive motor drives, integrator off): velocity setpoint
    /// `kp (q* - q) + qd*`, torque `kv (velocity setpoint - qd)`, i.e. `K = kv kp`,
    /// `D = kv`. `position_gain` is `kp` (1/s), `velocity_gain` is `kv` (N m s/rad).
    pub fn from_cascade(position_gain: SVector<f64, N>, velocity_gain: SVector<f64, N>) -> Result<Self> {
        each("position_gain", &position_gain, non_negative)?;
        each("velocity_gain", &velocity_gain, non_negative)?;
        Ok(Self { stiffness: position_gain.component_mul(&velocity_gain), damping: velocity_gain })
    }

    /// Zero stiffness and damping (a limp joint).
    pub fn zero() -> Self {
        Self { stiffness: SVector::zeros(), damping: SVector::zeros() }
    }

    #[inline]
    pub fn stiffness(&self) -> &SVector<f64, N> {
        &self.stiffness
    }

    #[inline]
    pub fn damping(&self) -> &SVector<f64, N> {
        &self.damping
    }

    /// Only for gains already known to be valid (the rate limiter's intermediate values,
    /// which lie between two valid gains).
    #[inline]
    pub(crate) fn from_valid(stiffness: SVector<f64, N>, damping: SVector<f64, N>) -> Self {
        Self { stiffness, damping }
    }
}
