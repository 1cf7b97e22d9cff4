//! The one error type of the control crate. Variants name the quantity and its value and
//! never allocate, so they can be returned from inside a control tick.

use regrasp_kinematics::KinematicsError;

/// Why a controller could not be built or could not compute a command.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// A configuration value is outside its allowed range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidConfig { name: &'static str, value: f64, requirement: &'static str },
    /// A measurement is NaN or infinite.
    #[error("measurement {name} must be finite, got {value}")]
    NonFiniteMeasurement { name: &'static str, value: f64 },
    /// Time went backwards or did not advance between two updates.
    #[error("update time must increase: got t = {t_ns} ns after {previous_ns} ns")]
    NonMonotonicTime { t_ns: i64, previous_ns: i64 },
    /// A kinematic computation failed.
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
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
