//! What the throw-and-catch controller sees each tick: the arm's encoders and, now and
//! then, a camera estimate of the object's pose.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3, Vector4};
use regrasp_kinematics::serial_chain::JointVector;

use crate::error::{ControlError, Result};

use super::joint_plan::PlanSample;
use super::phase::Phase;

/// A pose estimate of the object from one camera frame ("Dynamic Regrasping with Asynchronous
/// Vision Feedback using a Minimalist Robotic System" uses FoundationPose).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseEstimate {
    /// When the frame was exposed (ns, the loop's clock); it becomes visible later, after
    /// the camera's latency.
    pub t_ns: i64,
    /// The object's pose in the world frame.
    pub pose: Isometry3<f64>,
}

impl PoseEstimate {
    /// The estimate of a frame exposed at `t_ns`: a finite position and a unit
    /// quaternion (w, x, y, z).
    /// A non-finite one is kept as it came: the controller's update refuses it and
    /// faults (a safe stop), rather than the frame being refused before the controller
    /// sees it.
    pub fn new(t_ns: i64, position: &Vector3<f64>, quaternion: &Vector4<f64>) -> Result<Self> {
        if position.iter().chain(quaternion.iter()).any(|v| !v.is_finite()) {
            let q = Quaternion::new(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
            let pose = Isometry3::from_parts(Translation3::from(*position), UnitQuaternion::new_unchecked(q));
            return Ok(Self { t_ns, pose });
        }
        Ok(Self { t_ns, pose: pose_from_parts(("camera position", "camera quaternion"), position, quaternion)? })
    }
}

/// How far from 1 a quaternion's norm may be.
const UNIT_NORM_TOLERANCE: f64 = 1e-6;

/// A pose from a finite position and a unit quaternion (w, x, y, z, its norm within
/// 1e-6 of 1), named `names` (position, quaternion) in the errors.
pub fn pose_from_parts(
    names: (&'static str, &'static str),
    position: &Vector3<f64>,
    quaternion: &Vector4<f64>,
) -> Result<Isometry3<f64>> {
    for (name, values) in [(names.0, position.as_slice()), (names.1, quaternion.as_slice())] {
        if let Some(&value) = values.iter().find(|v| !v.is_finite()) {
            return Err(ControlError::InvalidConfig { name, value, requirement: "finite" });
        }
    }
    let norm = quaternion.norm();
    if (norm - 1.0).abs() > UNIT_NORM_TOLERANCE {
        return Err(ControlError::NotUnitQuaternion { name: names.1, norm });
    }
    let q = Quaternion::new(quaternion[0], quaternion[1], quaternion[2], quaternion[3]);
    Ok(Isometry3::from_parts(Translation3::from(*position), UnitQuaternion::new_normalize(q)))
}

/// One tick's measurements.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrowCatchMeasurements {
    /// Encoder positions (rad), this tick.
    pub q: JointVector,
    /// Encoder velocities (rad/s), this tick.
    pub qd: JointVector,
    /// The newest camera estimate visible now, if any (the same one may come again).
    pub camera: Option<PoseEstimate>,
}

/// What the controller commands for one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrowCatchCommand {
    /// Motor torques (N m), within the limits.
    pub torque: JointVector,
    /// Jaw position target (m): the gripper's position servo.
    pub gripper: f64,
    /// The joint reference the law tracked.
    pub reference: PlanSample,
    /// Bit `i` set when joint `i`'s torque was clipped.
    pub saturated: u8,
    pub phase: Phase,
}
