//! Criterion bench of one tick of the in-hand regrasp controller ("Dynamic In-Hand
//! Regrasping Using a High-Speed Robot Hand and High-Speed Vision") through the
//! `Controller` trait, while rotating: eq. 13 for both fingers from the camera's
//! estimate, the rate cap and the servo; and the same tick with the state estimator
//! (`Belief::Estimator`): one without a new frame (the rolling kinematics' rate and the
//! filter's prediction), and one that fuses a frame exposed 20 ms before (the replay of 20
//! ticks of history). Run with `cargo bench -p regrasp-control --bench inhand`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector4};
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{
    Belief, InHandConfig, InHandController, InHandMeasurements, ObjectEstimate, Phase,
};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::Period;

const MS: i64 = 1_000_000;
const PERIOD: Period = Period { nominal_ns: MS as u64, elapsed_ns: MS as u64, measured_ns: MS as u64 };

/// A controller rotating after `config`'s grasp (40 ms on, with a frame exposed
/// `latency_ms` before each tick, when `latency_ms > 0`), its measurements and its time.
fn rotating(config: InHandConfig, latency_ms: i64) -> (InHandController, InHandMeasurements, i64) {
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow()).unwrap();
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow()).unwrap();
    let mut m = InHandMeasurements {
        joints: Vector4::new(ql[0], ql[1], qr[0], qr[1]),
        camera: Some(ObjectEstimate { t_ns: 0, x: 0.104, y: 0.0, theta: 0.0 }),
    };
    let mut controller = InHandController::new(config).unwrap();
    Controller::reset(&mut controller, 0, &m).unwrap();
    let mut t = 0;
    // Without latency as the bench always ran: one frame at 0, up to the first rotating tick.
    while controller.phase() != Phase::Rotating || (latency_ms > 0 && t < 40 * MS) {
        t += MS;
        if latency_ms > 0 {
            m.camera = Some(ObjectEstimate { t_ns: (t - latency_ms * MS).max(0), x: 0.104, y: 0.0, theta: 0.0 });
        }
        Controller::update(&mut controller, t, PERIOD, &m).unwrap();
    }
    (controller, m, t)
}

fn bench(c: &mut Criterion) {
    let (controller, mut m, t) = rotating(InHandConfig::paper(0.0502), 0);
    m.camera = Some(ObjectEstimate { t_ns: t, x: 0.104, y: 0.0, theta: 0.05 });
    tick(c, "inhand_tick_rotating", &controller, &m, t);
    let estimator = InHandConfig { belief: Belief::Estimator, ..InHandConfig::paper(0.0502) };
    let (controller, m, t) = rotating(estimator, 20);
    // The newest frame is the one already fused: a tick of prediction only.
    tick(c, "inhand_tick_rotating_estimator", &controller, &m, t);
    let mut late = m;
    late.camera = Some(ObjectEstimate { t_ns: t + MS - 20 * MS, x: 0.104, y: 0.0, theta: 0.05 });
    tick(c, "inhand_tick_estimator_fuses_20ms_late_frame", &controller, &late, t);
}

fn tick(c: &mut Criterion, name: &str, controller: &InHandController, m: &InHandMeasurements, t: i64) {
    c.bench_function(name, |b| {
        b.iter_batched_ref(
            || controller.clone(),
            |ctl| Controller::update(ctl, black_box(t + MS), PERIOD, black_box(m)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
