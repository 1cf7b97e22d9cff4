//! Shared set-up of the throw-and-catch tests: the ViperX chain of the benches and a
//! throw from rest 10 cm below the default release point.

#![allow(dead_code)]

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use regrasp_control::strategies::throwcatch::*;
use regrasp_kinematics::serial_chain::{IkOptions, JointVector, SerialChain};
use regrasp_rtloop::Period;

#[path = "../../../../benches/common/vx300s.rs"]
mod vx300s;

/// The period of a 1 kHz loop running on schedule.
pub const TICK: Period = Period { nominal_ns: 1_000_000, elapsed_ns: 1_000_000, measured_ns: 1_000_000 };

/// The measurements of the arm at rest at `q`, no camera frame.
pub fn at_rest(q: JointVector) -> ThrowCatchMeasurements {
    ThrowCatchMeasurements { q, qd: JointVector::zeros(), camera: None }
}

pub fn arm() -> SerialChain {
    vx300s::chain()
}

pub fn jv(values: &[f64]) -> JointVector {
    let mut v = JointVector::zeros();
    v.as_mut_slice()[..values.len()].copy_from_slice(values);
    v
}

pub fn iso(p: Vector3<f64>, r: UnitQuaternion<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(p), r)
}

pub fn unit(rotation: &Matrix3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*rotation))
}

/// Joints that put the pinch site at `p`, gripper level (identity orientation).
pub fn joints_at(chain: &SerialChain, p: Vector3<f64>) -> JointVector {
    let guess = jv(&[0.0, 0.3, 0.9, 0.0, -1.2, 0.0]);
    chain.ik(&p, Some(&Matrix3::identity()), &guess, &IkOptions::default()).expect("reachable").q
}

/// The object's true pose in the end-effector frame: its centre 4 mm along the fingers
/// from the pinch point and 3 mm above, turned 3 deg about the jaw axis.
pub fn object_in_gripper() -> Isometry3<f64> {
    iso(Vector3::new(0.004, 0.0, 0.003), UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.05))
}

/// A trajectory input for the arm at `q_start`, with `residual`.
pub fn input(chain: &SerialChain, q_start: &JointVector, residual: ThrowResidual) -> TrajectoryInput {
    let (p, r) = chain.forward_kinematics(q_start).unwrap();
    let ee_start = iso(p, unit(&r));
    let c = ThrowCatchConfig::default();
    TrajectoryInput {
        object_start: ee_start * object_in_gripper(),
        ee_start,
        release_position: c.release_position,
        vertical_speed: c.vertical_speed,
        throw_duration: c.throw_duration,
        grasp_change: c.grasp_change,
        residual,
        gravity: chain.gravity(),
    }
}

/// Start joints of the default throw: the pinch 10 cm below the release point.
pub fn start_joints(chain: &SerialChain) -> JointVector {
    joints_at(chain, ThrowCatchConfig::default().release_position - Vector3::new(0.0, 0.0, 0.10))
}
