//! Algorithm 1 ("Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic
//! System") on the ViperX 300: every sample reaches the planned end-effector
//! pose, `J q̇_d = v_d^EE` and `J q̈_d + J̇ q̇_d = a_d^EE` hold, the references are the
//! derivatives of one another (finite differences), incremental planning gives the same
//! plan bit for bit, and infeasible throws are refused with the reason.

#[path = "common/throw.rs"]
mod common;

use common::*;
use nalgebra::Vector3;
use regrasp_control::dynamics::inverse_dynamics;
use regrasp_control::strategies::throwcatch::*;
use regrasp_kinematics::serial_chain::{JointVector, rotation_vector};

fn planned(residual: ThrowResidual) -> (ThrowCatchTrajectory, JointPlan) {
    let chain = arm();
    let q0 = start_joints(&chain);
    let tr = ThrowCatchTrajectory::new(input(&chain, &q0, residual)).unwrap();
    let config = ThrowCatchConfig::default();
    let mut plan = JointPlan::with_capacity(config.plan_capacity(9.81));
    plan_all(tr, config.plan_options(), &q0, &chain, &mut plan).unwrap();
    (tr, plan)
}

#[test]
fn every_sample_satisfies_algorithm_1() {
    let chain = arm();
    let (tr, plan) = planned(ThrowResidual { x: 0.002, z: -0.003, pitch: 0.02 });
    let dt = plan.period();
    assert_eq!(plan.len(), samples_needed(tr.apex_time(), dt));
    let (mut e_pose, mut e_vel, mut e_acc): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for (k, s) in plan.samples().iter().enumerate() {
        let ee = tr.end_effector(k as f64 * dt);
        let (p, r) = chain.forward_kinematics(&s.q).unwrap();
        let rot = rotation_vector(&(ee.pose.rotation.to_rotation_matrix().into_inner() * r.transpose()));
        e_pose = e_pose.max((p - ee.pose.translation.vector).norm()).max(rot.norm());
        let j = chain.jacobian(&s.q).unwrap();
        let twist = j * s.qd;
        let v = Vector3::new(twist[0], twist[1], twist[2]);
        let w = Vector3::new(twist[3], twist[4], twist[5]);
        e_vel = e_vel.max((v - ee.linear_velocity).norm()).max((w - ee.angular_velocity).norm());
        let acc = j * s.qdd + chain.jacobian_dot_qdot(&s.q, &s.qd).unwrap();
        let a = Vector3::new(acc[0], acc[1], acc[2]);
        let al = Vector3::new(acc[3], acc[4], acc[5]);
        e_acc = e_acc.max((a - ee.linear_acceleration).norm()).max((al - ee.angular_acceleration).norm());
    }
    assert!(e_pose < 1e-8, "FK(q_d) misses x_d by {e_pose}");
    assert!(e_vel < 1e-9, "J q̇_d misses v_d by {e_vel}");
    assert!(e_acc < 1e-8, "J q̈_d + J̇ q̇_d misses a_d by {e_acc}");
    // It ends at rest at the catch pose.
    let last = plan.samples().last().unwrap();
    assert!(last.qd.norm() < 1e-9 && last.qdd.norm() < 1e-6);
}

#[test]
fn the_references_are_derivatives_of_one_another() {
    let (tr, plan) = planned(ThrowResidual::ZERO);
    let dt = plan.period();
    let s = plan.samples();
    let release = (tr.release_time() / dt).round() as usize;
    let (mut worst_v, mut worst_a, mut peak_v, mut peak_a): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
    for k in 1..s.len() - 1 {
        if k.abs_diff(release) <= 1 {
            continue; // the quintics join with C2 continuity only
        }
        let v = (s[k + 1].q - s[k - 1].q) / (2.0 * dt);
        let a = (s[k + 1].qd - s[k - 1].qd) / (2.0 * dt);
        worst_v = worst_v.max((v - s[k].qd).amax());
        worst_a = worst_a.max((a - s[k].qdd).amax());
        peak_v = peak_v.max(s[k].qd.amax());
        peak_a = peak_a.max(s[k].qdd.amax());
    }
    // Central differences at 1 ms are second order: errors a small fraction of the peaks.
    assert!(worst_v < 2e-3 * peak_v, "q̇_d vs dq_d/dt: {worst_v} (peak {peak_v})");
    assert!(worst_a < 1e-2 * peak_a, "q̈_d vs dq̇_d/dt: {worst_a} (peak {peak_a})");
    assert!(peak_v > 3.0, "a real throw: peak joint rate {peak_v} rad/s");
}

