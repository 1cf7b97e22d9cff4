//! Criterion bench of one tick of the high-speed scoop ("High-Speed Scooping through
//! Dynamic Manipulation: Model and Practice") through the `Controller` trait: while
//! approaching (the collision detector watching the encoders, the arm's descent) and
//! while striking (the reflex's impedance law toward the goal, the arm's stop ramp).
//! Run with `cargo bench -p regrasp-control --bench scoop`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use regrasp_control::Controller;
use regrasp_control::strategies::scoop::{ScoopConfig, ScoopController, ScoopPhase, ScoopPlan};
use regrasp_rtloop::Period;

const MS: i64 = 1_000_000;
const PERIOD: Period = Period { nominal_ns: MS as u64, elapsed_ns: MS as u64, measured_ns: MS as u64 };

#[path = "common/cpu_time.rs"]
mod cpu_time;

fn bench(c: &mut Criterion<cpu_time::ThreadCpuTime>) {
    let config = ScoopConfig::default();
    let mut controller = ScoopController::new(ScoopPlan::new(&config).unwrap()).unwrap();
    let rest = *controller.plan().approach();
    Controller::reset(&mut controller, 0, &rest).unwrap();
    let mut t = 0;
    for _ in 0..20 {
        t += MS;
        Controller::update(&mut controller, t, PERIOD, &rest).unwrap();
    }
    let approaching = (controller, t, rest);
    // A deflection of thumb motor 1 by twice the threshold fires the reflex (debounce 2).
    let hit = rest + SVector::<f64, 4>::new(0.0, 2.0 * config.deviation_threshold, 0.0, 0.0);
    while controller.phase() != ScoopPhase::Strike {
        t += MS;
        Controller::update(&mut controller, t, PERIOD, &hit).unwrap();
    }
    for _ in 0..5 {
        t += MS;
        Controller::update(&mut controller, t, PERIOD, &hit).unwrap();
    }
    let striking = (controller, t, hit);
    for (name, (state, t0, m)) in [("scoop_tick_approach", approaching), ("scoop_tick_strike", striking)] {
        c.bench_function(name, |b| {
            b.iter_batched_ref(
                || state,
                |ctl| Controller::update(ctl, black_box(t0 + MS), PERIOD, black_box(&m)).unwrap(),
                criterion::BatchSize::SmallInput,
            )
        });
    }
}

criterion_group! {
    name = benches;
    config = cpu_time::criterion();
    targets = bench
}
criterion_main!(benches);
