//! The scoop phase machine driven by synthetic encoder readings: approach at constant
//! speed, the reflex on a deflection, the arm's stop, lift and hold, the timeout, and
//! bit-identical reruns.

use nalgebra::SVector;
use regrasp_control::Controller;
use regrasp_control::strategies::scoop::{ScoopConfig, ScoopController, ScoopPhase, ScoopPlan};
use regrasp_rtloop::Period;

type V4 = SVector<f64, 4>;
const DT: f64 = 1e-3;
const TICK: Period = Period { nominal_ns: 1_000_000, elapsed_ns: 1_000_000, measured_ns: 1_000_000 };

/// The loop's clock (ns) at `t` seconds.
fn ns(t: f64) -> i64 {
    (t * 1e9).round() as i64
}

fn controller(c: &ScoopConfig) -> ScoopController {
    ScoopController::new(ScoopPlan::new(c).unwrap()).unwrap()
}

#[test]
fn a_scoop_runs_through_its_phases() {
    let c = ScoopConfig::default();
    let mut ctl = controller(&c);
    let rest = *ctl.plan().approach();
    let mut t = 0.0;
    // Approach: the arm descends at the approach speed; the digits hold still.
    for n in 0..20 {
        t = n as f64 * DT;
        let cmd = ctl.update(ns(t), TICK, &rest).unwrap();
        assert_eq!(cmd.phase, ScoopPhase::Approach);
        assert!((cmd.arm.velocity + c.approach_speed).abs() < 1e-12);
        assert!((cmd.arm.position + c.approach_speed * t).abs() < 1e-12);
        assert!(cmd.torque.norm() < 1e-12);
    }
    // Contact deflects thumb motor 1 by twice the threshold: the reflex fires on the
    // second sample (debounce 2).
    let hit = rest + V4::new(0.0, 2.0 * c.deviation_threshold, 0.0, 0.0);
    t += DT;
    assert_eq!(ctl.update(ns(t), TICK, &hit).unwrap().phase, ScoopPhase::Approach);
    t += DT;
    let cmd = ctl.update(ns(t), TICK, &hit).unwrap();
    assert_eq!(cmd.phase, ScoopPhase::Strike);
    let fired = cmd.fired.expect("the collision fires on this tick");
    assert_eq!((fired.joint, fired.t), (1, ns(t) as f64 * 1e-9));
    let t_collision = t;
    let (z_c, v_c) = (cmd.arm.position, cmd.arm.velocity);
    // Torques now pull toward the goal.
    let goal = *ctl.plan().goal();
    assert!(cmd.torque.iter().zip((goal - hit).iter()).all(|(tau, e)| tau * e >= 0.0));
    // The arm comes to rest at stop_deceleration.
    let t_stop = -v_c / c.stop_deceleration;
    let z_stop = z_c + v_c * t_stop + 0.5 * c.stop_deceleration * t_stop * t_stop;
    let mut lift_started = None;
    let mut hold_started = None;
    let mut done = None;
    let mut top: f64 = f64::NEG_INFINITY;
    while t < 2.0 {
        t += DT;
        let cmd = ctl.update(ns(t), TICK, &hit).unwrap();
        match cmd.phase {
            ScoopPhase::Strike => {
                if t - t_collision > t_stop {
                    assert!(cmd.arm.velocity.abs() < 1e-12 && (cmd.arm.position - z_stop).abs() < 1e-12);
                }
            }
            ScoopPhase::Lift => {
                lift_started.get_or_insert(t);
                assert!(cmd.arm.velocity <= c.lift_speed + 1e-12 && cmd.arm.velocity >= -1e-12);
                top = top.max(cmd.arm.position);
            }
            ScoopPhase::Hold => {
                hold_started.get_or_insert(t);
                assert_eq!(cmd.arm.velocity, 0.0);
                top = top.max(cmd.arm.position);
            }
            ScoopPhase::Done => {
                done = Some(t);
                break;
            }
            other => panic!("unexpected phase {other:?}"),
        }
    }
    let lift = lift_started.expect("lifted");
    assert!((lift - t_collision - c.close_time).abs() < DT + 1e-12);
    // The lift ends within one tick's travel of the target height.
    assert!((top - (z_stop + c.lift_height)).abs() < c.lift_speed * DT, "top {top}");
    let hold = hold_started.expect("held");
    assert!((done.expect("done") - hold - c.hold_time).abs() < DT + 1e-12);
}

