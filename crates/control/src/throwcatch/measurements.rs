//! What the throw-and-catch controller sees each tick: the arm's encoders and, now and
//! then, a camera estimate of the object's pose.

use nalgebra::Isometry3;
use regrasp_kinematics::serial_chain::JointVector;

use crate::throwcatch::phase::Phase;
use crate::throwcatch::planner::PlanSample;

/// A pose estimate of the object from one camera frame (seed 001 uses FoundationPose).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseEstimate {
    /// When the frame was exposed (ns, the loop's clock); it becomes visible later, after
    /// the camera's latency.
    pub t_ns: i64,
    /// The object's pose in the world frame.
    pub pose: Isometry3<f64>,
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
