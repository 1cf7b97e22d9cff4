//! The errors of the control crate, and how any error of a strategy says what kind of
//! failure it is.
//!
//! [`ControlError`] is the error of the shared laws and checks: its own variants are the
//! checks every strategy shares (a config value out of range, a non-finite measurement,
//! time that does not increase); the errors of the modules (kinematics, chain, dynamics,
//! impedance, alignment) are wrapped by `From`, so `?` carries them up unchanged. A
//! strategy's own failures are its own error type, in its folder: the
//! [`Controller::Error`](crate::Controller::Error) of its controller, which wraps
//! `ControlError` where the strategy runs the shared laws. Every one of them implements
//! [`StrategyError`]: its message is its `Display`, its [`ErrorKind`] what sort of failure
//! it is, so a caller (the Python binding) sorts the errors of any strategy, a new one
//! included, without knowing it. Variants name the quantity and its value, and none that
//! a tick returns allocates.

use regrasp_kinematics::KinematicsError;
use regrasp_kinematics::grasp::GraspError;
use regrasp_kinematics::serial_chain::ChainError;

use crate::dtw::DtwError;
use crate::dynamics::DynamicsError;
use crate::impedance::ImpedanceError;

/// What sort of failure an error is: what a caller does about it differs by kind (the
/// Python binding raises one exception class per kind).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ErrorKind {
    /// Bad input: a config value, an argument or a measurement the call refuses.
    InvalidInput,
    /// The rolling-contact matrix is singular at this configuration (eq. 12 of "Dynamic
    /// In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision").
    Singular,
    /// Inverse kinematics stopped above its tolerance: the target may be out of reach.
    NotConverged,
    /// A task parameter asks for a configuration the mechanism cannot assume: the
    /// parameter, its value and the range of it the mechanism can reach with the others
    /// fixed (NaN, NaN when none).
    OutOfReach { name: &'static str, value: f64, min: f64, max: f64 },
    /// The robot cannot carry out the plan: out of reach, through a singularity, or
    /// beyond its motors' rates or torques.
    Infeasible,
    /// A failure of the strategy's own rather than of its input (a call before the state
    /// it needs, a solver that diverged).
    Failed,
}

/// An error of a strategy, or of a law or model a strategy runs: its message is its
/// `Display`, [`kind`](StrategyError::kind) says what sort of failure it is. The bound on
/// [`Controller::Error`](crate::Controller::Error).
pub trait StrategyError: core::error::Error {
    /// What sort of failure this is.
    fn kind(&self) -> ErrorKind;
}

/// Why a shared law or check could not give a result: a controller could not be built or
/// could not compute a command.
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
    /// From the alignment of demonstrations.
    #[error(transparent)]
    Dtw(#[from] DtwError),
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, ControlError>;

impl StrategyError for ControlError {
    fn kind(&self) -> ErrorKind {
        match self {
            Self::Kinematics(e) => e.kind(),
            Self::Chain(e) => e.kind(),
            Self::Dynamics(e) => e.kind(),
            Self::Impedance(e) => e.kind(),
            Self::Dtw(e) => e.kind(),
            Self::InvalidConfig { .. }
            | Self::WrongLength { .. }
            | Self::NotUnitQuaternion { .. }
            | Self::NonFiniteMeasurement { .. }
            | Self::NonFiniteCommand { .. }
            | Self::NonMonotonicTime { .. } => ErrorKind::InvalidInput,
        }
    }
}

impl StrategyError for KinematicsError {
    fn kind(&self) -> ErrorKind {
        match self {
            Self::Singular { .. } => ErrorKind::Singular,
            _ => ErrorKind::InvalidInput,
        }
    }
}

impl StrategyError for ChainError {
    fn kind(&self) -> ErrorKind {
        match self {
            Self::IkNotConverged { .. } => ErrorKind::NotConverged,
            _ => ErrorKind::InvalidInput,
        }
    }
}

impl StrategyError for DynamicsError {
    fn kind(&self) -> ErrorKind {
        match self {
            Self::Chain(e) => e.kind(),
            _ => ErrorKind::InvalidInput,
        }
    }
}

/// Errors that are always bad input.
macro_rules! invalid_input {
    ($($error:ty),*) => {
        $(impl StrategyError for $error {
            fn kind(&self) -> ErrorKind {
                ErrorKind::InvalidInput
            }
        })*
    };
}
invalid_input!(GraspError, ImpedanceError, DtwError);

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
