//! The error type of the throw-and-catch strategy: its planner, trajectories and
//! controller. Config values out of range and bad measurements are the shared checks'
//! [`ControlError`], which this one wraps. Every variant a control tick can return holds
//! numbers and static names only, so returning one never allocates.

use regrasp_kinematics::serial_chain::ChainError;

use crate::dynamics::DynamicsError;
use crate::error::{ControlError, ErrorKind, StrategyError};

/// Why a throw could not be configured, planned or executed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ThrowCatchError {
    /// From the shared checks: a config value out of range, a non-finite measurement,
    /// time that does not increase, the computed-torque law.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// From the arm's model: a NaN state, an unusable parameter, ...
    #[error(transparent)]
    Chain(#[from] ChainError),
    /// From the dynamics or the computed-torque law.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// Inverse kinematics could not reach a point of the end-effector trajectory.
    #[error(
        "the end-effector trajectory is out of reach at t = {t:.4} s after the throw starts: inverse \
         kinematics stopped at residual {residual:.3e} (outside the workspace or the joint ranges)"
    )]
    Unreachable { t: f64, residual: f64 },
    /// The Jacobian is (nearly) singular on the trajectory: J† would ask for huge rates.
    #[error(
        "the arm is singular at t = {t:.4} s after the throw starts: the smallest singular value of \
         the Jacobian is {sigma_min:.3e}, below singular_threshold = {threshold:.3e}"
    )]
    Singular { t: f64, sigma_min: f64, threshold: f64 },
    /// The controller's model says the plan needs more torque than a motor has.
    #[error(
        "the plan needs {torque:.2} N m at joint index {joint} at t = {t:.4} s after the throw starts, more \
         than torque_margin x torque_limit = {allowed:.2} N m (by the controller's model): throw \
         slower or closer to the arm"
    )]
    TorqueInfeasible { joint: usize, t: f64, torque: f64, allowed: f64 },
    /// A joint rate of the plan exceeds the configured limit.
    #[error(
        "the plan moves joint index {joint} at {speed:.2} rad/s at t = {t:.4} s, above max_joint_speed = {limit:.2} rad/s"
    )]
    SpeedInfeasible { joint: usize, t: f64, speed: f64, limit: f64 },
    /// A rotation that must be about the gripper's jaw axis is not.
    #[error(
        "{name} must be a rotation about the jaw axis (the gripper's y axis); its off-axis part is {off_axis:.3e} rad"
    )]
    NotAboutJawAxis { name: &'static str, off_axis: f64 },
    /// The object's start pose is not in the gripper: too far from the end effector.
    #[error(
        "object start position must be within {limit} m of the end effector (the object rests in the gripper), got {offset:.3e} m away"
    )]
    ObjectNotInGripper { offset: f64, limit: f64 },
    /// The plan holds more samples than the controller preallocated.
    #[error("the plan needs {needed} samples, more than the {capacity} preallocated at construction")]
    PlanTooLong { needed: usize, capacity: usize },
    /// A call that needs a finished plan came before planning ended.
    #[error("no plan yet: the controller is still {phase}")]
    NoPlan { phase: &'static str },
}

impl StrategyError for ThrowCatchError {
    fn kind(&self) -> ErrorKind {
        match self {
            Self::Control(e) => e.kind(),
            Self::Chain(e) => e.kind(),
            Self::Dynamics(e) => e.kind(),
            Self::NotAboutJawAxis { .. } | Self::ObjectNotInGripper { .. } => ErrorKind::InvalidInput,
            Self::NoPlan { .. } => ErrorKind::Failed,
            Self::Unreachable { .. }
            | Self::Singular { .. }
            | Self::TorqueInfeasible { .. }
            | Self::SpeedInfeasible { .. }
            | Self::PlanTooLong { .. } => ErrorKind::Infeasible,
        }
    }
}

/// Result alias of the throw-and-catch module.
pub type ThrowCatchResult<T> = core::result::Result<T, ThrowCatchError>;
