//! The four-finger controller: its bad inputs are errors naming the quantity before any
//! tick, its tick allocates nothing, and its commands are the grasp mechanics'.

#[path = "common/four_finger.rs"]
mod four_finger;

use four_finger::{config, grasp_joints, hand, tip_target};
use nalgebra::Vector3;
use proptest::prelude::*;
use regrasp_control::Controller;
use regrasp_control::strategies::fourfinger::{
    FourFingerConfig, FourFingerController, FourFingerMeasurements, FourFingerPhase, JOINTS, RegraspMode,
};
use regrasp_kinematics::grasp::friction_angle;
use regrasp_rtloop::Period;
use regrasp_rtloop::alloc_counter::{CountingAllocator, count_allocations};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn period() -> Period {
    Period { elapsed_ns: 2_000_000, nominal_ns: 2_000_000, measured_ns: 2_000_000 }
}

fn at_rest() -> FourFingerMeasurements {
    FourFingerMeasurements { joints: grasp_joints(), tip_forces: [[0.0; 3]; 4] }
}

fn error(c: FourFingerConfig) -> String {
    let mut ctrl = match FourFingerController::new(c, hand()) {
        Ok(ctrl) => ctrl,
        Err(e) => return e.to_string(),
    };
    ctrl.reset(0, &at_rest()).unwrap_err().to_string()
}

#[test]
fn bad_inputs_are_errors_naming_the_quantity() {
    let e = error(FourFingerConfig { t0: 8.0, tf: 8.0, ..config() });
    assert_eq!(e, "regrasp.tf must be > regrasp.t0: got tf = 8 s, t0 = 8 s");
    let e = error(FourFingerConfig { grasp_force: -1.0, ..config() });
    assert_eq!(e, "regrasp.grasp_force must be finite and >= 0 (N), got -1");
    // A slippery pipe (atan 0.3 = 0.29 rad): outside the cone at the start.
    let e = error(FourFingerConfig { friction: 0.3, ..config() });
    assert!(e.starts_with("the grasp is outside the friction cone at the start: finger "), "{e}");
    // Every grasp with the thumb is inside its cone on this hand (the contacts are not
    // coplanar): the four transitions of the campaign are accepted.
    for (initial, last) in
        [([0, 1, 3], [0, 1, 2]), ([0, 1, 2], [0, 1, 3]), ([0, 1, 3], [0, 2, 3]), ([0, 1, 2], [0, 2, 3])]
    {
        let mut c = FourFingerController::new(
            FourFingerConfig { initial_fingers: initial, final_fingers: last, ..config() },
            hand(),
        )
        .unwrap();
        c.reset(0, &at_rest()).unwrap();
    }
    let e = error(FourFingerConfig { final_fingers: [0, 1, 1], ..config() });
    assert!(e.contains("must be three distinct fingers"), "{e}");
}

#[test]
fn a_held_grasp_commands_forces_inside_the_cone_and_joint_torques_j_transpose_f() {
    let mut c = FourFingerController::new(config(), hand()).unwrap();
    let m = at_rest();
    c.reset(0, &m).unwrap();
    let cmd = c.update(0, period(), &m).unwrap();
    assert_eq!(cmd.phase, FourFingerPhase::Initial);
    // The idle middle finger is asked for nothing; the others push inside their cones.
    assert_eq!(cmd.tip_force[2], Vector3::zeros());
    for f in [0, 1, 3] {
        let t = tip_target(f);
        let normal = -Vector3::new(t.x, t.y, 0.0);
        let angle = friction_angle(&cmd.tip_force[f], &normal).unwrap();
        assert!(angle < 0.686f64.atan(), "finger {f}: {angle}");
    }
    // Resultant of the commanded forces holds the pipe's weight (the PID is at rest).
    let sum: Vector3<f64> = cmd.tip_force.iter().sum();
    assert!((sum.z - 0.2182 * 9.81).abs() < 1e-6, "{sum}");
    assert!(sum.xy().norm() < 1e-6, "{sum}");
}

