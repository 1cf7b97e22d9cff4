//! Criterion bench of one tick of the learned spin ("Nonprehensile Manipulation for Rapid
//! Object Spinning via Multisensory Learning from Demonstration") through the `Controller`
//! trait, mid-fling: the profile's interpolation, eq. 9's J^T F_d and the PD; and one tick
//! of finger gaiting (closed-form IK of both fingers). Run with
//! `cargo bench -p regrasp-control --bench spin`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use regrasp_control::Controller;
use regrasp_control::strategies::spin::{
    DiskFrame, GaitingConfig, GaitingController, GaitingPhase, SpinController, SpinMeasurements, SpinPhase,
};
use regrasp_rtloop::Period;

#[path = "../crates/control/tests/common/spin.rs"]
mod common;

const MS: i64 = 1_000_000;
const PERIOD: Period = Period { nominal_ns: MS as u64, elapsed_ns: MS as u64, measured_ns: MS as u64 };

#[path = "common/cpu_time.rs"]
mod cpu_time;

fn bench(c: &mut Criterion<cpu_time::ThreadCpuTime>) {
    let mut spin = SpinController::new(common::config(3.0)).unwrap();
    let m = SpinMeasurements { joints: spin.poses().0, camera: Some(DiskFrame { t_ns: 0, angle: 0.0 }) };
    let mut t = 0;
    Controller::reset(&mut spin, 0, &m).unwrap();
    while Controller::phase(&spin) != SpinPhase::Spin {
        t += MS;
        Controller::update(&mut spin, t, PERIOD, &m).unwrap();
    }
    // Consecutive ticks of the fling (it lasts 450 ticks), from a fresh copy every 400:
    // copying the controller (its table) is not timed.
    c.bench_function("spin_tick_fling", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut done = 0;
            while done < iters {
                let mut ctl = spin.clone();
                let n = (iters - done).min(400);
                let start = cpu_time::now();
                for k in 1..=n as i64 {
                    black_box(Controller::update(&mut ctl, black_box(t + k * MS), PERIOD, black_box(&m)).unwrap());
                }
                total += cpu_time::now() - start;
                done += n;
            }
            total
        })
    });
    let mut gait = GaitingController::new(GaitingConfig::default()).unwrap();
    let q = gait.hand().pose(gait.hand().contact_radius(), 0.0).unwrap();
    let m = SpinMeasurements { joints: q, camera: Some(DiskFrame { t_ns: 0, angle: 0.0 }) };
    let mut t = 0;
    while Controller::phase(&gait) != GaitingPhase::Turn {
        t += MS;
        let frame = SpinMeasurements { camera: Some(DiskFrame { t_ns: t - t % (80 * MS), angle: 0.0 }), ..m };
        Controller::update(&mut gait, t, PERIOD, &frame).unwrap();
    }
    c.bench_function("gaiting_tick_turn", |b| {
        b.iter_batched_ref(
            || gait.clone(),
            |ctl| Controller::update(ctl, black_box(t + MS), PERIOD, black_box(&m)).unwrap(),
            criterion::BatchSize::SmallInput,
        )
    });
}

criterion_group! {
    name = benches;
    config = cpu_time::criterion();
    targets = bench
}
criterion_main!(benches);
