//! `ee_traj` of Algorithm 1 ("Dynamic Regrasping with Asynchronous Vision Feedback using a
//! Minimalist Robotic System"): quintic segments meet their boundary states; the
//! free flight is ballistic; the end effector carries the object rigidly while throwing,
//! is continuous at the release, arrives at rest at `X_d^O(t_apex) G0 Δ`, and its
//! velocities and accelerations are the derivatives of its poses (finite differences).

#[path = "common/throw.rs"]
mod common;

use common::*;
use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;
use regrasp_control::strategies::throwcatch::*;
use regrasp_kinematics::serial_chain::rotation_vector;

proptest! {
    #[test]
    fn quintic_meets_both_boundary_states(
        p0 in -1.0..1.0f64, v0 in -3.0..3.0f64, a0 in -20.0..20.0f64,
        p1 in -1.0..1.0f64, v1 in -3.0..3.0f64, a1 in -20.0..20.0f64, t in 0.05..2.0f64,
    ) {
        let q = Quintic::new(Kinematic::new(p0, v0, a0), Kinematic::new(p1, v1, a1), t).unwrap();
        // Evaluated just inside the interval (the ends themselves return the stored states).
        let s = q.at(1e-12);
        let e = q.at(t * (1.0 - 1e-12));
        let tol = 1e-6;
        prop_assert!((s.p - p0).abs() < tol && (s.v - v0).abs() < tol && (s.a - a0).abs() < tol);
        prop_assert!((e.p - p1).abs() < tol && (e.v - v1).abs() < tol && (e.a - a1).abs() < 1e-4, "{e:?}");
        // Derivatives by central differences inside.
        let h = 1e-6;
        let m = 0.37 * t;
        let (lo, mid, hi) = (q.at(m - h), q.at(m), q.at(m + h));
        prop_assert!(((hi.p - lo.p) / (2.0 * h) - mid.v).abs() < 1e-5 * (1.0 + mid.v.abs()));
        prop_assert!(((hi.v - lo.v) / (2.0 * h) - mid.a).abs() < 1e-4 * (1.0 + mid.a.abs()));
    }
}

#[test]
fn quintic_refuses_bad_input() {
    let k = Kinematic::default();
    assert!(Quintic::new(k, k, 0.0).is_err());
    assert!(Quintic::new(k, k, f64::NAN).is_err());
    let err = Quintic::new(Kinematic::new(f64::NAN, 0.0, 0.0), k, 1.0).unwrap_err();
    assert!(err.to_string().contains("quintic start position"), "{err}");
}

#[test]
fn desired_flight_goes_straight_up_to_v2_over_2g() {
    let g = Vector3::new(0.0, 0.0, -9.81);
    let release = iso(Vector3::new(0.4, 0.0, 0.2), nalgebra::UnitQuaternion::identity());
    let f = BallisticFlight::desired(release, 1.6, Vector3::y_axis(), g).unwrap();
    let ta = f.apex_time();
    assert!((ta - 1.6 / 9.81).abs() < 1e-15);
    let apex = f.state(ta);
    assert!(apex.linear_velocity.norm() < 1e-12);
    let rise = apex.pose.translation.z - 0.2;
    assert!((rise - 1.6 * 1.6 / (2.0 * 9.81)).abs() < 1e-12, "{rise}");
    assert!((apex.pose.translation.x - 0.4).abs() < 1e-15);
    // `reaching` aims anywhere at a given time and turn.
    let target = Vector3::new(0.41, 0.0, 0.31);
    let aimed = BallisticFlight::reaching(release, &target, 0.05, ta, Vector3::y_axis(), g).unwrap();
    let s = aimed.state(ta);
    assert!((s.pose.translation.vector - target).norm() < 1e-12);
    assert!((s.pose.rotation.angle() - 0.05).abs() < 1e-12);
    assert!(BallisticFlight::desired(release, -1.0, Vector3::y_axis(), g).is_err());
}

fn setup(residual: ThrowResidual) -> ThrowCatchTrajectory {
    let chain = arm();
    let q0 = start_joints(&chain);
    ThrowCatchTrajectory::new(input(&chain, &q0, residual)).unwrap()
}

fn close(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    let d = a.inverse() * b;
    (d.translation.vector.norm(), d.rotation.angle())
}

#[test]
fn the_end_effector_carries_the_object_while_throwing() {
    let tr = setup(ThrowResidual::ZERO);
    for i in 0..=50 {
        let t = tr.release_time() * i as f64 / 50.0;
        let (dp, dr) = close(&tr.end_effector(t).pose, &(tr.object_commanded(t).pose * tr.grasp()));
        assert!(dp < 1e-12 && dr < 1e-12, "t = {t}: {dp} {dr}");
    }
    // At rest at the start, on the measured start pose.
    let s = tr.object_commanded(0.0);
    assert!(s.linear_velocity.norm() < 1e-15 && s.angular_velocity.norm() < 1e-15);
    assert!(close(&s.pose, &tr.desired_start()).0 < 1e-12);
    // At release: the release position, the commanded velocity, free-fall acceleration.
    let r = tr.object_commanded(tr.release_time());
    let c = ThrowCatchConfig::default();
    assert!((r.pose.translation.vector - c.release_position).norm() < 1e-12);
    assert!((r.linear_velocity - tr.commanded_flight().velocity()).norm() < 1e-12);
    assert!((r.linear_acceleration - Vector3::new(0.0, 0.0, -9.81)).norm() < 1e-9);
}

