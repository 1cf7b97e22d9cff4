//! The spin and gaiting controllers' ticks never touch the heap, in any phase: counted
//! by the per-thread counting allocator of regrasp-rtloop.

#[path = "common/spin.rs"]
mod common;

use common::TICK;
use regrasp_control::Controller;
use regrasp_control::strategies::spin::{
    DiskFrame, GaitingConfig, GaitingController, GaitingPhase, SpinController, SpinMeasurements, SpinPhase,
};
use regrasp_rtloop::alloc_counter::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

/// A disk at rest until `start` (s), then turning at `omega`, seen every 80 ms.
fn frame(t_ns: i64, start: f64, omega: f64) -> DiskFrame {
    let exposed = t_ns - t_ns % 80_000_000;
    let angle = omega * (exposed as f64 * 1e-9 - start).max(0.0);
    DiskFrame { t_ns: exposed, angle: angle - core::f64::consts::TAU * (angle / core::f64::consts::TAU).round() }
}

#[test]
fn every_phase_of_the_spin_tick_is_allocation_free() {
    let mut c = SpinController::new(common::config(core::f64::consts::PI)).unwrap();
    let q = c.poses().0;
    let mut seen = [false; 8];
    let mut total = 0;
    for k in 0..4000i64 {
        let t = k * 1_000_000;
        let m = SpinMeasurements { joints: q, camera: Some(frame(t, 1.5, 3.0)) };
        let (command, n) = count_allocations(|| c.update(t, TICK, &m));
        seen[command.unwrap().phase as usize] = true;
        total += n;
    }
    let bad = SpinMeasurements { joints: nalgebra::Vector4::new(f64::NAN, 0.0, 0.0, 0.0), camera: None };
    let (result, n) = count_allocations(|| c.update(5_000_000_000, TICK, &bad));
    assert!(result.is_err());
    total += n;
    for phase in [SpinPhase::Grasp, SpinPhase::WindUp, SpinPhase::Spin, SpinPhase::Release, SpinPhase::FreeRotation] {
        assert!(seen[phase as usize], "{phase:?} never ran");
    }
    assert!(seen[SpinPhase::Catch as usize] && seen[SpinPhase::Hold as usize]);
    assert_eq!(total, 0, "{total} allocations in the spin tick");
}

#[test]
fn every_phase_of_the_gaiting_tick_is_allocation_free() {
    let mut c = GaitingController::new(GaitingConfig { target: 0.3, ..GaitingConfig::default() }).unwrap();
    let q = c.hand().pose(c.hand().contact_radius() + 0.012, 0.0).unwrap();
    let mut seen = [false; 7];
    let mut total = 0;
    for k in 0..12_000i64 {
        let t = k * 1_000_000;
        // The disk follows the commanded turns roughly: 0.25 rad after 3 s, 0.3 after 7 s.
        let phi = if t < 3_000_000_000 {
            0.0
        } else if t < 7_000_000_000 {
            0.25
        } else {
            0.3
        };
        let m = SpinMeasurements { joints: q, camera: Some(DiskFrame { t_ns: t - t % 80_000_000, angle: phi }) };
        let (command, n) = count_allocations(|| c.update(t, TICK, &m));
        seen[command.unwrap().phase as usize] = true;
        total += n;
    }
    for phase in [GaitingPhase::Measure, GaitingPhase::Reposition, GaitingPhase::Close, GaitingPhase::Turn] {
        assert!(seen[phase as usize], "{phase:?} never ran");
    }
    assert!(seen[GaitingPhase::Open as usize] && seen[GaitingPhase::Hold as usize]);
    assert_eq!(total, 0, "{total} allocations in the gaiting tick");
}