#[test]
fn the_smooth_shift_moves_the_grasping_parameters_linearly() {
    let mut c = FourFingerController::new(config(), hand()).unwrap();
    let m = at_rest();
    c.reset(0, &m).unwrap();
    let mut t = 0;
    while t <= 9_000_000_000i64 {
        let cmd = c.update(t, period(), &m).unwrap();
        let ts = t as f64 * 1e-9;
        let s = ((ts - 6.0) / 2.0).clamp(0.0, 1.0);
        // Pairs (thumb, index) and (thumb, ring | middle) carry h_g, the third none.
        assert!((cmd.reference[0][0] - 1.5 * (1.0 - s)).abs() < 1e-12, "t = {ts}: {}", cmd.reference[0]);
        assert!((cmd.reference[1][1] - 1.5 * s).abs() < 1e-12);
        assert_eq!(cmd.reference[0][2], 0.0);
        let expected = if ts <= 6.0 {
            FourFingerPhase::Initial
        } else if ts < 8.0 {
            FourFingerPhase::Shifting
        } else {
            FourFingerPhase::Final
        };
        assert_eq!(cmd.phase, expected, "t = {ts}");
        t += 250_000_000;
    }
}

#[test]
fn every_phase_of_the_tick_is_allocation_free() {
    for mode in [RegraspMode::Smooth, RegraspMode::Instantaneous] {
        let cfg = FourFingerConfig { mode, t0: 0.1, tf: 0.3, switch_time: 0.2, ..config() };
        let mut c = FourFingerController::new(cfg, hand()).unwrap();
        let mut m = at_rest();
        c.reset(0, &m).unwrap();
        let mut total = 0;
        let mut seen = [false; 3];
        for k in 0..250i64 {
            m.joints[5] += 1e-6 * (k % 3) as f64; // encoders move a little
            m.tip_forces[0] = [0.5, 0.1, 2.0];
            let (cmd, n) = count_allocations(|| c.update(k * 2_000_000, period(), &m));
            seen[cmd.unwrap().phase as usize] = true;
            total += n;
        }
        let mut bad = m;
        bad.joints[3] = f64::NAN;
        let (r, n) = count_allocations(|| c.update(600_000_000, period(), &bad));
        assert!(r.is_err());
        total += n;
        assert!(seen[FourFingerPhase::Final as usize]);
        assert_eq!(total, 0, "{total} allocations in the four-finger tick ({mode:?})");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn torques_are_finite_and_within_the_limit(
        dq in proptest::collection::vec(-0.2..0.2f64, JOINTS),
        forces in proptest::collection::vec(-20.0..20.0f64, 12),
        steps in 1usize..40,
    ) {
        let mut c = FourFingerController::new(config(), hand()).unwrap();
        let mut m = at_rest();
        c.reset(0, &m).unwrap();
        for k in 1..=steps {
            let q0 = grasp_joints();
            for (j, d) in dq.iter().enumerate() {
                m.joints[j] = q0[j] + d * (k as f64 / steps as f64);
            }
            for (i, f) in forces.iter().enumerate() {
                m.tip_forces[i / 3][i % 3] = *f;
            }
            match c.update(k as i64 * 2_000_000, period(), &m) {
                Ok(cmd) => {
                    for &tau in cmd.torque.iter() {
                        prop_assert!(tau.is_finite() && tau.abs() <= 0.75, "torque {tau}");
                    }
                }
                // A grasp the random motion made degenerate is an error, never a NaN.
                Err(e) => prop_assert!(!e.to_string().is_empty()),
            }
        }
    }
}

proptest! {
    #[test]
    fn the_object_displacement_is_recovered_from_its_contacts_motion(
        p in proptest::collection::vec(-0.05..0.05f64, 12),
        twist in proptest::collection::vec(-1e-3..1e-3f64, 6),
        n in 3usize..=4,
    ) {
        use regrasp_control::strategies::fourfinger::object_displacement;
        let contacts: [Vector3<f64>; 4] = core::array::from_fn(|k| Vector3::new(p[3 * k], p[3 * k + 1], p[3 * k + 2]));
        let area = 0.5 * (contacts[1] - contacts[0]).cross(&(contacts[2] - contacts[0])).norm();
        prop_assume!(area > 2e-4);
        let (dp, dw) = (Vector3::new(twist[0], twist[1], twist[2]), Vector3::new(twist[3], twist[4], twist[5]));
        // Each contact's material point moves with the rigid twist: dp + dw x c (eq. 9).
        let moves: [Vector3<f64>; 4] = core::array::from_fn(|k| dp + dw.cross(&contacts[k]));
        let d = object_displacement(&contacts, &moves, n).unwrap();
        for k in 0..6 {
            prop_assert!((d[k] - twist[k]).abs() < 1e-9, "component {k}: {} vs {}", d[k], twist[k]);
        }
    }
}

#[test]
fn during_the_shift_eq_22_recovers_each_grasps_parameters_from_the_composite_forces() {
    // The sensors read exactly what the last tick asked for: eq. 22 on the shared
    // fingers (thumb and index), then the exact split per grasp, must give back each
    // grasp's reference (the shared pair's force split in the shares of eqs. 20-21),
    // to the one tick the reference moved since (1.5 N over 2 s: 1.5 mN a tick).
    let cfg = FourFingerConfig { t0: 0.1, tf: 2.1, switch_time: 1.1, kf: 0.0, ..config() };
    let mut c = FourFingerController::new(cfg, hand()).unwrap();
    let mut m = at_rest();
    c.reset(0, &m).unwrap();
    let rotations: Vec<_> = (0..4).map(|f| *c.hand().finger_state(f, &m.joints).unwrap().rotation()).collect();
    let mut checked = 0;
    for k in 0..1100i64 {
        let cmd = c.update(k * 2_000_000, period(), &m).unwrap();
        if cmd.phase == FourFingerPhase::Shifting && k % 50 == 0 {
            for g in 0..2 {
                for p in 0..3 {
                    let (meas, reference) = (cmd.measured[g][p], cmd.reference[g][p]);
                    assert!((meas - reference).abs() < 3e-3, "tick {k}, grasp {g}, pair {p}: {meas} vs {reference}");
                }
            }
            checked += 1;
        }
        for ((reading, rotation), force) in m.tip_forces.iter_mut().zip(&rotations).zip(&cmd.tip_force) {
            let local = rotation.transpose() * force;
            *reading = [local.x, local.y, local.z];
        }
    }
    assert!(checked >= 15, "{checked}");
}

#[test]
fn both_modes_make_the_same_approach_before_their_transition_starts() {
    use regrasp_control::strategies::fourfinger::{approach_end, approach_force};
    let smooth = FourFingerConfig { mode: RegraspMode::Smooth, ..config() };
    let inst = FourFingerConfig { mode: RegraspMode::Instantaneous, ..config() };
    assert_eq!(approach_end(&smooth), Some(smooth.t0));
    assert_eq!(approach_end(&inst), Some(inst.switch_time));
    // The same push at the same time before each transition's start.
    for dt in [0.6, 0.5, 0.25, 0.1, 0.0] {
        let a = approach_force(&smooth, smooth.t0, smooth.t0 - dt);
        let b = approach_force(&inst, inst.switch_time, inst.switch_time - dt);
        assert_eq!(a, b, "{dt} s before the start");
    }
    assert!(approach_force(&inst, inst.switch_time, inst.switch_time - 0.1) > 0.0);
    let striking = FourFingerConfig { instantaneous_approach: false, ..inst };
    assert_eq!(approach_end(&striking), None);
    assert_eq!(approach_end(&FourFingerConfig { mode: RegraspMode::Hold, ..config() }), None);
}

/// A finger's state written over its state at other joints (as the tick keeps its two
/// buffers) is the fresh state, bit for bit.
#[test]
fn a_finger_state_written_in_place_is_the_fresh_one() {
    let hand = hand();
    let q = grasp_joints();
    let mut other = q;
    for v in other.iter_mut() {
        *v += 0.05;
    }
    for f in 0..4 {
        let mut state = hand.finger_state(f, &other).unwrap();
        hand.finger_state_into(f, &q, &mut state).unwrap();
        assert_eq!(state, hand.finger_state(f, &q).unwrap());
    }
}
