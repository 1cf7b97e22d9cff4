//! The error type of the impedance module.
//!
//! Every variant names the offending quantity (and, for a per-joint quantity, the
//! joint index) together with its value. No variant allocates, so errors can be built
//! inside a control tick.

use core::fmt;

/// Which element of a quantity is meant: a scalar has none, a per-joint vector names
/// the joint (`stiffness[2]`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element(pub Option<usize>);

impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(i) => write!(f, "[{i}]"),
            None => Ok(()),
        }
    }
}

/// Why an impedance-control computation could not give a result.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ImpedanceError {
    /// An input or parameter is NaN or infinite where a finite value is required.
    #[error("{name}{element} must be finite, got {value}")]
    NonFinite { name: &'static str, element: Element, value: f64 },
    /// A parameter is outside its allowed range (a negative gain, say).
    #[error("{name}{element} must be {requirement}, got {value}")]
    OutOfRange { name: &'static str, element: Element, value: f64, requirement: &'static str },
    /// `update` was called with a time that does not follow the previous one.
    #[error("time t must increase from one update to the next: got t = {t} s after {previous} s")]
    TimeNotIncreasing { t: f64, previous: f64 },
}

/// Result alias of this module.
pub type Result<T> = core::result::Result<T, ImpedanceError>;

/// `value` if finite.
#[inline]
pub(crate) fn finite(name: &'static str, element: Element, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(ImpedanceError::NonFinite { name, element, value }) }
}

/// `value` if finite and `>= 0`.
#[inline]
pub(crate) fn non_negative(name: &'static str, element: Element, value: f64) -> Result<f64> {
    finite(name, element, value)?;
    if value >= 0.0 { Ok(value) } else { Err(ImpedanceError::OutOfRange { name, element, value, requirement: ">= 0" }) }
}

/// `value` if `> 0`; `+inf` is allowed (it switches a limit off), NaN is not.
#[inline]
pub(crate) fn positive_or_inf(name: &'static str, element: Element, value: f64) -> Result<f64> {
    if value.is_nan() {
        return Err(ImpedanceError::NonFinite { name, element, value });
    }
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ImpedanceError::OutOfRange { name, element, value, requirement: "> 0 (or +inf for no limit)" })
    }
}

/// Applies `check` to every element of `v`, naming the first bad one.
#[inline]
pub(crate) fn each<const N: usize>(
    name: &'static str,
    v: &nalgebra::SVector<f64, N>,
    check: fn(&'static str, Element, f64) -> Result<f64>,
) -> Result<()> {
    for (i, &x) in v.iter().enumerate() {
        check(name, Element(Some(i)), x)?;
    }
    Ok(())
}
