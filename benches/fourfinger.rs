//! Criterion bench of one tick of the four-finger regrasp controller ("Regrasping Control
//! by Multi-fingered Robot Hand"), 13 joints, through the `Controller` trait: in the
//! initial grasp (one grasp: kinematics of four fingers, the object's motion from three
//! contacts, the PID and object model, eq. 15 and the exact split, gravity and inertia
//! of the fingers) and during the smooth shift (two grasps over four contacts). Run with
//! `cargo bench -p regrasp-control --bench fourfinger`.
//! The `consecutive_ticks` benches tick one controller as a loop does (in cache).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use regrasp_control::Controller;
use regrasp_control::strategies::fourfinger::{FourFingerController, FourFingerMeasurements, FourFingerPhase};
use regrasp_rtloop::Period;

#[path = "../crates/control/tests/common/four_finger.rs"]
mod four_finger;

const TICK: i64 = 2_000_000;
const PERIOD: Period = Period { nominal_ns: TICK as u64, elapsed_ns: TICK as u64, measured_ns: TICK as u64 };

#[path = "common/cpu_time.rs"]
mod cpu_time;

fn bench(c: &mut Criterion<cpu_time::ThreadCpuTime>) {
    let m = FourFingerMeasurements { joints: four_finger::grasp_joints(), tip_forces: [[0.3, 0.1, 1.0]; 4] };
    let mut controller = FourFingerController::new(four_finger::config(), four_finger::hand()).unwrap();
    Controller::reset(&mut controller, 0, &m).unwrap();
    let mut t = 0;
    Controller::update(&mut controller, t, PERIOD, &m).unwrap();
    let initial = controller;
    let t_initial = t;
    while controller.phase() != FourFingerPhase::Shifting {
        t += TICK;
        Controller::update(&mut controller, t, PERIOD, &m).unwrap();
    }
    let shifting = controller;
    for (name, state, t0) in
        [("fourfinger_tick_initial", initial, t_initial), ("fourfinger_tick_shifting", shifting, t)]
    {
        c.bench_function(name, |b| {
            b.iter_batched_ref(
                || state,
                |ctl| Controller::update(ctl, black_box(t0 + TICK), PERIOD, black_box(&m)).unwrap(),
                criterion::BatchSize::SmallInput,
            )
        });
    }
    // As a control loop runs it: consecutive ticks of one controller (hot in cache),
    // restarted from the saved state every `RUN` ticks so that every tick stays in its
    // phase (the shift lasts 1000 ticks). The benches above tick a fresh copy each time.
    const RUN: u64 = 400;
    for (name, state, t0) in [
        ("fourfinger_consecutive_ticks_initial", initial, t_initial),
        ("fourfinger_consecutive_ticks_shifting", shifting, t),
    ] {
        c.bench_function(name, |b| {
            b.iter_custom(|iters| {
                let mut ctl = state;
                let start = cpu_time::now();
                for i in 0..iters {
                    let k = i % RUN;
                    if k == 0 {
                        ctl = state;
                    }
                    black_box(Controller::update(&mut ctl, t0 + (k as i64 + 1) * TICK, PERIOD, black_box(&m)).unwrap());
                }
                cpu_time::now() - start
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = cpu_time::criterion();
    targets = bench
}
criterion_main!(benches);
