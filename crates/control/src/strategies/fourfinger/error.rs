//! The error type of the four-finger regrasp strategy.

use regrasp_kinematics::grasp::GraspError;

use crate::error::{ControlError, ErrorKind, StrategyError};

/// Why a four-finger configuration, hand or tick could not give a result. Every variant
/// names the quantity and its value; none a tick returns allocates.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FourFingerError {
    /// From the shared laws and checks: a non-finite measurement, time that does not
    /// increase, the fingers' kinematics and dynamics.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// From the grasp mechanics: a degenerate grasp, a singular decomposition.
    #[error(transparent)]
    Grasp(#[from] GraspError),
    /// A parameter is NaN, infinite or outside its allowed range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidParameter { name: &'static str, value: f64, requirement: &'static str },
    /// The regrasp's shift does not end after it starts.
    #[error("regrasp.tf must be > regrasp.t0: got tf = {tf} s, t0 = {t0} s")]
    ShiftNotIncreasing { t0: f64, tf: f64 },
    /// A finger set is not three distinct fingers with the thumb, or the two sets of a
    /// regrasp do not share two fingers.
    #[error("{name} = [{a}, {b}, {c}] (fingers 1-4) {why}")]
    BadFingerSet { name: &'static str, a: usize, b: usize, c: usize, why: &'static str },
    /// A chain of the hand has the wrong number of joints.
    #[error("finger {finger} chain must have {expected} joints, got {got}")]
    WrongChain { finger: usize, expected: usize, got: usize },
    /// The commanded force of a contact lies outside its friction cone (eq. 10) at the
    /// start: the grasp would slip.
    #[error(
        "the grasp is outside the friction cone at the start: finger {finger}'s commanded force is at \
         {angle} rad from the contact normal, above atan(mu) = {limit} rad"
    )]
    OutsideFrictionCone { finger: usize, angle: f64, limit: f64 },
}

impl StrategyError for FourFingerError {
    fn kind(&self) -> ErrorKind {
        match self {
            Self::Control(e) => e.kind(),
            _ => ErrorKind::InvalidInput,
        }
    }
}

/// Result alias of the four-finger module.
pub type Result<T> = core::result::Result<T, FourFingerError>;

#[inline]
pub(crate) fn check(name: &'static str, value: f64, ok: bool, requirement: &'static str) -> Result<f64> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(FourFingerError::InvalidParameter { name, value, requirement })
    }
}
