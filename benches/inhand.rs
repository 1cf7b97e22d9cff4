//! Criterion bench of one tick of the in-hand regrasp controller ("Dynamic In-Hand
//! Regrasping Using a High-Speed Robot Hand and High-Speed Vision") through the
//! `Controller` trait, while rotating: eq. 13 for both fingers from the camera's
//! estimate, the rate cap and the servo. Run with
//! `cargo bench -p regrasp-control --bench inhand`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector4};
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{InHandConfig, InHandController, InHandMeasurements, ObjectEstimate, Phase};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::Period;

const MS: i64 = 1_000_000;
const PERIOD: Period = Period { nominal_ns: MS as u64, elapsed_ns: MS as u64, measured_ns: MS as u64 };

fn bench(c: &mut Criterion) {
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow()).unwrap();
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow()).unwrap();
    let mut m = InHandMeasurements {
        joints: Vector4::new(ql[0], ql[1], qr[0], qr[1]),
        camera: Some(ObjectEstimate { t_ns: 0, x: 0.104, y: 0.0, theta: 0.0 }),
    };
    let mut controller = InHandController::new(InHandConfig::paper(0.0502)).unwrap();
    Controller::reset(&mut controller, 0, &m).unwrap();
    let mut t = 0;
    while controller.phase() != Phase::Rotating {
        t += MS;
        Controller::update(&mut controller, t, PERIOD, &m).unwrap();
    }
    m.camera = Some(ObjectEstimate { t_ns: t, x: 0.104, y: 0.0, theta: 0.05 });
    c.bench_function("inhand_tick_rotating", |b| {
        b.iter_batched_ref(
            || controller.clone(),
            |ctl| Controller::update(ctl, black_box(t + MS), PERIOD, black_box(&m)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
