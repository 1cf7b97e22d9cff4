//! The error type of serial chains: building one from an MJCF body tree, and the calls
//! a control tick makes on it.
//!
//! Construction errors carry the offending body, joint or site by name (they happen
//! once, before any tick, so they may own strings); the variants a tick can return
//! hold only numbers and static names, so returning them never allocates.

/// Why a serial chain could not be built, or a call on it could not give a result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChainError {
    /// No body of this name in the model.
    #[error("no body named {name:?} in the model")]
    UnknownBody { name: String },
    /// No site of this name in the model.
    #[error("no site named {name:?} in the model")]
    UnknownSite { name: String },
    /// The tip site's body does not descend from the base body.
    #[error(
        "tip site {tip_site:?} is on body {tip_body:?}, which is not a descendant of base body \
         {base_body:?}: the two are not on one kinematic path"
    )]
    NotOnPath { base_body: String, tip_site: String, tip_body: String },
    /// The base body moves with respect to the world.
    #[error("base body {base_body:?} is not fixed to the world: body {body:?} above it has joint {joint:?}")]
    BaseNotFixed { base_body: String, body: String, joint: String },
    /// A joint on the chain (or welded into one of its links) is neither a hinge nor a slide.
    #[error("joint {joint:?} of body {body:?} is a {kind} joint; a serial chain supports hinge and slide joints only")]
    UnsupportedJoint { joint: String, body: String, kind: &'static str },
    /// More joints between the base and the tip than the chain can hold.
    #[error("the path from {base_body:?} to {tip_site:?} has {count} joints, more than the maximum of {max}")]
    TooManyJoints { base_body: String, tip_site: String, count: usize, max: usize },
    /// No joint between the base and the tip.
    #[error("the path from {base_body:?} to {tip_site:?} has no joint")]
    NoJoints { base_body: String, tip_site: String },
    /// A description array has the wrong length or refers to an index that does not exist.
    #[error("model description: {what} (got {value})")]
    MalformedModel { what: &'static str, value: usize },
    /// A model or parameter value is not usable (a zero joint axis, a negative mass, ...).
    #[error("{name} must be {requirement}, got {value}")]
    InvalidParameter { name: &'static str, value: f64, requirement: &'static str },
    /// An input is NaN or infinite.
    #[error("{name}[{index}] must be finite, got {value}")]
    NonFinite { name: &'static str, index: usize, value: f64 },
    /// Finite inputs whose result is not finite: a joint speed of 1e300 rad/s, say.
    #[error("{name}[{index}] overflows to {value}: the inputs are too large for a finite result")]
    Overflow { name: &'static str, index: usize, value: f64 },
    /// Damped least squares stopped before the target was reached.
    #[error(
        "inverse kinematics did not converge: residual {residual:.3e} after {iterations} iterations \
         (tolerance {tolerance:.3e}); the target may be out of reach or beyond the joint ranges"
    )]
    IkNotConverged { residual: f64, iterations: usize, tolerance: f64 },
}

/// Result alias of the serial-chain module.
pub type ChainResult<T> = core::result::Result<T, ChainError>;

/// `Ok` if the first `n` entries of `v` are finite, else the first offending one by name.
#[inline]
pub fn finite_entries(name: &'static str, v: &[f64], n: usize) -> ChainResult<()> {
    first_non_finite(v, n).map_or(Ok(()), |(index, value)| Err(ChainError::NonFinite { name, index, value }))
}

/// `Ok` if the first `n` entries of the result `v` are finite, else a
/// [`ChainError::Overflow`] naming the first that is not (the inputs were checked).
#[inline]
pub fn no_overflow(name: &'static str, v: &[f64], n: usize) -> ChainResult<()> {
    first_non_finite(v, n).map_or(Ok(()), |(index, value)| Err(ChainError::Overflow { name, index, value }))
}

/// The index and value of the first of the first `n` entries of `v` that is not finite.
#[inline]
fn first_non_finite(v: &[f64], n: usize) -> Option<(usize, f64)> {
    v.iter().take(n).copied().enumerate().find(|(_, value)| !value.is_finite())
}
