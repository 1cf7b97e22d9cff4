//! Criterion benches of the throw-and-catch controller ("Dynamic Regrasping with
//! Asynchronous Vision Feedback using a Minimalist Robotic System") on the 6-DoF ViperX
//! arm: one sample of Algorithm 1 (IK from the previous sample, J† by SVD, J̇q̇, the
//! torque check), the whole default plan (about 415 samples), and one control tick while
//! throwing (plan lookup and computed torque) through the `Controller` trait.
//! Run with `cargo bench -p regrasp-control --bench throwcatch`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use regrasp_control::Controller;
use regrasp_control::strategies::throwcatch::*;
use regrasp_kinematics::serial_chain::{IkOptions, JointVector};
use regrasp_rtloop::Period;

#[path = "common/vx300s.rs"]
mod vx300s;

#[path = "common/cpu_time.rs"]
mod cpu_time;

fn bench(c: &mut Criterion<cpu_time::ThreadCpuTime>) {
    let chain = vx300s::chain();
    let config = ThrowCatchConfig::default();
    let guess = JointVector::from_column_slice(&[0.0, 0.3, 0.9, 0.0, -1.2, 0.0, 0.0, 0.0]);
    let start = config.release_position - Vector3::new(0.0, 0.0, 0.10);
    let q0 = chain.ik(&start, Some(&Matrix3::identity()), &guess, &IkOptions::default()).unwrap().q;
    let (p, r) = chain.forward_kinematics(&q0).unwrap();
    let ee = Isometry3::from_parts(
        Translation3::from(p),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
    );
    let input = TrajectoryInput {
        object_start: ee,
        ee_start: ee,
        release_position: config.release_position,
        vertical_speed: config.vertical_speed,
        throw_duration: config.throw_duration,
        grasp_change: config.grasp_change,
        residual: ThrowResidual::ZERO,
        gravity: chain.gravity(),
    };
    let trajectory = ThrowCatchTrajectory::new(input).unwrap();
    let mut plan = JointPlan::with_capacity(config.plan_capacity(9.81));

    let samples = samples_needed(trajectory.apex_time(), config.period());
    c.bench_function(&format!("throwcatch_plan_whole_{samples}_samples"), |b| {
        b.iter(|| plan_all(black_box(trajectory), config.plan_options(), &q0, &chain, &mut plan).unwrap())
    });
    c.bench_function("throwcatch_plan_one_sample", |b| {
        b.iter_batched_ref(
            || {
                let mut p = JointPlan::with_capacity(config.plan_capacity(9.81));
                let mut planner = Planner::new(trajectory, config.plan_options(), &q0, &chain, &mut p).unwrap();
                planner.advance(&chain, &mut p, 200).unwrap(); // mid-throw, where IK has work to do
                (planner, p)
            },
            |(planner, p)| planner.advance(&chain, p, 1).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });

    // One tick while throwing: a controller that has observed, planned and is mid-throw.
    let mut controller = ThrowCatchController::new(chain, config).unwrap();
    let period = Period { nominal_ns: 1_000_000, elapsed_ns: 1_000_000, measured_ns: 1_000_000 };
    let mut t = 0i64;
    let mut m = ThrowCatchMeasurements { q: q0, qd: JointVector::zeros(), camera: None };
    controller.reset(0, &m).unwrap();
    while controller.phase() != Phase::Throwing {
        assert!(t < 2_000_000_000, "the controller did not start throwing");
        t += 1_000_000;
        // A 30 fps camera: a new frame every 33 ms.
        m.camera = Some(PoseEstimate { t_ns: t - t % 33_000_000, pose: ee });
        let cmd = controller.update(t, period, &m).unwrap();
        m.q = cmd.reference.q;
    }
    m.camera = None;
    for _ in 0..120 {
        t += 1_000_000;
        let cmd = controller.update(t, period, &m).unwrap();
        m.q = cmd.reference.q;
        m.qd = cmd.reference.qd;
    }
    c.bench_function("throwcatch_tick_throwing", |b| {
        b.iter_batched_ref(
            || controller.clone(),
            |ctl| Controller::update(ctl, black_box(t + 1_000_000), period, black_box(&m)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
}

criterion_group! {
    name = benches;
    config = cpu_time::criterion();
    targets = bench
}
criterion_main!(benches);
