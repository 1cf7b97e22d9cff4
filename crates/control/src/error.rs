//! The one error type of the control crate: every fallible call of a [`Controller`](crate::Controller)
//! returns it. Its own variants are the checks every strategy shares
//! (a config value out of range, a non-finite measurement, time that does not increase);
//! the errors of the modules (kinematics, chain, dynamics, impedance, scoop, throw-catch)
//! are wrapped by `From`, so `?` carries them up unchanged. Variants name the quantity
//! and its value, and none that a tick returns allocates.

use regrasp_kinematics::KinematicsError;
use regrasp_kinematics::serial_chain::ChainError;

use crate::dtw::DtwError;
use crate::dynamics::DynamicsError;
use crate::impedance::ImpedanceError;
use crate::strategies::fourfinger::FourFingerError;
use crate::strategies::scoop::ScoopError;
use crate::strategies::spin::SpinError;
use crate::strategies::throwcatch::ThrowCatchError;

/// Why a controller could not be built or could not compute a command.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A configuration value is outside its allowed range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidConfig { name: &'static str, value: f64, requirement: &'static str },
    /// A per-joint list has fewer entries than the chain has joints.
    #[error("{name} must have one entry per joint ({expected}), got {got}")]
    WrongLength { name: &'static str, expected: usize, got: usize },
    /// A quaternion that must be a rotation is not of unit norm.
    #[error("{name} must have unit norm (w, x, y, z), got norm {norm}")]
    NotUnitQuaternion { name: &'static str, norm: f64 },
    /// A measurement is NaN or infinite.
    #[error("measurement {name} must be finite, got {value}")]
    NonFiniteMeasurement { name: &'static str, value: f64 },
    /// Finite measurements so large that the law overflows (a joint angle of 1e305 rad
    /// makes an infinite velocity estimate): the controller faults instead of commanding.
    #[error("commanded {name}[{index}] overflows to {value}: the measurements are too large (the controller faulted)")]
    NonFiniteCommand { name: &'static str, index: usize, value: f64 },
    /// Time went backwards or did not advance between two updates.
    #[error("update time must increase: got t = {t_ns} ns after {previous_ns} ns")]
    NonMonotonicTime { t_ns: i64, previous_ns: i64 },
    /// A kinematic computation failed.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// From a serial chain: a NaN state, an unusable model value, IK that did not converge.
    #[error(transparent)]
    Chain(#[from] ChainError),
    /// From the dynamics or the computed-torque law.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// From the impedance law, the collision detector or the velocity estimate.
    #[error(transparent)]
    Impedance(#[from] ImpedanceError),
    /// From the scoop strategy: its geometry, its plan, its reach.
    #[error(transparent)]
    Scoop(#[from] ScoopError),
    /// From the four-finger regrasp strategy: its config, hand and grasps.
    #[error(transparent)]
    FourFinger(#[from] FourFingerError),
    /// From the throw-and-catch strategy: its planner and its trajectories.
    #[error(transparent)]
    ThrowCatch(#[from] ThrowCatchError),
    /// From the spin strategy: its learned profile.
    #[error(transparent)]
    Spin(#[from] SpinError),
    /// From the alignment of demonstrations.
    #[error(transparent)]
    Dtw(#[from] DtwError),
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, ControlError>;

/// `value` if finite and within `[min, max]`, else an [`ControlError::InvalidConfig`].
#[inline]
pub fn in_range(name: &'static str, value: f64, min: f64, max: f64, requirement: &'static str) -> Result<f64> {
    if value.is_finite() && value >= min && value <= max {
        Ok(value)
    } else {
        Err(ControlError::InvalidConfig { name, value, requirement })
    }
}

/// `value` if finite and strictly positive.
#[inline]
pub fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ControlError::InvalidConfig { name, value, requirement: "finite and > 0" })
    }
}

/// `value` if finite and >= 0.
#[inline]
pub fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ControlError::InvalidConfig { name, value, requirement: "finite and >= 0" })
    }
}

/// A measurement that must be finite.
#[inline]
pub fn measured(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(ControlError::NonFiniteMeasurement { name, value }) }
}
