//! The error type of the grasp mechanics.

/// Why a grasp computation could not give a result. Every variant names the quantity
/// and its value; none allocates.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum GraspError {
    /// An input is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite { name: &'static str, value: f64 },
    /// A parameter is finite but outside its allowed range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidParameter { name: &'static str, value: f64, requirement: &'static str },
    /// Two contacts coincide or the three are (nearly) collinear: the grasp map has no
    /// left inverse and the grasping forces do not span the internal forces.
    #[error("degenerate grasp: the contacts' triangle has area {area} m^2, below {tolerance} m^2")]
    Degenerate { area: f64, tolerance: f64 },
    /// Finite inputs whose result overflows (forces of 1e300 N, say).
    #[error("{name} overflows to {value}: the inputs are too large for a finite result")]
    Overflow { name: &'static str, value: f64 },
    /// A matrix the decomposition must invert is (nearly) singular.
    #[error("{name} is singular: |det| = {det:.3e} is below {tolerance:.3e}")]
    Singular { name: &'static str, det: f64, tolerance: f64 },
}

/// Result alias of the grasp module.
pub type GraspResult<T> = core::result::Result<T, GraspError>;

/// `value` if finite.
#[inline]
pub(crate) fn finite(name: &'static str, value: f64) -> GraspResult<f64> {
    if value.is_finite() { Ok(value) } else { Err(GraspError::NonFinite { name, value }) }
}

/// Every entry of `values` finite.
#[inline]
pub(crate) fn finite_all(name: &'static str, values: &[f64]) -> GraspResult<()> {
    for &v in values {
        finite(name, v)?;
    }
    Ok(())
}

/// `Ok` if every entry of `values` is finite, else an overflow naming `name`.
#[inline]
pub(crate) fn no_overflow(name: &'static str, values: &[f64]) -> GraspResult<()> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(GraspError::Overflow { name, value }),
        None => Ok(()),
    }
}

/// The largest coordinate (m) a contact may have: beyond it the products of the grasp
/// map overflow long before a real hand could reach.
pub const MAX_COORDINATE: f64 = 1e6;
