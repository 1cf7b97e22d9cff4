//! Criterion benches of one control tick: the impedance law alone and the whole scoop
//! phase machine ("High-Speed Scooping through Dynamic Manipulation: Model and
//! Practice") through the `Controller` trait, both on the gripper's four motors. Run
//! with `cargo bench -p regrasp-control --bench impedance`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::SVector;
use regrasp_control::Controller;
use regrasp_control::impedance::{GainRateLimit, ImpedanceConfig, ImpedanceLaw, JointGains, Setpoint};
use regrasp_control::strategies::scoop::{ScoopConfig, ScoopController, ScoopPlan};
use regrasp_rtloop::Period;

type V4 = SVector<f64, 4>;

fn bench(c: &mut Criterion) {
    let cfg = ImpedanceConfig::new(V4::repeat(1.5), GainRateLimit::uniform(2000.0, 20.0).unwrap()).unwrap();
    let gains = JointGains::from_cascade(V4::new(100.0, 100.0, 50.0, 50.0), V4::repeat(0.024)).unwrap();
    let mut law = ImpedanceLaw::new(cfg, gains, Setpoint::hold(V4::new(1.1, 0.6, 0.8, 1.6)).unwrap());
    let q = V4::new(1.0, 0.5, 0.7, 1.5);
    let qd = V4::new(3.0, -1.0, 0.5, 0.0);
    let mut t = 0.0;
    c.bench_function("impedance_law_tick", |b| {
        b.iter(|| {
            t += 1e-3;
            law.update(black_box(t), black_box(&q), black_box(&qd)).unwrap()
        })
    });

    let plan = ScoopPlan::new(&ScoopConfig::default()).unwrap();
    let mut scoop = ScoopController::new(plan).unwrap();
    let approach = *plan.approach();
    let period = Period { nominal_ns: 1_000_000, elapsed_ns: 1_000_000, measured_ns: 1_000_000 };
    let mut t = 0;
    // The phase machine in its approach (detector armed, arm descending): the tick a
    // real robot runs most.
    c.bench_function("scoop_controller_tick", |b| {
        b.iter(|| {
            if t > 150_000_000 {
                Controller::reset(&mut scoop, 0, &approach).unwrap();
                t = 0;
            }
            t += 1_000_000;
            Controller::update(&mut scoop, black_box(t), period, black_box(&approach)).unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
