//! Criterion bench of the CRBA mass matrix of the 6-DoF ViperX arm.
//! Run with `cargo bench -p regrasp-control --bench mass_matrix`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use regrasp_control::dynamics::mass_matrix;
use regrasp_kinematics::serial_chain::JointVector;

#[path = "common/vx300s.rs"]
mod vx300s;

fn bench(c: &mut Criterion) {
    let chain = vx300s::chain();
    let q = JointVector::from_column_slice(&[0.1, -0.5, 0.7, 0.2, -0.3, 0.4, 0.0, 0.0]);
    c.bench_function("mass_matrix", |b| b.iter(|| mass_matrix(black_box(&chain), black_box(&q))));
}

criterion_group!(benches, bench);
criterion_main!(benches);
