//! The error type of the scoop strategy.

use crate::error::{ErrorKind, StrategyError};
use crate::impedance::ImpedanceError;

/// Why a scoop configuration, kinematic query or tick could not give a result. Every
/// variant names the quantity and its value; none allocates.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ScoopError {
    /// An error of the impedance law, collision detector or velocity estimate.
    #[error(transparent)]
    Impedance(#[from] ImpedanceError),
    /// A parameter is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite { name: &'static str, value: f64 },
    /// A parameter is finite but outside its allowed range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidParameter { name: &'static str, value: f64, requirement: &'static str },
    /// A tip target lies outside the annulus the digit can reach.
    #[error(
        "{digit} tip target ({x}, {z}) m is out of reach: its distance {distance} m from the digit's \
         motor axis is outside [{min_reach}, {max_reach}] m"
    )]
    OutOfReach { digit: &'static str, x: f64, z: f64, distance: f64, min_reach: f64, max_reach: f64 },
    /// The two proximal links of a digit would (nearly) align or fold: the five-bar is
    /// singular there.
    #[error(
        "{digit} linkage is singular: the angle between its proximal links is {spread} rad, outside \
         [{min}, {max}] rad"
    )]
    SingularLinkage { digit: &'static str, spread: f64, min: f64, max: f64 },
    /// A motor angle is beyond its mechanical stop.
    #[error("{digit} motor {joint} angle {value} rad is outside its stops [{min}, {max}] rad")]
    JointLimit { digit: &'static str, joint: usize, value: f64, min: f64, max: f64 },
    /// A task parameter asks for a configuration the gripper cannot assume. `min` and
    /// `max` bound the values it can (both NaN when none can, the others fixed).
    #[error("{name} = {value} is outside what the gripper can reach, [{min}, {max}] ({why})")]
    Unreachable { name: &'static str, value: f64, min: f64, max: f64, why: &'static str },
}

impl StrategyError for ScoopError {
    fn kind(&self) -> ErrorKind {
        match *self {
            Self::Unreachable { name, value, min, max, .. } => ErrorKind::OutOfReach { name, value, min, max },
            _ => ErrorKind::InvalidInput,
        }
    }
}

/// Result alias of the scoop module.
pub type Result<T> = core::result::Result<T, ScoopError>;

#[inline]
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(ScoopError::NonFinite { name, value }) }
}

#[inline]
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 { Ok(value) } else { Err(ScoopError::InvalidParameter { name, value, requirement: "> 0" }) }
}

#[inline]
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value >= 0.0 { Ok(value) } else { Err(ScoopError::InvalidParameter { name, value, requirement: ">= 0" }) }
}
