//! The error type of the dynamics, identification and computed-torque code.

use regrasp_kinematics::serial_chain::{ChainError, JointVector, SerialChain, no_overflow};

/// Why a dynamics computation or a control law could not give a result. No variant
/// allocates when it is created inside a tick.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// From the chain: a NaN state, an unusable model value, ...
    #[error(transparent)]
    Chain(#[from] ChainError),
    /// A parameter outside its allowed range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidParameter { name: &'static str, value: f64, requirement: &'static str },
    /// An input of the wrong size.
    #[error("{name} must have {expected} entries, got {got}")]
    WrongLength { name: &'static str, expected: usize, got: usize },
}

/// Result alias of the dynamics module.
pub type DynamicsResult<T> = core::result::Result<T, DynamicsError>;

/// `tau` if its `dof` entries are finite: finite inputs large enough (speeds near
/// 1e300) overflow the products, and a torque is never NaN or infinite.
#[inline]
pub(crate) fn checked_torque(name: &'static str, chain: &SerialChain, tau: JointVector) -> DynamicsResult<JointVector> {
    // One branch-free pass (the entries past the dof are zero); the error names the first bad one.
    if !tau.as_slice().iter().fold(true, |finite, x| finite & x.is_finite()) {
        no_overflow(name, tau.as_slice(), chain.dof())?;
    }
    Ok(tau)
}
