//! Asynchronous vision feedback of "Dynamic Regrasping with Asynchronous Vision Feedback using a
//! Minimalist Robotic System", section III-C: the throw error from the
//! object's poses at the start and at the apex, and the iterative residual update of the
//! throw in x and z translation and rotation about y.
//!
//! ```text
//! e_throw = X^O(t_apex)^-1 X^O(0) X_d^O(0)^-1 X_d^O(t_apex)
//! ```
//!
//! is the desired displacement from the start to the apex seen from the actual one:
//! the identity when the throw went as planned. Its translation (expressed in the world
//! through the actual apex orientation) and its rotation vector are read in the throw
//! frame ([`ThrowFrame`]): `x` is the drift along the fingers' direction, `z` the height
//! (positive when the object fell short), `pitch` the rotation about the jaw axis.
//!
//! The residual policy aims the next throw at a virtual apex moved by the residual:
//! `r_{k+1} = r_k + gain e_k`, an iterative-learning update that converges for
//! `0 < gain < 2` on a throw whose error depends on the aim with unit slope (the flight
//! is ballistic, so an aim moved by `d` moves the apex by `d` for the same release error).

use nalgebra::{Isometry3, Vector3};

use super::frame::ThrowFrame;
use crate::error::{ControlError, in_range, non_negative};
use regrasp_kinematics::serial_chain::rotation_vector;

/// `e_throw` and its components in the throw frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrowError {
    /// The full transform `e_throw`.
    pub transform: Isometry3<f64>,
    /// Translation along the throw frame's x, y and z axes (m).
    pub translation: Vector3<f64>,
    /// Rotation about the throw frame's y axis (rad).
    pub pitch: f64,
    /// Norm of the rotation about the other two axes (rad): what the residual cannot
    /// correct.
    pub off_axis_rotation: f64,
}

impl ThrowError {
    /// `e_throw` of the measured start and apex poses and the desired ones.
    pub fn new(
        start: &Isometry3<f64>,
        apex: &Isometry3<f64>,
        desired_start: &Isometry3<f64>,
        desired_apex: &Isometry3<f64>,
        frame: &ThrowFrame,
    ) -> Self {
        let e = apex.inverse() * start * desired_start.inverse() * desired_apex;
        let world_translation = apex.rotation * e.translation.vector;
        let world_rotation = apex.rotation * rotation_vector(&e.rotation.to_rotation_matrix().into_inner());
        let along = frame.components(&world_rotation);
        Self {
            transform: e,
            translation: frame.components(&world_translation),
            pitch: along.y,
            off_axis_rotation: (along.x * along.x + along.z * along.z).sqrt(),
        }
    }

    /// The components the residual corrects: `(x, z, pitch)`.
    pub fn correctable(&self) -> ThrowResidual {
        ThrowResidual { x: self.translation.x, z: self.translation.z, pitch: self.pitch }
    }
}

/// The residual of the throw policy: how far (throw frame x and z, m) and how much turned
/// (about y, rad) the throw aims from the desired apex.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct ThrowResidual {
    pub x: f64,
    pub z: f64,
    pub pitch: f64,
}

/// Gain and bounds of the residual update.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct RefinementOptions {
    /// Fraction of the measured error added to the residual per iteration, in (0, 2).
    pub gain: f64,
    /// Largest |x| and |z| of the residual (m).
    pub max_translation: f64,
    /// Largest |pitch| of the residual (rad).
    pub max_pitch: f64,
}

impl Default for RefinementOptions {
    fn default() -> Self {
        Self { gain: 0.7, max_translation: 0.05, max_pitch: 0.35 }
    }
}

impl RefinementOptions {
    pub fn validated(self) -> Result<Self, ControlError> {
        in_range("gain", self.gain, 1e-6, 1.999_999, "within (0, 2)")?;
        non_negative("max_translation", self.max_translation)?;
        non_negative("max_pitch", self.max_pitch)?;
        Ok(self)
    }
}

impl ThrowResidual {
    pub const ZERO: Self = Self { x: 0.0, z: 0.0, pitch: 0.0 };

    /// The residual if its components are finite and within the bounds of `options`.
    pub fn validated(self, options: &RefinementOptions) -> Result<Self, ControlError> {
        let t = options.max_translation;
        in_range("residual.x", self.x, -t, t, "finite and within +-max_translation")?;
        in_range("residual.z", self.z, -t, t, "finite and within +-max_translation")?;
        in_range("residual.pitch", self.pitch, -options.max_pitch, options.max_pitch, "finite and within +-max_pitch")?;
        Ok(self)
    }

    /// `r + gain e`, each component clipped to its bound. The error must be finite.
    pub fn updated(&self, error: &ThrowResidual, options: &RefinementOptions) -> Result<Self, ControlError> {
        let o = options.validated()?;
        // The residual too: NaN survives the clamp (found by fuzzing refine_residual).
        let entries = [
            ("residual.x", self.x),
            ("residual.z", self.z),
            ("residual.pitch", self.pitch),
            ("error.x", error.x),
            ("error.z", error.z),
            ("error.pitch", error.pitch),
        ];
        for (name, value) in entries {
            if !value.is_finite() {
                return Err(ControlError::NonFiniteMeasurement { name, value });
            }
        }
        let t = o.max_translation;
        Ok(Self {
            x: (self.x + o.gain * error.x).clamp(-t, t),
            z: (self.z + o.gain * error.z).clamp(-t, t),
            pitch: (self.pitch + o.gain * error.pitch).clamp(-o.max_pitch, o.max_pitch),
        })
    }
}
