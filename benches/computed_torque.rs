//! Criterion bench of one full computed-torque step ("Dynamic Regrasping with Asynchronous Vision
//! Feedback using a Minimalist Robotic System", eq. 2, with torque limits)
//! on the 6-DoF ViperX arm: input checks, one RNEA pass, joint losses, clipping.
//! Run with `cargo bench -p regrasp-control --bench computed_torque`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use regrasp_control::computed_torque::{ComputedTorque, ComputedTorqueConfig, JointReference, JointState};
use regrasp_kinematics::serial_chain::JointVector;

#[path = "common/vx300s.rs"]
mod vx300s;

fn bench(c: &mut Criterion) {
    let v = |x: &[f64]| JointVector::from_column_slice(&[x, &[0.0, 0.0]].concat());
    let config = ComputedTorqueConfig {
        kp: JointVector::repeat(1600.0),
        kd: JointVector::repeat(80.0),
        torque_limit: v(&[35.0, 57.0, 25.0, 10.0, 35.0, 35.0]),
        compensate_losses: true,
    };
    let law = ComputedTorque::new(vx300s::chain(), config).unwrap();
    let state = JointState { q: v(&[0.1, -0.5, 0.7, 0.2, -0.3, 0.4]), qd: v(&[0.5, -1.0, 1.5, 0.3, -2.0, 1.0]) };
    let reference = JointReference {
        q: v(&[0.11, -0.49, 0.69, 0.21, -0.31, 0.41]),
        qd: v(&[0.6, -1.1, 1.4, 0.2, -2.1, 1.1]),
        qdd: v(&[2.0, -3.0, 4.0, 1.0, -5.0, 6.0]),
    };
    c.bench_function("computed_torque_step", |b| b.iter(|| law.update(black_box(&state), black_box(&reference))));
}

criterion_group!(benches, bench);
criterion_main!(benches);
