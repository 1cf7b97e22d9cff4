//! The one error type of the kinematics crate.
//!
//! Every variant carries the name of the offending quantity and its value, so that the
//! message is useful on its own (and across the Python binding). No variant allocates.

/// Why a kinematic computation could not give a result.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// A parameter is finite but outside its allowed range (a non-positive length, say).
    #[error("{name} must be {requirement}, got {value}")]
    InvalidParameter { name: &'static str, value: f64, requirement: &'static str },
    /// An input is NaN or infinite.
    #[error("{name} must be finite, got {value}")]
    NonFinite { name: &'static str, value: f64 },
    /// Finite inputs whose result is not finite: they are too large for an f64 (a rotation
    /// centre of 1e300 m turning at 1e300 rad/s, say).
    #[error("{name} overflows to {value}: the inputs are too large for a finite result")]
    Overflow { name: &'static str, value: f64 },
    /// The rolling-contact matrix A is (nearly) singular: eq. 12 of "Dynamic In-Hand Regrasping
    /// Using a High-Speed Robot Hand and High-Speed Vision" is violated.
    #[error(
        "singular configuration: |det A| = {det_abs:.3e} m is below the tolerance {tolerance:.3e} m \
         (theta2 = {theta2} rad, theta_f = {theta_f} rad)",
        det_abs = det.abs()
    )]
    Singular { det: f64, tolerance: f64, theta2: f64, theta_f: f64 },
    /// A Cartesian target lies outside the annulus the two links can reach.
    #[error(
        "target ({x}, {y}) m is out of reach: its distance {distance} m from the finger base \
         is outside [{min_reach}, {max_reach}] m"
    )]
    Unreachable { x: f64, y: f64, distance: f64, min_reach: f64, max_reach: f64 },
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, KinematicsError>;

/// `value` if it is finite, otherwise a [`KinematicsError::NonFinite`] naming it.
#[inline]
pub fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(KinematicsError::NonFinite { name, value }) }
}

/// A finger's joint angles `(theta1, theta2)` if both are finite.
#[inline]
pub fn finite_joints(theta1: f64, theta2: f64) -> Result<nalgebra::Vector2<f64>> {
    Ok(nalgebra::Vector2::new(angle("theta1", theta1)?, angle("theta2", theta2)?))
}

/// A finger's joint angles and the object angle `theta_obj` if all are finite.
#[inline]
pub fn finite_state(theta1: f64, theta2: f64, theta_obj: f64) -> Result<(nalgebra::Vector2<f64>, f64)> {
    Ok((finite_joints(theta1, theta2)?, angle("theta_obj", theta_obj)?))
}

/// The largest angle magnitude accepted, 2^53 rad: beyond it an f64 does not resolve
/// 1 rad (its sine is noise), and sums and differences of such angles, which the maps
/// form, may overflow to infinity (then NaN).
pub const MAX_ANGLE: f64 = 9_007_199_254_740_992.0;

/// `value` if it is a finite angle within +-[`MAX_ANGLE`].
#[inline]
pub fn angle(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value.abs() <= MAX_ANGLE {
        Ok(value)
    } else {
        Err(KinematicsError::InvalidParameter { name, value, requirement: "within +-2^53 rad (MAX_ANGLE)" })
    }
}

/// `value` if it is finite, otherwise a [`KinematicsError::Overflow`] naming it: for
/// results computed from inputs already checked to be finite.
#[inline]
pub fn no_overflow(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(KinematicsError::Overflow { name, value }) }
}

/// `value` if it is finite and strictly positive.
#[inline]
pub fn positive(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 { Ok(value) } else { Err(KinematicsError::InvalidParameter { name, value, requirement: "> 0" }) }
}

/// `value` if finite and >= 0.
#[inline]
pub fn non_negative(name: &'static str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value >= 0.0 { Ok(value) } else { Err(KinematicsError::InvalidParameter { name, value, requirement: ">= 0" }) }
}
