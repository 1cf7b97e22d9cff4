//! A control tick of the impedance law, the reflex and the scoop phase machine never
//! touches the heap: counted by a global allocator wrapper, per thread.

use regrasp_rtloop::alloc_counter::{CountingAllocator, allocations_on_this_thread};

use nalgebra::SVector;
use regrasp_control::Controller;
use regrasp_control::impedance::{GainRateLimit, ImpedanceConfig, ImpedanceLaw, JointGains, Setpoint};
use regrasp_control::strategies::scoop::{ScoopConfig, ScoopController, ScoopPlan};
use regrasp_rtloop::Period;

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const TICK: Period = Period { nominal_ns: 1_000_000, elapsed_ns: 1_000_000, measured_ns: 1_000_000 };

#[test]
fn ticks_do_not_allocate() {
    type V4 = SVector<f64, 4>;
    let cfg = ImpedanceConfig::new(V4::repeat(1.5), GainRateLimit::uniform(2000.0, 20.0).unwrap()).unwrap();
    let mut law = ImpedanceLaw::new(cfg, JointGains::zero(), Setpoint::hold(V4::repeat(0.3)).unwrap());
    let mut scoop = ScoopController::new(ScoopPlan::new(&ScoopConfig::default()).unwrap()).unwrap();
    let rest = *scoop.plan().approach();
    let before = allocations_on_this_thread();
    let mut sink = 0.0;
    for n in 0..2000i64 {
        let t = n as f64 * 1e-3;
        let q = rest + V4::repeat(if n > 50 { 0.05 } else { 0.0 });
        let out = law.update(t, &q, &V4::zeros()).unwrap();
        let cmd = scoop.update(n * 1_000_000, TICK, &q).unwrap();
        let err = scoop.update(n * 1_000_000, TICK, &q); // a time error is a value, not a heap message
        sink += out.torque[0] + cmd.torque[1] + cmd.arm.position + err.is_err() as u8 as f64;
        if n == 1000 {
            scoop.reset(n * 1_000_000, &rest).unwrap();
            law.set_target_gains(JointGains::new(V4::repeat(2.0), V4::repeat(0.02)).unwrap());
        }
    }
    let after = allocations_on_this_thread();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "{} allocations in the ticks", after - before);
}
