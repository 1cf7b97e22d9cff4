//! The spin strategy's errors: a profile table that cannot be used, a geometry the
//! fingers cannot reach. Each names the quantity and its value.

/// Why a spin or gaiting controller could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpinError {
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

/// Result alias of the spin strategy.
pub type Result<T> = core::result::Result<T, SpinError>;
