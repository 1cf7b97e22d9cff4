//! The mean of a few pose estimates of an object at rest: the start pose `X^O(0)` from
//! several camera frames.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

/// Running mean of poses: positions averaged, orientations by the normalised mean of
/// their quaternions taken in one hemisphere (accurate to second order in the spread,
/// which for a camera's noise on an object at rest is far below the noise itself).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseAverage {
    position: Vector3<f64>,
    quaternion: Quaternion<f64>,
    count: usize,
}

impl Default for PoseAverage {
    fn default() -> Self {
        Self { position: Vector3::zeros(), quaternion: Quaternion::new(0.0, 0.0, 0.0, 0.0), count: 0 }
    }
}

impl PoseAverage {
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    pub fn push(&mut self, pose: &Isometry3<f64>) {
        let q = pose.rotation.into_inner();
        let aligned = if self.count > 0 && self.quaternion.dot(&q) < 0.0 { -q } else { q };
        self.position += pose.translation.vector;
        self.quaternion += aligned;
        self.count += 1;
    }

    pub fn count(&self) -> usize {
        self.count
    }

    /// The mean pose, `None` before the first push.
    pub fn mean(&self) -> Option<Isometry3<f64>> {
        if self.count == 0 {
            return None;
        }
        let n = self.count as f64;
        let rotation = UnitQuaternion::try_new(self.quaternion / n, 1e-12)?;
        Some(Isometry3::from_parts(Translation3::from(self.position / n), rotation))
    }
}
