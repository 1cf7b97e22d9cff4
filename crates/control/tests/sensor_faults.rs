//! What the controllers do on a faulty camera: a NaN frame is refused once and makes a
//! safe stop (the `Fault` phase), whose hold runs on the encoders alone from the next
//! tick however long the camera keeps sending NaN; a stale frame holds the in-hand
//! rotation until a fresh one comes. Oracles: the phase, the torque limit, and the
//! references (frozen while holding, moving again after).

#[path = "common/throw.rs"]
mod common;

use common::{TICK, at_rest};
use nalgebra::{Vector2, Vector3, Vector4};
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{
    HandJoints, InHandConfig, InHandController, InHandMeasurements, ObjectEstimate, Phase,
};
use regrasp_control::strategies::throwcatch::{
    Phase as ThrowPhase, PoseEstimate, ThrowCatchConfig, ThrowCatchController, ThrowCatchMeasurements,
};
use regrasp_kinematics::serial_chain::JointVector;
use regrasp_kinematics::{PlanarFinger, Side};

const MS: i64 = 1_000_000;

/// The fingers grasping the paper's cube A at x = 86 mm.
fn grasping_joints() -> HandJoints {
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0251), left.side().grasping_elbow()).unwrap();
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0251), right.side().grasping_elbow()).unwrap();
    Vector4::new(ql[0], ql[1], qr[0], qr[1])
}

fn frame(t_ns: i64, theta: f64) -> Option<ObjectEstimate> {
    Some(ObjectEstimate { t_ns, x: 0.086, y: 0.0, theta })
}

/// A controller 10 ms into rotating, fed a fresh frame every tick.
fn rotating_in_hand() -> (InHandController, HandJoints, i64) {
    let config = InHandConfig::paper(0.0502);
    let mut c = InHandController::new(config).unwrap();
    let q = grasping_joints();
    c.reset(0, &InHandMeasurements { joints: q, camera: None }).unwrap();
    let mut t = 0;
    while t < config.grasp_duration_ns + 10 * MS {
        t += MS;
        c.update(t, TICK, &InHandMeasurements { joints: q, camera: frame(t - MS, 0.0) }).unwrap();
    }
    assert_eq!(c.phase(), Phase::Rotating);
    (c, q, t)
}

#[test]
fn a_nan_frame_makes_an_in_hand_safe_stop_that_holds_on_the_encoders() {
    let (mut c, q, mut t) = rotating_in_hand();
    let limit = InHandConfig::paper(0.0502).servo.torque_limit;
    t += MS;
    let nan = InHandMeasurements { joints: q, camera: frame(t, f64::NAN) };
    let err = c.update(t, TICK, &nan).unwrap_err();
    assert!(err.to_string().contains("camera.theta"), "{err}");
    assert_eq!(c.phase(), Phase::Fault);
    // The camera keeps sending NaN: the hold is commanded from the very next tick.
    let mut held = None;
    for _ in 0..50 {
        t += MS;
        let cmd = c.update(t, TICK, &InHandMeasurements { joints: q, camera: frame(t, f64::NAN) }).unwrap();
        assert_eq!(cmd.phase, Phase::Fault);
        assert!(cmd.torque.iter().all(|x| x.is_finite() && x.abs() <= limit), "{:?}", cmd.torque);
        assert_eq!(*held.get_or_insert(cmd.reference), cmd.reference, "the references are frozen");
    }
}

#[test]
fn a_stale_camera_holds_the_in_hand_rotation_until_a_fresh_frame() {
    let (mut c, q, mut t) = rotating_in_hand();
    let max_age = InHandConfig::paper(0.0502).max_camera_age_ns;
    let last = t - MS;
    // The camera stops: its newest frame ages.
    let mut references = Vec::new();
    while t - last <= max_age + 5 * MS {
        t += MS;
        let cmd = c.update(t, TICK, &InHandMeasurements { joints: q, camera: frame(last, 0.0) }).unwrap();
        references.push((t - last, cmd.reference));
    }
    let stale = c.diagnostics().stale_ticks;
    assert_eq!(stale as usize, references.iter().filter(|(age, _)| *age > max_age).count());
    assert!(stale >= 5);
    let frozen: Vec<_> = references.iter().filter(|(age, _)| *age > max_age).map(|(_, r)| *r).collect();
    assert!(frozen.windows(2).all(|w| w[0] == w[1]), "the rotation holds while the frame is stale");
    assert_eq!(c.phase(), Phase::Rotating);
    // A fresh frame: eq. 13 moves the references again.
    t += MS;
    let cmd = c.update(t, TICK, &InHandMeasurements { joints: q, camera: frame(t - MS, 0.0) }).unwrap();
    assert_ne!(cmd.reference, *frozen.last().unwrap());
    assert_eq!(c.diagnostics().stale_ticks, stale);
}

