//! The native lockstep tick of the four-finger controller (`regrasp_rtloop::TickKernel`
//! with two sensor banks, the encoders' and the fingertip forces', and a command gain;
//! `regrasp_control::tick_laws`) never touches the heap, through the initial grasp, the
//! shift and the final grasp, counted by the per-thread counting allocator.

#[path = "common/four_finger.rs"]
mod four_finger;

use regrasp_control::Controller;
use regrasp_control::strategies::fourfinger::{FourFingerConfig, FourFingerController, FourFingerMeasurements};
use regrasp_control::tick_laws::{ControllerLaw, LawState, StopRule};
use regrasp_rtloop::alloc_counter::{CountingAllocator, count_allocations};
use regrasp_rtloop::{
    CallPeriod, ExtraBank, Gather, KernelOptions, KernelSpec, NoiseAt, RawView, RefusalHold, SensorBank, TickKernel,
    Verdict,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const TICKS: usize = 2500;
const PERIOD_NS: u64 = 2_000_000;

#[test]
fn the_native_four_finger_tick_is_allocation_free() {
    let config = FourFingerConfig { t0: 1.0, tf: 3.0, ..four_finger::config() };
    let mut c = FourFingerController::new(config, four_finger::hand()).unwrap();
    let joints = four_finger::grasp_joints();
    let push = [[0.3, 0.1, 1.0]; 4];
    Controller::reset(&mut c, 0, &FourFingerMeasurements { joints, tip_forces: push }).unwrap();
    // View 0: the joints' truth, view 1: the fingertip forces' truth, view 2: the torques.
    let mut q = joints.to_vec();
    let mut forces: Vec<f64> = push.iter().flatten().copied().collect();
    let mut ctrl = vec![0.0; 13];
    let views = unsafe {
        vec![
            RawView::new(q.as_mut_ptr(), 13),
            RawView::new(forces.as_mut_ptr(), 12),
            RawView::new(ctrl.as_mut_ptr(), 13),
        ]
    };
    let all = |view, n| (0..n).map(|index| Gather { view, index }).collect::<Vec<_>>();
    let spec = KernelSpec {
        views,
        sensed: all(0, 13),
        bank: SensorBank::new(&[1e-5; 13], f64::INFINITY, NoiseAt::Counts, 0, 1).unwrap(),
        noise: Vec::new(),
        command: all(2, 13),
        delay_ticks: 1,
        recorded: all(0, 13),
        camera_width: 0,
        extra_width: 12,
        refusal: RefusalHold::Last,
        capacity: TICKS,
    };
    let ft = ExtraBank {
        sensed: all(1, 12),
        bank: SensorBank::new(&[1e-3; 12], 20.0, NoiseAt::Signal, 4_000_000, 5).unwrap(),
        noise: (0..12 * TICKS).map(|i| ((i % 5) as f64 - 2.0) * 0.3).collect(),
    };
    let options = KernelOptions { banks: vec![ft], command_gain: 0.9 };
    let mut kernel = TickKernel::with_options(spec, options).unwrap();
    let mut period = CallPeriod::default();
    let last_ns = (TICKS as u64 - 1) * PERIOD_NS;
    let mut state = LawState::new(StopRule::LastTick { last_ns }, TICKS);
    let mut phases = [false; 3];
    let mut total = 0;
    let mut end = false;
    for k in 0..TICKS as u64 {
        let (result, n) = count_allocations(|| {
            let mut law = ControllerLaw { controller: &mut c, period: &mut period, state: &mut state };
            let end = kernel.tick(k * PERIOD_NS, &mut law, None);
            kernel.complete(Verdict::Apply);
            end
        });
        total += n;
        end = result.unwrap();
        phases[Controller::phase(&c) as usize] = true;
    }
    assert!(end, "the stop rule ends the run at its last tick");
    assert_eq!(state.refusals().len(), 0);
    assert_eq!(phases, [true; 3], "initial, shifting and final grasps ticked");
    assert!(ctrl.iter().any(|&x| x != 0.0), "the delayed command reached the plant");
    let row = &kernel.rows()[(TICKS - 1) * kernel.row_width()..];
    // t, phase, 13 joints recorded, 13 commands, 13 + 12 readings, 12 grasping parameters.
    assert_eq!(row.len(), 2 + 13 + 13 + 25 + 12);
    assert!(row[2 + 13 + 13 + 25..].iter().all(|v| v.is_finite()), "the grasping parameters recorded");
    assert_eq!(total, 0, "{total} allocations in {TICKS} native ticks");
}
