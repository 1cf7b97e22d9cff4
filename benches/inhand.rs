//! Criterion bench of one tick of the in-hand regrasp controller ("Dynamic In-Hand
//! Regrasping Using a High-Speed Robot Hand and High-Speed Vision") through the
//! `Controller` trait, while rotating: eq. 13 for both fingers from the camera's
//! estimate, the rate cap and the servo; and the same tick with the state estimator
//! (`Belief::Estimator`): one without a new frame (the rolling kinematics' rate and the
//! filter's prediction), and ones that fuse a frame exposed 20 or 30 ms before (the
//! replay of 20 or 30 ticks of history); and, as a control loop runs them, consecutive
//! estimator ticks of one controller with a 120 fps frame every 8 ticks, 20 ms late (the
//! mean tick of that loop).
//! Run with `cargo bench -p regrasp-control --bench inhand`.
//!
//! Timed in the bench thread's CPU time (`common/cpu_time.rs`: the shared VM's other
//! processes do not count). The single-tick benches tick fresh copies in batches of
//! [`WARM_BATCH`]: a control loop's state stays in cache between its ticks, and a batch
//! of a few hundred kB stays in L2 where criterion's default batches (thousands of copies)
//! would time cache misses; the clock's read is spread over the batch.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector4};
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{
    Belief, InHandConfig, InHandController, InHandMeasurements, ObjectEstimate, Phase,
};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::Period;

#[path = "common/cpu_time.rs"]
mod cpu_time;

const MS: i64 = 1_000_000;
/// Fresh copies ticked per timed batch (each copy about 12 kB with its 128-tick history).
const WARM_BATCH: u64 = 32;
/// Consecutive ticks before the loop bench restarts from the saved state.
const RUN: i64 = 400;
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

fn bench(c: &mut Criterion<cpu_time::ThreadCpuTime>) {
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
    let (controller30, m30, t30) = rotating(estimator, 30);
    let mut late30 = m30;
    late30.camera = Some(ObjectEstimate { t_ns: t30 + MS - 30 * MS, x: 0.104, y: 0.0, theta: 0.05 });
    tick(c, "inhand_tick_estimator_fuses_30ms_late_frame", &controller30, &late30, t30);
    loop_of_ticks(c, "inhand_estimator_loop_120fps_20ms_mean_tick", &controller, m, t);
}

fn tick(
    c: &mut Criterion<cpu_time::ThreadCpuTime>,
    name: &str,
    controller: &InHandController,
    m: &InHandMeasurements,
    t: i64,
) {
    c.bench_function(name, |b| {
        b.iter_batched_ref(
            || controller.clone(),
            |ctl| Controller::update(ctl, black_box(t + MS), PERIOD, black_box(m)).unwrap(),
            criterion::BatchSize::NumIterations(WARM_BATCH),
        )
    });
}

/// One controller ticked on (the fingers held still, so it keeps rotating), a frame exposed
/// every 8 ticks and seen 20 ms later; restarted from `controller` every [`RUN`] ticks.
fn loop_of_ticks(
    c: &mut Criterion<cpu_time::ThreadCpuTime>,
    name: &str,
    controller: &InHandController,
    mut m: InHandMeasurements,
    t0: i64,
) {
    c.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut ctl = controller.clone();
            let start = cpu_time::now();
            for i in 0..iters {
                let k = (i as i64) % RUN;
                if k == 0 {
                    ctl.clone_from(controller);
                }
                let t = t0 + (k + 1) * MS;
                let exposed = t - 20 * MS;
                m.camera =
                    Some(ObjectEstimate { t_ns: exposed - exposed.rem_euclid(8 * MS), x: 0.104, y: 0.0, theta: 0.0 });
                black_box(Controller::update(&mut ctl, black_box(t), PERIOD, black_box(&m)).unwrap());
            }
            cpu_time::now() - start
        })
    });
}

criterion_group! {
    name = benches;
    config = cpu_time::criterion();
    targets = bench
}
criterion_main!(benches);