#[test]
fn incremental_planning_is_bit_identical() {
    let chain = arm();
    let q0 = start_joints(&chain);
    let tr = ThrowCatchTrajectory::new(input(&chain, &q0, ThrowResidual::ZERO)).unwrap();
    let config = ThrowCatchConfig::default();
    let (_, whole) = planned(ThrowResidual::ZERO);
    let mut plan = JointPlan::with_capacity(config.plan_capacity(9.81));
    let mut planner = Planner::new(tr, config.plan_options(), &q0, &chain, &mut plan).unwrap();
    let mut calls = 0;
    while !planner.advance(&chain, &mut plan, 7).unwrap() {
        calls += 1;
    }
    assert_eq!(calls, plan.len().div_ceil(7) - 1);
    assert_eq!(plan.samples(), whole.samples());
    assert_eq!(plan.stats(), whole.stats());
}

#[test]
fn sampling_interpolates_and_holds_the_end() {
    let (_, plan) = planned(ThrowResidual::ZERO);
    let dt = plan.period();
    let s = plan.samples();
    let mid = plan.sample_at(10.5 * dt);
    assert!((mid.q - (s[10].q + s[11].q) * 0.5).norm() < 1e-12);
    assert_eq!(plan.sample_at(-1.0).q, s[0].q);
    let end = plan.sample_at(100.0);
    assert_eq!(end.q, s[s.len() - 1].q);
    assert_eq!(end.qd, JointVector::zeros());
}

#[test]
fn planned_torques_are_the_models_inverse_dynamics() {
    let chain = arm();
    let (_, plan) = planned(ThrowResidual::ZERO);
    let limits = ThrowCatchConfig::default().torque_limit;
    let mut worst: f64 = 0.0;
    for s in plan.samples() {
        let tau = inverse_dynamics(&chain, &s.q, &s.qd, &s.qdd).unwrap();
        for i in 0..6 {
            worst = worst.max(tau[i].abs() / limits[i]);
        }
    }
    let stats = plan.stats();
    assert!((stats.max_torque_ratio - worst).abs() < 1e-12);
    assert!(worst < ThrowCatchConfig::default().torque_margin);
    assert!(stats.min_singular_value > ThrowCatchConfig::default().singular_threshold);
    assert!(stats.max_ik_residual <= 1e-9);
}

fn plan_with(config: ThrowCatchConfig, release: Option<Vector3<f64>>) -> ThrowCatchResult<()> {
    let chain = arm();
    let q0 = start_joints(&chain);
    let mut i = input(&chain, &q0, ThrowResidual::ZERO);
    if let Some(r) = release {
        i.release_position = r;
    }
    let tr = ThrowCatchTrajectory::new(i)?;
    let mut plan = JointPlan::with_capacity(config.plan_capacity(9.81));
    plan_all(tr, config.plan_options(), &q0, &chain, &mut plan)
}

#[test]
fn infeasible_throws_are_refused_with_the_reason() {
    let base = ThrowCatchConfig::default();
    let strong = ThrowCatchConfig {
        torque_limit: JointVector::repeat(1e6),
        max_joint_speed: 1e6,
        singular_threshold: 1e-12,
        ..base
    };
    let far = plan_with(strong, Some(Vector3::new(0.9, 0.0, 0.2))).unwrap_err();
    assert!(matches!(far, ThrowCatchError::Unreachable { .. }), "{far}");
    assert!(far.to_string().contains("out of reach"), "{far}");

    let weak = plan_with(ThrowCatchConfig { torque_margin: 0.2, ..base }, None).unwrap_err();
    match weak {
        ThrowCatchError::TorqueInfeasible { torque, allowed, .. } => {
            assert!(torque.abs() > allowed)
        }
        other => panic!("expected TorqueInfeasible, got {other}"),
    }
    assert!(weak.to_string().contains("N m at joint index"), "{weak}");

    let slow = plan_with(ThrowCatchConfig { max_joint_speed: 1.0, ..base }, None).unwrap_err();
    assert!(matches!(slow, ThrowCatchError::SpeedInfeasible { .. }), "{slow}");

    let singular = plan_with(ThrowCatchConfig { singular_threshold: 10.0, ..base }, None).unwrap_err();
    assert!(matches!(singular, ThrowCatchError::Singular { .. }), "{singular}");

    let chain = arm();
    let q0 = start_joints(&chain);
    let tr = ThrowCatchTrajectory::new(input(&chain, &q0, ThrowResidual::ZERO)).unwrap();
    let mut small = JointPlan::with_capacity(10);
    let short = Planner::new(tr, base.plan_options(), &q0, &chain, &mut small).unwrap_err();
    assert!(matches!(short, ThrowCatchError::PlanTooLong { capacity: 10, .. }), "{short}");
    let mut plan = JointPlan::with_capacity(base.plan_capacity(9.81));
    let nan = Planner::new(tr, base.plan_options(), &JointVector::repeat(f64::NAN), &chain, &mut plan).unwrap_err();
    assert!(nan.to_string().contains("q_start"), "{nan}");
}
