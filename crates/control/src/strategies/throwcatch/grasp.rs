//! The desired grasp change of "Dynamic Regrasping with Asynchronous Vision Feedback using a
//! Minimalist Robotic System" (`Δx_EE^O`, Algorithm 1's second input).

use core::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::error::{ControlError, in_range};

/// Where the gripper holds the object after the catch relative to where it held it
/// before the throw, in the gripper's frame of the initial grasp: the grasp point moves
/// by `dx` (along the fingers) and `dz` (across them, in the plane of the throw), then
/// the gripper turns by `pitch` about its jaw axis (y).
///
/// Only these three components are offered: a turn about the jaw axis keeps the open
/// pads in their planes on either side of the object, and moves along the fingers or
/// across them slide the pads along its faces; any other turn or a shift along the jaw
/// axis would sweep a pad through the object.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct GraspChange {
    /// m, along the gripper's x axis (the fingers).
    pub dx: f64,
    /// m, along the gripper's z axis.
    pub dz: f64,
    /// rad, about the gripper's y axis (the jaw axis).
    pub pitch: f64,
}

impl GraspChange {
    /// The change as a transform in the initial grasp's gripper frame: the desired grasp
    /// after the catch is `G1 = G0 * transform()`, `G0` the gripper's pose in the object
    /// frame before the throw.
    pub fn transform(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(self.dx, 0.0, self.dz),
            UnitQuaternion::from_axis_angle(&Vector3::y_axis(), self.pitch),
        )
    }

    /// The change if every component is in range: shifts within 5 cm, turns within 90 deg.
    pub fn validated(self) -> Result<Self, ControlError> {
        in_range("grasp_change.dx", self.dx, -0.05, 0.05, "within [-0.05, 0.05] m")?;
        in_range("grasp_change.dz", self.dz, -0.05, 0.05, "within [-0.05, 0.05] m")?;
        in_range("grasp_change.pitch", self.pitch, -FRAC_PI_2, FRAC_PI_2, "within [-pi/2, pi/2] rad")?;
        Ok(self)
    }
}
