//! Every controller's `update` under arbitrary measurements (finite, huge, subnormal,
//! NaN, infinite), arbitrary times (also repeated or going back) and calls after an
//! error: a command is finite and within the torque limit, or the update is an error;
//! never a panic. Oracle: the limits of the config, independent of the law.

#[path = "common/throw.rs"]
mod common;

use common::TICK;
use nalgebra::{Vector3, Vector4};
use proptest::prelude::*;
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{InHandConfig, InHandController, InHandMeasurements, ObjectEstimate};
use regrasp_control::strategies::scoop::{Encoders, ScoopConfig, ScoopController, ScoopPlan};
use regrasp_control::strategies::throwcatch::{
    PoseEstimate, ThrowCatchConfig, ThrowCatchController, ThrowCatchMeasurements,
};
use regrasp_kinematics::serial_chain::JointVector;

/// Any f64, with a bias to plausible values and to the extremes.
fn any_value(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => lo..hi,
        1 => prop::num::f64::ANY,
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300, -1e300, 5e-324, 0.0]),
    ]
}

/// A tick's time step: mostly forward, sometimes zero or backwards.
fn step_ns() -> impl Strategy<Value = i64> {
    prop_oneof![8 => 1_000_000i64..1_000_001, 1 => 1i64..50_000_000, 1 => -5_000_000i64..1]
}

fn bounded(torque: &[f64], limit: &[f64]) -> Result<(), String> {
    for (i, (t, l)) in torque.iter().zip(limit).enumerate() {
        if !t.is_finite() || t.abs() > *l {
            return Err(format!("torque[{i}] = {t} with limit {l}"));
        }
    }
    Ok(())
}

/// One in-hand tick: time step, joints, and a camera frame (age, x, y, theta) or none.
type InHandTick = (i64, [f64; 4], Option<(i64, f64, f64, f64)>);
/// One throw-catch tick: time step, q, qd, and a camera pose (position, quaternion) or none.
type ThrowTick = (i64, [f64; 6], [f64; 6], Option<([f64; 3], [f64; 4])>);

fn in_hand_tick() -> impl Strategy<Value = InHandTick> {
    (
        step_ns(),
        [any_value(-2.0, 2.0), any_value(-2.0, 2.0), any_value(-2.0, 2.0), any_value(-2.0, 2.0)],
        prop::option::of((-50_000_000i64..1, any_value(0.05, 0.15), any_value(-0.02, 0.02), any_value(-2.0, 2.0))),
    )
}

