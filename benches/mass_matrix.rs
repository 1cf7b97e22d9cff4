//! Criterion bench of the CRBA mass matrix of the 6-DoF ViperX arm.
//! Run with `cargo bench -p regrasp-control --bench mass_matrix`; with `PINOCCHIO_PREFIX`
//! set (see benches/rnea.rs), `pinocchio_crba` times Pinocchio's C++ `crba` (the upper
//! triangle, armature included) on the same arm in the same run, after checking it.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use regrasp_control::dynamics::mass_matrix;
use regrasp_kinematics::serial_chain::JointVector;

#[path = "common/vx300s.rs"]
mod vx300s;

#[cfg(pinocchio)]
#[path = "common/pinocchio.rs"]
mod pinocchio;

#[path = "common/cpu_time.rs"]
mod cpu_time;

fn bench(c: &mut Criterion<cpu_time::ThreadCpuTime>) {
    let chain = vx300s::chain();
    let q = JointVector::from_column_slice(&[0.1, -0.5, 0.7, 0.2, -0.3, 0.4, 0.0, 0.0]);
    c.bench_function("mass_matrix", |b| b.iter(|| mass_matrix(black_box(&chain), black_box(&q))));
    #[cfg(pinocchio)]
    {
        let arm = pinocchio::PinocchioArm::new(&chain);
        let ours = mass_matrix(&chain, &q).unwrap().upper_triangle();
        let theirs = arm.crba_upper(&q);
        assert!((theirs - ours).amax() <= 1e-9 * ours.amax(), "Pinocchio's crba {theirs} differs from ours {ours}");
        c.bench_function("pinocchio_crba", |b| b.iter(|| arm.crba_upper(black_box(&q))));
    }
}

criterion_group! {
    name = benches;
    config = cpu_time::criterion();
    targets = bench
}
criterion_main!(benches);
