//! The native in-hand tick (`regrasp_rtloop::TickKernel` with the in-hand controller as
//! its law, `regrasp_control::tick_laws`) never touches the heap: sensor bank with noise,
//! the camera line, the reset at the first tick, the controller's update in every phase
//! (with the camera's belief and with the estimator's replay of late frames), the record
//! row with the belief, publication and command delay line, counted by the per-thread
//! counting allocator.

use nalgebra::Vector2;
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{Belief, CatchTrigger, InHandConfig, InHandController, Phase};
use regrasp_control::tick_laws::{ControllerLaw, LawState, StopRule};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::alloc_counter::{CountingAllocator, count_allocations};
use regrasp_rtloop::{
    CallPeriod, DelayLine, Gather, KernelSpec, NoiseAt, RawView, RefusalHold, SensorBank, TickKernel, Verdict,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const TICKS: usize = 400;
/// The camera's latency (ns): frames are seen 20 ms after their exposure.
const LATENCY_NS: u64 = 20_000_000;

#[test]
fn the_native_inhand_tick_is_allocation_free_on_the_camera() {
    every_phase_without_allocating(Belief::Camera);
}

#[test]
fn the_native_inhand_tick_is_allocation_free_with_the_estimator() {
    every_phase_without_allocating(Belief::Estimator);
}

/// The grasp's joint angles: both tips on the cube's sides.
fn grasp() -> Vec<f64> {
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow()).unwrap();
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow()).unwrap();
    vec![ql[0], ql[1], qr[0], qr[1]]
}

fn kernel(joints: &mut [f64], ctrl: &mut [f64]) -> TickKernel {
    // View 0: the joints' truth, view 1: the plant's four torques.
    let views = unsafe { vec![RawView::new(joints.as_mut_ptr(), 4), RawView::new(ctrl.as_mut_ptr(), 4)] };
    let all = |view| (0..4).map(|index| Gather { view, index }).collect::<Vec<_>>();
    let bank = SensorBank::new(&[1e-5; 4], f64::INFINITY, NoiseAt::Signal, 1_000_000, 3).unwrap();
    TickKernel::new(KernelSpec {
        views,
        sensed: all(0),
        bank,
        noise: (0..4 * TICKS).map(|i| ((i % 7) as f64 - 3.0) * 1e-6).collect(),
        command: all(1),
        delay_ticks: 1,
        recorded: all(0),
        camera_width: 3,
        extra_width: 1,
        refusal: RefusalHold::Last,
        capacity: TICKS,
    })
    .unwrap()
}

fn every_phase_without_allocating(belief: Belief) {
    let mut config = InHandConfig::paper(0.0502);
    config.catch_trigger = CatchTrigger::Predicted;
    config.belief = belief;
    let mut c = InHandController::new(config).unwrap();
    let (mut joints, mut ctrl) = (grasp(), vec![0.0; 4]);
    let mut kernel = kernel(&mut joints, &mut ctrl);
    let mut camera = DelayLine::new(LATENCY_NS, 3, 64).unwrap();
    let mut period = CallPeriod::default();
    let mut state = LawState::new(StopRule::Never, TICKS);
    let mut seen = [false; 6];
    let mut total = 0;
    for k in 0..TICKS as u64 {
        let t = k * 1_000_000;
        if k % 8 == 0 {
            // A cube that turns at 900 deg/s once rotating starts, seen modulo 90 deg.
            let angle = if k < 20 { 0.0 } else { ((k - 20) as f64 * 1e-3 * 15.7).min(1.57) };
            let wrapped = angle - core::f64::consts::FRAC_PI_2 * (angle / core::f64::consts::FRAC_PI_2).round();
            camera.push(t, &[0.104, 0.0, wrapped]).unwrap();
        }
        let (result, n) = count_allocations(|| {
            let frame = camera.latest(t).unwrap();
            let mut law = ControllerLaw { controller: &mut c, period: &mut period, state: &mut state };
            let end = kernel.tick(t, &mut law, frame);
            kernel.complete(Verdict::Apply);
            end
        });
        total += n;
        assert!(!result.unwrap());
        seen[Controller::phase(&c) as usize] = true;
    }
    assert_eq!(kernel.ticks(), TICKS);
    assert!(state.refusals().is_empty(), "{:?}", state.refusals());
    assert!(seen[Phase::Rotating as usize] && seen[Phase::Releasing as usize] && seen[Phase::Catching as usize]);
    let row = &kernel.rows()[(TICKS - 1) * kernel.row_width()..];
    assert_eq!(row[row.len() - 1], c.theta_obj(), "the record's last value is the belief");
    assert!(ctrl.iter().any(|&x| x != 0.0), "the delayed command reached the plant");
    assert_eq!(total, 0, "{total} allocations in {TICKS} native in-hand ticks");
}
