//! Criterion bench of the rolling-contact inverse kinematics ("Dynamic In-Hand Regrasping Using a
//! High-Speed Robot Hand and High-Speed Vision", eqs. 10 and 13).
//! Run with `cargo bench -p regrasp-kinematics --bench rolling_ik`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use regrasp_kinematics::nalgebra::{Vector2, Vector3};
use regrasp_kinematics::{PlanarFinger, Side};

fn bench(c: &mut Criterion) {
    let finger = PlanarFinger::paper(Side::Right);
    let q = Vector2::new(0.25, -1.08);
    let center = Vector2::new(0.104, 0.0);
    let velocity = Vector3::new(0.0, 0.0, 20.0);
    c.bench_function("rolling_ik", |b| {
        b.iter(|| finger.rolling_ik(black_box(&q), black_box(0.1), black_box(&center), black_box(&velocity)))
    });
    c.bench_function("rolling_jacobian", |b| b.iter(|| finger.rolling_jacobian(black_box(&q), black_box(0.1))));
    c.bench_function("rolling_det_closed_form", |b| b.iter(|| finger.rolling_det(black_box(&q), black_box(0.1))));
}

criterion_group!(benches, bench);
criterion_main!(benches);