fn throw_tick() -> impl Strategy<Value = ThrowTick> {
    (
        step_ns(),
        prop::array::uniform6(any_value(-2.0, 2.0)),
        prop::array::uniform6(any_value(-5.0, 5.0)),
        prop::option::of((prop::array::uniform3(any_value(-0.6, 0.6)), prop::array::uniform4(any_value(-1.0, 1.0)))),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn in_hand_torques_are_finite_and_within_the_servo_limit(
        reset in any::<bool>(),
        ticks in prop::collection::vec(in_hand_tick(), 1..60),
    ) {
        let config = InHandConfig::paper(0.0502);
        let limit = [config.servo.torque_limit; 4];
        let mut c = InHandController::new(config).unwrap();
        let mut t = 0i64;
        if reset {
            let _ = c.reset(t, &InHandMeasurements { joints: Vector4::new(0.5, 1.0, -0.5, -1.0), camera: None });
        }
        for (dt, q, camera) in ticks {
            t = t.saturating_add(dt);
            let camera = camera.map(|(age, x, y, theta)| ObjectEstimate { t_ns: t.saturating_add(age), x, y, theta });
            let m = InHandMeasurements { joints: Vector4::from(q), camera };
            if let Ok(cmd) = c.update(t, TICK, &m) {
                prop_assert!(bounded(cmd.torque.as_slice(), &limit).is_ok(), "{:?}", bounded(cmd.torque.as_slice(), &limit));
            }
        }
    }

    #[test]
    fn throw_catch_torques_are_finite_and_within_the_motor_limits(
        reset in any::<bool>(),
        ticks in prop::collection::vec(throw_tick(), 1..40),
    ) {
        let chain = common::arm();
        let config = ThrowCatchConfig::default();
        let dof = chain.dof();
        let limit: Vec<f64> = config.torque_limit.iter().take(dof).copied().collect();
        let mut c = ThrowCatchController::new(chain, config).unwrap();
        let mut t = 0i64;
        if reset {
            let _ = c.reset(t, &common::at_rest(common::start_joints(&chain)));
        }
        for (dt, q, qd, camera) in ticks {
            t = t.saturating_add(dt);
            let camera = camera.and_then(|(p, r)| PoseEstimate::new(t - 1, &Vector3::from(p), &Vector4::from(r)).ok());
            let m = ThrowCatchMeasurements { q: common::jv(&q), qd: common::jv(&qd), camera };
            if let Ok(cmd) = c.update(t, TICK, &m) {
                let torque: Vec<f64> = cmd.torque.iter().take(dof).copied().collect();
                prop_assert!(bounded(&torque, &limit).is_ok(), "{:?}", bounded(&torque, &limit));
                prop_assert!(cmd.gripper.is_finite());
            }
        }
    }

    #[test]
    fn scoop_torques_are_finite_and_within_the_limit(
        reset in any::<bool>(),
        ticks in prop::collection::vec((step_ns(), prop::array::uniform4(any_value(-1.0, 3.0))), 1..80),
    ) {
        let config = ScoopConfig::default();
        let limit = [config.torque_limit; 4];
        let plan = ScoopPlan::new(&config).unwrap();
        let mut c = ScoopController::new(plan).unwrap();
        if reset {
            let _ = c.reset(0, plan.approach());
        }
        let mut t = 0i64;
        for (dt, e) in ticks {
            t = t.saturating_add(dt);
            if let Ok(cmd) = c.update(t, TICK, &Encoders::from(e)) {
                prop_assert!(bounded(cmd.torque.as_slice(), &limit).is_ok(), "{:?}", bounded(cmd.torque.as_slice(), &limit));
                prop_assert!(cmd.arm.position.is_finite() && cmd.arm.velocity.is_finite());
            }
        }
    }
}

/// The finite-but-huge speed the binding's fuzzing found: the computed-torque law
/// overflowed to NaN torques; it is an error now, and the controller still ticks after.
#[test]
fn a_throw_catch_speed_of_1e300_is_an_error_not_a_nan_torque() {
    let chain = common::arm();
    let mut c = ThrowCatchController::new(chain, ThrowCatchConfig::default()).unwrap();
    let mut qd = JointVector::zeros();
    qd[5] = 1e300;
    let q = common::start_joints(&chain);
    let e = c.update(0, TICK, &ThrowCatchMeasurements { q, qd, camera: None }).unwrap_err();
    assert!(e.to_string().contains("overflows"), "{e}");
}

/// Regression (the property above): a joint angle of 2.3e305 rad is finite, but its
/// velocity estimate overflowed and the servo's torque came out NaN; the controller then
/// faulted with an error naming the torque. Now the jump back to 0 implies a joint rate
/// far beyond `max_joint_rate`: it is refused (held on the prediction), then taken up as a
/// step without entering the velocity estimate, so every torque is finite and within the
/// limit.
#[test]
fn an_in_hand_joint_angle_of_1e305_is_refused_as_implausible_not_a_nan_torque() {
    let config = InHandConfig::paper(0.0502);
    let mut c = InHandController::new(config).unwrap();
    let tick = |q: [f64; 4]| InHandMeasurements { joints: Vector4::from(q), camera: None };
    for (k, q) in [[0.0, 2.2840059969263646e305, 0.0, 1.43], [0.0; 4], [0.0; 4]].into_iter().enumerate() {
        let cmd = c.update((k as i64 + 1) * 1_000_000, TICK, &tick(q)).unwrap();
        assert!(cmd.torque.iter().all(|t| t.is_finite() && t.abs() <= config.servo.torque_limit), "{cmd:?}");
    }
    // Both jumps (2.3e305 rad and 1.43 rad in a millisecond) refused once each.
    assert_eq!(c.diagnostics().implausible_readings, 2);
}
