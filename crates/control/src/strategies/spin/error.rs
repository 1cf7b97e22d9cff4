//! The spin strategy's errors: a profile table that cannot be used, and the shared
//! checks (a geometry the fingers cannot reach, a bad measurement). Each names the
//! quantity and its value.

use crate::error::{ControlError, ErrorKind, StrategyError};

/// Why a spin or gaiting controller could not be built or could not compute a command.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpinError {
    /// From the shared laws and checks: the hand's geometry and kinematics, a non-finite
    /// measurement or command, time that does not increase.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// The learned profile has too few or too many samples for the table.
    #[error("profile must hold between {min} and {max} samples, got {got}")]
    ProfileLength { got: usize, min: usize, max: usize },
    /// The learned profile's position and force columns differ in length.
    #[error("profile.theta has {theta} samples but profile.force has {force}")]
    ProfileWidths { theta: usize, force: usize },
    /// A profile value is NaN or infinite.
    #[error("profile.{column}[{index}] must be finite, got {value}")]
    ProfileNonFinite { column: &'static str, index: usize, value: f64 },
    /// The phase times of the profile are not in order inside it.
    #[error(
        "profile times must satisfy 0 <= t_contact <= t_spin <= t_release <= the profile's end ({end} s), got {name} = {value} s"
    )]
    PhaseTimes { name: &'static str, value: f64, end: f64 },
}

impl StrategyError for SpinError {
    fn kind(&self) -> ErrorKind {
        match self {
            Self::Control(e) => e.kind(),
            _ => ErrorKind::InvalidInput,
        }
    }
}

/// Result alias of the spin strategy.
pub type Result<T> = core::result::Result<T, SpinError>;
