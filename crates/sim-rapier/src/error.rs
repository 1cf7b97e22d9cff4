//! The errors of the rapier plants: each names the quantity and its value.

use regrasp_control::{ControlError, ErrorKind, StrategyError};
use regrasp_kinematics::KinematicsError;

/// What can go wrong building, placing or stepping a plant.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A parameter of the scene is out of range.
    #[error("{name} = {value} is invalid: must be {requirement}")]
    InvalidParameter { name: &'static str, value: f64, requirement: &'static str },
    /// An input (a torque, a pose) is NaN or infinite.
    #[error("{name} = {value} is not finite")]
    NonFinite { name: &'static str, value: f64 },
    /// `advance` was asked to go back in time.
    #[error("advance to t_ns = {t_ns} is before the plant's time {now_ns} ns")]
    TimeBackwards { t_ns: i64, now_ns: i64 },
    /// `advance` was asked to go further in one call than [`MAX_ADVANCE_NS`](crate::MAX_ADVANCE_NS).
    #[error("advance to t_ns = {t_ns} from the plant's time {now_ns} ns spans more than {max_ns} ns in one call")]
    SpanTooLong { t_ns: i64, now_ns: i64, max_ns: i64 },
    /// The physics produced a non-finite state (the solver diverged).
    #[error("the physics diverged: {name} = {value} at t_ns = {t_ns}")]
    Diverged { name: &'static str, value: f64, t_ns: i64 },
    /// A fingertip could not be placed on the cube's face.
    #[error("placing the fingertips: {0}")]
    Kinematics(#[from] KinematicsError),
    /// The controller refused its configuration.
    #[error("controller: {0}")]
    Controller(#[from] ControlError),
    /// The loop refused its schedule.
    #[error("loop: {0}")]
    Loop(String),
}

/// Bad input is [`ErrorKind::InvalidInput`], a diverged solver or a refused schedule
/// [`ErrorKind::Failed`]; the kinematics' and the controller's errors keep their kind.
impl StrategyError for SimError {
    fn kind(&self) -> ErrorKind {
        match self {
            Self::Kinematics(e) => e.kind(),
            Self::Controller(e) => e.kind(),
            Self::Diverged { .. } | Self::Loop(_) => ErrorKind::Failed,
            Self::InvalidParameter { .. }
            | Self::NonFinite { .. }
            | Self::TimeBackwards { .. }
            | Self::SpanTooLong { .. } => ErrorKind::InvalidInput,
        }
    }
}

/// The crate's result.
pub type Result<T> = core::result::Result<T, SimError>;

pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(SimError::NonFinite { name, value }) }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SimError::InvalidParameter { name, value, requirement: "finite and > 0" })
    }
}

pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SimError::InvalidParameter { name, value, requirement: "finite and >= 0" })
    }
}
