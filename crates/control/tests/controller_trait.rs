//! The `Controller` contract every strategy keeps: `reset(t, m)` then `update` gives the
//! same commands as a first `update` at `t` without a reset (a run starts at its first
//! tick), through the trait and through the strategy's own methods alike. Oracle: the
//! same controller driven the other way.

use nalgebra::{Vector2, Vector4};
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{InHandConfig, InHandController, InHandMeasurements, ObjectEstimate};
use regrasp_control::strategies::scoop::{Encoders, ScoopConfig, ScoopController, ScoopPlan};
use regrasp_kinematics::{PlanarFinger, Side};
use regrasp_rtloop::Period;

const MS: i64 = 1_000_000;
const PERIOD: Period = Period { nominal_ns: MS as u64, elapsed_ns: MS as u64, measured_ns: MS as u64 };

/// Runs `ticks` ticks from `t0` with or without a reset first; the commands.
fn drive<C: Controller>(
    mut c: C,
    reset: bool,
    t0: i64,
    ticks: i64,
    m: impl Fn(i64) -> C::Measurements,
) -> Vec<C::Command> {
    if reset {
        c.reset(t0, &m(t0)).unwrap();
    }
    (0..ticks).map(|k| c.update(t0 + k * MS, PERIOD, &m(t0 + k * MS)).unwrap()).collect()
}

#[test]
fn the_in_hand_run_starts_at_its_first_tick() {
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow()).unwrap();
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow()).unwrap();
    let q = Vector4::new(ql[0], ql[1], qr[0], qr[1]);
    let m = |t: i64| InHandMeasurements {
        joints: q,
        camera: Some(ObjectEstimate { t_ns: t, x: 0.104, y: 0.0, theta: 1e-9 * t as f64 }),
    };
    let new = || InHandController::new(InHandConfig::paper(0.0502)).unwrap();
    let with = drive(new(), true, 7 * MS, 300, m);
    assert_eq!(with, drive(new(), false, 7 * MS, 300, m));
    assert!(with.iter().any(|c| c.phase != with[0].phase), "the run moves through its phases");
}

#[test]
fn the_scoop_starts_at_its_first_tick() {
    let plan = ScoopPlan::new(&ScoopConfig::default()).unwrap();
    let rest = *plan.approach();
    let m = move |t: i64| rest + Encoders::new(0.0, if t > 40 * MS { 0.05 } else { 0.0 }, 0.0, 0.0);
    let with = drive(ScoopController::new(plan).unwrap(), true, 3 * MS, 600, m);
    assert_eq!(with, drive(ScoopController::new(plan).unwrap(), false, 3 * MS, 600, m));
    assert!(with.iter().any(|c| c.fired.is_some()), "the reflex fired");
}
