//! Criterion bench of the recursive Newton-Euler inverse dynamics of the 6-DoF ViperX arm.
//! Run with `cargo bench -p regrasp-control --bench rnea`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use regrasp_control::dynamics::{bias_forces, inverse_dynamics, regressor, rnea};
use regrasp_kinematics::serial_chain::JointVector;

#[path = "common/vx300s.rs"]
mod vx300s;

fn state() -> (JointVector, JointVector, JointVector) {
    let q = JointVector::from_column_slice(&[0.1, -0.5, 0.7, 0.2, -0.3, 0.4, 0.0, 0.0]);
    let qd = JointVector::from_column_slice(&[0.5, -1.0, 1.5, 0.3, -2.0, 1.0, 0.0, 0.0]);
    let qdd = JointVector::from_column_slice(&[2.0, -3.0, 4.0, 1.0, -5.0, 6.0, 0.0, 0.0]);
    (q, qd, qdd)
}

fn bench(c: &mut Criterion) {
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
}

criterion_group!(benches, bench);
criterion_main!(benches);