#[test]
fn zero_residual_commands_the_desired_flight() {
    let tr = setup(ThrowResidual::ZERO);
    let (d, c) = (tr.desired_flight(), tr.commanded_flight());
    assert!((d.velocity() - c.velocity()).norm() < 1e-12 && c.spin().abs() < 1e-15);
    assert!((d.velocity() - Vector3::new(0.0, 0.0, 1.6)).norm() < 1e-12);
}

#[test]
fn a_residual_moves_the_aim_along_the_throw_frame() {
    let r = ThrowResidual { x: 0.004, z: -0.003, pitch: 0.02 };
    let tr = setup(r);
    let ta = tr.desired_flight().apex_time();
    let aimed = tr.commanded_flight().state(ta).pose;
    let desired = tr.desired_apex();
    let shift = tr.frame().components(&(aimed.translation.vector - desired.translation.vector));
    assert!((shift - Vector3::new(0.004, 0.0, -0.003)).norm() < 1e-12, "{shift}");
    let turn = rotation_vector(&(aimed.rotation * desired.rotation.inverse()).to_rotation_matrix().into_inner());
    assert!((tr.frame().components(&turn) - Vector3::new(0.0, 0.02, 0.0)).norm() < 1e-12);
    // The catch still aims at the desired apex, not the virtual one.
    let expected = desired * tr.grasp() * ThrowCatchConfig::default().grasp_change.transform();
    assert!(close(tr.catch_pose(), &expected).0 < 1e-12);
}

#[test]
fn the_catch_arrives_at_rest_at_the_desired_grasp() {
    let tr = setup(ThrowResidual { x: 0.002, z: 0.001, pitch: -0.01 });
    let at_apex = tr.end_effector(tr.apex_time());
    let expected = tr.desired_apex() * tr.desired_grasp();
    let (dp, dr) = close(&at_apex.pose, &expected);
    assert!(dp < 1e-12 && dr < 1e-12, "{dp} {dr}");
    assert!(at_apex.linear_velocity.norm() < 1e-12 && at_apex.angular_velocity.norm() < 1e-12);
    assert!(at_apex.linear_acceleration.norm() < 1e-9 && at_apex.angular_acceleration.norm() < 1e-9);
    // The grasp in the object frame changes by exactly Δ: G1 = G0 Δ.
    let change = tr.grasp().inverse() * tr.desired_grasp();
    let want = ThrowCatchConfig::default().grasp_change;
    assert!((change.translation.vector - Vector3::new(want.dx, 0.0, want.dz)).norm() < 1e-12);
    assert!((change.rotation.angle() - want.pitch.abs()).abs() < 1e-12);
    // And it holds there afterwards.
    let later = tr.end_effector(tr.apex_time() + 0.3);
    assert!(close(&later.pose, &expected).0 < 1e-12 && later.linear_velocity.norm() < 1e-12);
}

#[test]
fn end_effector_rates_are_the_derivatives_of_its_poses() {
    let tr = setup(ThrowResidual { x: 0.003, z: -0.002, pitch: 0.03 });
    let h = 1e-5;
    let mut worst_v: f64 = 0.0;
    let mut worst_a: f64 = 0.0;
    for i in 1..200 {
        let t = tr.apex_time() * i as f64 / 200.0;
        if (t - tr.release_time()).abs() < 2.0 * h {
            continue;
        }
        let (lo, mid, hi) = (tr.end_effector(t - h), tr.end_effector(t), tr.end_effector(t + h));
        let v = (hi.pose.translation.vector - lo.pose.translation.vector) / (2.0 * h);
        let w = rotation_vector(&(hi.pose.rotation * lo.pose.rotation.inverse()).to_rotation_matrix().into_inner())
            / (2.0 * h);
        let a = (hi.linear_velocity - lo.linear_velocity) / (2.0 * h);
        let al = (hi.angular_velocity - lo.angular_velocity) / (2.0 * h);
        worst_v = worst_v.max((v - mid.linear_velocity).norm()).max((w - mid.angular_velocity).norm());
        worst_a = worst_a.max((a - mid.linear_acceleration).norm()).max((al - mid.angular_acceleration).norm());
    }
    assert!(worst_v < 1e-6, "velocity mismatch {worst_v}");
    assert!(worst_a < 1e-4, "acceleration mismatch {worst_a}");
}

#[test]
fn the_end_effector_is_continuous_through_the_release() {
    let tr = setup(ThrowResidual { x: 0.003, z: -0.002, pitch: 0.03 });
    let t = tr.release_time();
    let (before, after) = (tr.end_effector(t - 1e-9), tr.end_effector(t + 1e-9));
    assert!(close(&before.pose, &after.pose).0 < 1e-8);
    assert!((before.linear_velocity - after.linear_velocity).norm() < 1e-7);
    assert!((before.angular_velocity - after.angular_velocity).norm() < 1e-7);
    assert!((before.linear_acceleration - after.linear_acceleration).norm() < 1e-5);
    assert!((before.angular_acceleration - after.angular_acceleration).norm() < 1e-5);
}

#[test]
fn bad_trajectory_input_is_refused_by_name() {
    let chain = arm();
    let q0 = start_joints(&chain);
    let mut i = input(&chain, &q0, ThrowResidual::ZERO);
    i.throw_duration = 0.0;
    assert!(ThrowCatchTrajectory::new(i).unwrap_err().to_string().contains("throw_duration"));
    let mut i = input(&chain, &q0, ThrowResidual::ZERO);
    i.grasp_change.pitch = 3.0;
    assert!(ThrowCatchTrajectory::new(i).unwrap_err().to_string().contains("grasp_change.pitch"));
    let mut i = input(&chain, &q0, ThrowResidual::ZERO);
    i.release_position.z = f64::NAN;
    assert!(ThrowCatchTrajectory::new(i).is_err());
}