#[test]
fn no_collision_within_the_timeout_is_a_miss() {
    let c = ScoopConfig::default();
    let mut ctl = controller(&c);
    let rest = *ctl.plan().approach();
    let mut t = 0.0;
    let mut phase = ScoopPhase::Approach;
    while phase == ScoopPhase::Approach {
        t += DT;
        phase = ctl.update(ns(t), TICK, &rest).unwrap().phase;
        assert!(t < 1.0);
    }
    assert_eq!(phase, ScoopPhase::Missed);
    assert!((t - DT - c.approach_timeout).abs() < 1.5 * DT);
    assert!(ctl.collision().is_none());
}

#[test]
fn reruns_are_bit_identical_and_reset_starts_over() {
    let c = ScoopConfig::default();
    let mut a = controller(&c);
    let rest = *a.plan().approach();
    let run = |ctl: &mut ScoopController| {
        let mut log = Vec::new();
        for n in 0..400 {
            let t = n as f64 * DT;
            let wobble = (n as f64 * 0.37).sin() * 0.03 * if n > 30 { 1.0 } else { 0.0 };
            let q = rest + V4::new(wobble, -wobble, 0.5 * wobble, 0.0);
            let cmd = ctl.update(ns(t), TICK, &q).unwrap();
            log.push((cmd.torque, cmd.arm.position, cmd.arm.velocity, cmd.phase));
        }
        log
    };
    let first = run(&mut a);
    a.reset(0, &rest).unwrap();
    let second = run(&mut a);
    let mut b = controller(&c);
    let third = run(&mut b);
    assert_eq!(first, second);
    assert_eq!(first, third);
    assert!(first.iter().any(|x| x.3 == ScoopPhase::Lift));
}

#[test]
fn bad_ticks_are_errors() {
    let mut ctl = controller(&ScoopConfig::default());
    let rest = *ctl.plan().approach();
    ctl.update(0, TICK, &rest).unwrap();
    let err = ctl.update(0, TICK, &rest).unwrap_err();
    assert!(err.to_string().starts_with("time t must increase"), "{err}");
    let err = ctl.update(1_000_000, TICK, &V4::new(0.0, f64::NAN, 0.0, 0.0)).unwrap_err();
    assert_eq!(err.to_string(), "encoder position[1] must be finite, got NaN");
}

#[test]
fn through_the_trait_reset_starts_the_scoop_at_its_time() {
    let c = ScoopConfig::default();
    let rest = *controller(&c).plan().approach();
    let hit = |n: i64| rest + V4::new(0.0, if n > 40 { 0.05 } else { 0.0 }, 0.0, 0.0);
    let (mut a, mut b) = (controller(&c), controller(&c));
    Controller::reset(&mut a, 5_000_000, &rest).unwrap();
    for n in 5..1000 {
        let t_ns = n * 1_000_000;
        let via_trait = Controller::update(&mut a, t_ns, TICK, &hit(n)).unwrap();
        // A controller never reset starts the scoop on its first tick: the same instant here.
        assert_eq!(via_trait, b.update(t_ns, TICK, &hit(n)).unwrap(), "tick {n}");
    }
    assert_eq!(Controller::phase(&a), ScoopPhase::Done);
    assert!(Controller::reset(&mut a, 0, &V4::new(0.0, f64::NAN, 0.0, 0.0)).is_err());
}