/// Runs `c` and a twin fed the clean joints `q` for `ticks` ticks from `t`; `c` sees
/// `reading(k)` at tick `k` instead. Returns both commands' torques per tick.
fn beside_a_clean_twin(
    c: &mut InHandController,
    q: HandJoints,
    t: i64,
    ticks: i64,
    reading: impl Fn(i64) -> HandJoints,
) -> Vec<(HandJoints, HandJoints)> {
    let mut twin = c.clone();
    (1..=ticks)
        .map(|k| {
            let t = t + k * MS;
            let faulty =
                c.update(t, TICK, &InHandMeasurements { joints: reading(k), camera: frame(t - MS, 0.0) }).unwrap();
            let clean = twin.update(t, TICK, &InHandMeasurements { joints: q, camera: frame(t - MS, 0.0) }).unwrap();
            (faulty.torque, clean.torque)
        })
        .collect()
}

#[test]
fn a_one_tick_encoder_spike_is_refused_and_the_rotation_goes_on_as_without_it() {
    let (mut c, q, t) = rotating_in_hand();
    let bound = c.config().max_joint_rate * 1e-3;
    // 0.2 rad in one 1 ms tick: 200 rad/s, twice the bound. The joints stand still, so the
    // prediction is the clean reading and the commands are the clean twin's bit for bit.
    let spiked = |k: i64| if k == 3 { q + Vector4::new(0.2, 0.0, 0.0, 0.0) } else { q };
    for (faulty, clean) in beside_a_clean_twin(&mut c, q, t, 10, spiked) {
        assert_eq!(faulty, clean);
    }
    assert_eq!(c.diagnostics().implausible_readings, 1);
    assert_eq!(c.phase(), Phase::Rotating);
    // Under the bound (half of it) a spike is a reading like any other: it moves the command.
    let (mut c, q, t) = rotating_in_hand();
    let small = |k: i64| if k == 3 { q + Vector4::new(0.5 * bound, 0.0, 0.0, 0.0) } else { q };
    let torques = beside_a_clean_twin(&mut c, q, t, 4, small);
    assert_ne!(torques[2].0, torques[2].1);
    assert_eq!(c.diagnostics().implausible_readings, 0);
}

#[test]
fn a_stuck_count_that_jumps_back_is_refused_once_then_taken_up_as_a_step() {
    let (mut c, q, t) = rotating_in_hand();
    // From tick 3 the reading sits 0.2 rad on (a count catching up after it was stuck).
    let step = Vector4::new(0.0, 0.2, 0.0, 0.0);
    let stepped = |k: i64| if k >= 3 { q + step } else { q };
    let torques = beside_a_clean_twin(&mut c, q, t, 8, stepped);
    assert_eq!(torques[2].0, torques[2].1, "the first jumped reading is held on the prediction");
    assert_ne!(torques[3].0, torques[3].1, "the next one is taken up");
    assert_eq!(c.diagnostics().implausible_readings, 1);
    let limit = c.config().servo.torque_limit;
    assert!(torques.iter().all(|(f, _)| f.iter().all(|x| x.is_finite() && x.abs() <= limit)));
    assert_eq!(c.phase(), Phase::Rotating);
}

#[test]
fn a_nan_frame_makes_a_throw_catch_safe_stop_that_holds_on_the_encoders() {
    let chain = common::arm();
    let config = ThrowCatchConfig::default();
    let limit: Vec<f64> = config.torque_limit.iter().take(chain.dof()).copied().collect();
    let mut c = ThrowCatchController::new(chain, config).unwrap();
    let q = common::start_joints(&chain);
    let qd = JointVector::zeros();
    c.reset(0, &at_rest(q)).unwrap();
    let nan = |t: i64| PoseEstimate::new(t, &Vector3::new(f64::NAN, 0.0, 0.1), &Vector4::new(1.0, 0.0, 0.0, 0.0));
    let estimate = nan(0).unwrap();
    let err = c.update(MS, TICK, &ThrowCatchMeasurements { q, qd, camera: Some(estimate) }).unwrap_err();
    assert!(err.to_string().contains("camera.x"), "{err}");
    assert_eq!(c.phase(), ThrowPhase::Fault);
    for k in 2..50 {
        let camera = Some(nan(k * MS - MS).unwrap());
        let cmd = c.update(k * MS, TICK, &ThrowCatchMeasurements { q, qd, camera }).unwrap();
        assert_eq!(cmd.phase, ThrowPhase::Fault);
        for (i, x) in cmd.torque.iter().take(chain.dof()).enumerate() {
            assert!(x.is_finite() && x.abs() <= limit[i], "torque[{i}] = {x}");
        }
        assert_eq!(cmd.reference.qd, JointVector::zeros(), "the hold is at rest");
    }
}
