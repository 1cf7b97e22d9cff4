//! The in-hand controller's tick never touches the heap, in any phase: counted by the
//! per-thread counting allocator of regrasp-rtloop.

use nalgebra::{Vector2, Vector4};
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{
    Belief, CatchTrigger, InHandConfig, InHandController, InHandMeasurements, ObjectEstimate, Phase,
};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::Period;
use regrasp_rtloop::alloc_counter::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const TICK: Period = Period { nominal_ns: 1_000_000, elapsed_ns: 1_000_000, measured_ns: 1_000_000 };

#[test]
fn every_phase_of_the_tick_is_allocation_free() {
    let mut config = InHandConfig::paper(0.0502);
    config.catch_trigger = CatchTrigger::Predicted;
    every_phase_without_allocating(config);
}

#[test]
fn every_phase_of_the_tick_with_the_estimator_is_allocation_free() {
    // The estimator's replay of late frames (20 ms here) included.
    let mut config = InHandConfig::paper(0.0502);
    config.catch_trigger = CatchTrigger::Predicted;
    config.belief = Belief::Estimator;
    every_phase_without_allocating(config);
}

fn every_phase_without_allocating(config: InHandConfig) {
    let mut c = InHandController::new(config).unwrap();
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow()).unwrap();
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow()).unwrap();
    let q = Vector4::new(ql[0], ql[1], qr[0], qr[1]);
    c.reset(0, &InHandMeasurements { joints: q, camera: None }).unwrap();
    let mut seen = [false; 6];
    let mut total = 0;
    for k in 0..400i64 {
        let t = k * 1_000_000;
        // A cube that turns at 900 deg/s once rotating starts, seen modulo 90 deg.
        let angle = if k < 20 { 0.0 } else { ((k - 20) as f64 * 1e-3 * 15.7).min(1.57) };
        let wrapped = angle - core::f64::consts::FRAC_PI_2 * (angle / core::f64::consts::FRAC_PI_2).round();
        // A frame every 8 ms, seen 20 ms after its exposure (the estimator replays them).
        let exposed = (k - 20).max(0) / 8 * 8;
        let wrapped_then = if k < 20 { 0.0 } else { wrapped };
        let camera = if config.belief == Belief::Estimator {
            ObjectEstimate { t_ns: exposed * 1_000_000, x: 0.104, y: 0.0, theta: wrapped_then }
        } else {
            ObjectEstimate { t_ns: t, x: 0.104, y: 0.0, theta: wrapped }
        };
        let m = InHandMeasurements { joints: q, camera: Some(camera) };
        let (command, n) = count_allocations(|| c.update(t, TICK, &m));
        seen[command.unwrap().phase as usize] = true;
        total += n;
    }
    // A NaN measurement takes the fault path, also without allocating.
    let bad = InHandMeasurements { joints: Vector4::new(f64::NAN, 0.0, 0.0, 0.0), camera: None };
    let (result, n) = count_allocations(|| c.update(500_000_000, TICK, &bad));
    assert!(result.is_err() && c.phase() == Phase::Fault);
    total += n;
    assert!(seen[Phase::Rotating as usize] && seen[Phase::Releasing as usize] && seen[Phase::Catching as usize]);
    assert_eq!(total, 0, "{total} allocations in the in-hand tick");
}
