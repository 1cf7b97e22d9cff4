//! The throw frame of "Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist
//! Robotic System"'s Fig. 3: y along the gripper's jaw axis, z up (against
//! gravity, made orthogonal to y), x = y × z. The throw's errors are read in it: drift
//! along x, height along z, rotation about y.

use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};

use crate::error::ControlError;

/// Axes of the throw frame in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrowFrame {
    pub x: Unit<Vector3<f64>>,
    pub y: Unit<Vector3<f64>>,
    pub z: Unit<Vector3<f64>>,
}

impl ThrowFrame {
    /// The frame of a gripper whose jaw axis points along `jaw_axis` (world), under
    /// `gravity` (world, m/s^2). The jaw axis must not be within ~8 deg of vertical.
    pub fn new(jaw_axis: &Vector3<f64>, gravity: &Vector3<f64>) -> Result<Self, ControlError> {
        let g = gravity.norm();
        if !(g.is_finite() && g > 0.0) {
            return Err(ControlError::InvalidConfig {
                name: "gravity magnitude",
                value: g,
                requirement: "finite and > 0",
            });
        }
        let y = Unit::try_new(*jaw_axis, 1e-12).ok_or(ControlError::InvalidConfig {
            name: "jaw axis length",
            value: jaw_axis.norm(),
            requirement: "> 0",
        })?;
        let up = -gravity / g;
        let z_raw = up - y.into_inner() * y.dot(&up);
        let tilt = y.dot(&up).abs();
        if tilt > 0.99 {
            return Err(ControlError::InvalidConfig {
                name: "jaw axis vertical component (cosine to gravity)",
                value: tilt,
                requirement: "at most 0.99: the gripper's jaws must close roughly horizontally",
            });
        }
        let z = Unit::new_normalize(z_raw);
        let x = Unit::new_normalize(y.cross(&z));
        Ok(Self { x, y, z })
    }

    /// Rotation by `angle` (rad) about the frame's y axis, in the world frame.
    pub fn rotation_about_y(&self, angle: f64) -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&self.y, angle)
    }

    /// The world vector with components `(x, y, z)` in this frame.
    pub fn to_world(&self, x: f64, y: f64, z: f64) -> Vector3<f64> {
        self.x.into_inner() * x + self.y.into_inner() * y + self.z.into_inner() * z
    }

    /// Components of the world vector `v` along the frame's axes.
    pub fn components(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(self.x.dot(v), self.y.dot(v), self.z.dot(v))
    }

    /// The frame's orientation in the world: columns x, y, z.
    pub fn rotation(&self) -> Rotation3<f64> {
        Rotation3::from_basis_unchecked(&[self.x.into_inner(), self.y.into_inner(), self.z.into_inner()])
    }
}
