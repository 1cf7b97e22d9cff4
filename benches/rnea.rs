//! Criterion bench of the recursive Newton-Euler inverse dynamics of the 6-DoF ViperX arm.
//! Run with `cargo bench -p regrasp-control --bench rnea`. With `PINOCCHIO_PREFIX` set to
//! the `pin` wheel's prefix (`pip install -e ".[bench]"`, then
//! `PINOCCHIO_PREFIX=$(python -c "import cmeel; print(cmeel.__path__[0])")/../cmeel.prefix`
//! or the site-packages' `cmeel.prefix`) and Eigen 3.4's headers installed (`EIGEN_INCLUDE`,
//! default /usr/include/eigen3), `pinocchio_rnea` times Pinocchio's C++ `rnea` on the same
//! arm in the same run, after checking it gives our torques (plus `armature * qdd`, which
//! Pinocchio adds).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use regrasp_control::dynamics::{bias_forces, inverse_dynamics, regressor, rnea};
use regrasp_kinematics::serial_chain::JointVector;

#[path = "common/vx300s.rs"]
mod vx300s;

#[cfg(pinocchio)]
#[path = "common/pinocchio.rs"]
mod pinocchio;

fn state() -> (JointVector, JointVector, JointVector) {
    let q = JointVector::from_column_slice(&[0.1, -0.5, 0.7, 0.2, -0.3, 0.4, 0.0, 0.0]);
    let qd = JointVector::from_column_slice(&[0.5, -1.0, 1.5, 0.3, -2.0, 1.0, 0.0, 0.0]);
    let qdd = JointVector::from_column_slice(&[2.0, -3.0, 4.0, 1.0, -5.0, 6.0, 0.0, 0.0]);
    (q, qd, qdd)
}

#[path = "common/cpu_time.rs"]
mod cpu_time;

fn bench(c: &mut Criterion<cpu_time::ThreadCpuTime>) {
    let chain = vx300s::chain();
    let (q, qd, qdd) = state();
    c.bench_function("rnea", |b| b.iter(|| rnea(black_box(&chain), black_box(&q), black_box(&qd), black_box(&qdd))));
    c.bench_function("bias_forces", |b| b.iter(|| bias_forces(black_box(&chain), black_box(&q), black_box(&qd))));
    c.bench_function("inverse_dynamics", |b| {
        b.iter(|| inverse_dynamics(black_box(&chain), black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    c.bench_function("regressor", |b| {
        b.iter(|| regressor(black_box(&chain), black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    c.bench_function("jacobian", |b| b.iter(|| black_box(&chain).jacobian(black_box(&q))));
    #[cfg(pinocchio)]
    {
        let arm = pinocchio::PinocchioArm::new(&chain);
        let mut ours = rnea(&chain, &q, &qd, &qdd).unwrap();
        for (i, link) in chain.links().iter().enumerate() {
            ours[i] += link.joint.armature * qdd[i];
        }
        let theirs = arm.rnea(&q, &qd, &qdd);
        assert!((theirs - ours).amax() <= 1e-9 * ours.amax(), "Pinocchio's rnea {theirs} differs from ours {ours}");
        c.bench_function("pinocchio_rnea", |b| b.iter(|| arm.rnea(black_box(&q), black_box(&qd), black_box(&qdd))));
    }
}

criterion_group! {
    name = benches;
    config = cpu_time::criterion();
    targets = bench
}
criterion_main!(benches);
