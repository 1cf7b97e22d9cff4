//! The native lockstep tick (`regrasp_rtloop::TickKernel` with the spin controller as its
//! law, `regrasp_control::tick_laws`) never touches the heap: sensor bank with noise,
//! camera line, controller update, record row, publication and command delay line,
//! counted by the per-thread counting allocator over thousands of ticks in every phase.

#[path = "common/spin.rs"]
mod common;

use regrasp_control::Controller;
use regrasp_control::strategies::spin::SpinController;
use regrasp_control::tick_laws::{ControllerLaw, LawState, StopRule};
use regrasp_rtloop::alloc_counter::{CountingAllocator, count_allocations};
use regrasp_rtloop::{
    CallPeriod, DelayLine, Gather, KernelSpec, NoiseAt, RawView, RefusalHold, SensorBank, TickKernel, Verdict,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const TICKS: usize = 4000;

#[test]
fn the_native_spin_tick_is_allocation_free() {
    let mut c = SpinController::new(common::config(core::f64::consts::PI)).unwrap();
    // View 0: the joints' truth (the open pose), view 1: the plant's four torques.
    let mut joints: Vec<f64> = c.poses().0.as_slice().to_vec();
    let mut ctrl = vec![0.0; 4];
    let views = unsafe { vec![RawView::new(joints.as_mut_ptr(), 4), RawView::new(ctrl.as_mut_ptr(), 4)] };
    let all = |view| (0..4).map(|index| Gather { view, index }).collect::<Vec<_>>();
    let bank = SensorBank::new(&[1e-4; 4], f64::INFINITY, NoiseAt::Counts, 0, 1).unwrap();
    let mut kernel = TickKernel::new(KernelSpec {
        views,
        sensed: all(0),
        bank,
        noise: (0..4 * TICKS).map(|i| ((i % 7) as f64 - 3.0) * 0.2).collect(),
        command: all(1),
        delay_ticks: 1,
        recorded: all(0),
        camera_width: 1,
        extra_width: 0,
        refusal: RefusalHold::Last,
        capacity: TICKS,
    })
    .unwrap();
    let mut camera = DelayLine::new(20_000_000, 1, 64).unwrap();
    let mut period = CallPeriod::default();
    let mut state = LawState::new(StopRule::PhaseHeld { phase: 6, hold: 1.0 }, TICKS);
    let mut phases = [false; 8];
    let mut total = 0;
    for k in 0..TICKS as u64 {
        let t = k * 1_000_000;
        if t % 80_000_000 == 0 {
            // A disk turning at 3 rad/s after 1.5 s, wrapped.
            let angle = (3.0 * (t as f64 * 1e-9 - 1.5)).max(0.0);
            camera.push(t, &[angle - core::f64::consts::TAU * (angle / core::f64::consts::TAU).round()]).unwrap();
        }
        let (result, n) = count_allocations(|| {
            let seen = camera.latest(t).unwrap();
            let mut law = ControllerLaw { controller: &mut c, period: &mut period, state: &mut state };
            let end = kernel.tick(t, &mut law, seen);
            kernel.complete(Verdict::Apply);
            end
        });
        total += n;
        result.unwrap();
        phases[Controller::phase(&c) as usize] = true;
    }
    assert_eq!(kernel.ticks(), TICKS);
    assert!(phases.iter().filter(|&&p| p).count() >= 4, "{phases:?}");
    assert!(ctrl.iter().any(|&x| x != 0.0), "the delayed command reached the plant");
    assert_eq!(total, 0, "{total} allocations in {TICKS} native ticks");
}
