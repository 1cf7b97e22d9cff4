//! The scoop plan: the approach puts the thumb at the attack angle and the finger over
//! the card at d; the goal overlaps the digits; parameters out of range, or a task the
//! gripper cannot reach, are errors that name the parameter and the range it can take.

use core::f64::consts::FRAC_PI_2;

use nalgebra::Vector2;
use regrasp_control::strategies::scoop::{ScoopConfig, ScoopError, ScoopPlan, link_direction};

#[test]
fn approach_places_the_digits_as_the_paper_describes() {
    for (alpha_deg, d) in [(40.0f64, 0.005), (55.0, 0.015), (70.0, 0.015), (55.0, 0.028)] {
        let c = ScoopConfig { alpha: alpha_deg.to_radians(), d, ..ScoopConfig::default() };
        let plan = ScoopPlan::new(&c).unwrap();
        let q = plan.approach();
        let (qt, qf) = (Vector2::new(q[0], q[1]), Vector2::new(q[2], q[3]));
        // The thumb's fingertip points down-forward at alpha below the horizontal.
        let dir = link_direction(plan.thumb().tip_angle(&qt));
        assert!((dir.y.atan2(dir.x) + c.alpha).abs() < 1e-12);
        let thumb = plan.thumb().tip(&qt);
        let finger = plan.finger().tip(&qf);
        assert!((thumb - plan.thumb_touchdown()).norm() < 1e-12);
        // The finger is over the card at d from its far edge, just above it.
        let expected = Vector2::new(c.strike_gap + c.card_width - d, c.card_thickness + c.finger_clearance);
        assert!((finger - thumb - expected).norm() < 1e-9, "{}", finger - thumb);
        // Goal: the thumb tip under and beyond the finger tip, above its touchdown height;
        // the finger pressed below the card's top: the two overlap.
        let g = plan.goal();
        let thumb_goal = plan.thumb().tip(&Vector2::new(g[0], g[1]));
        let finger_goal = plan.finger().tip(&Vector2::new(g[2], g[3]));
        assert!((thumb_goal.x - (finger.x + c.thumb_goal_overshoot)).abs() < 1e-9);
        assert!((thumb_goal.y - (thumb.y + c.thumb_goal_lift)).abs() < 1e-9);
        assert!((finger_goal - (finger - Vector2::new(0.0, c.finger_goal_press))).norm() < 1e-9);
        assert!(thumb_goal.y > finger_goal.y, "the goals overlap: a pinch");
    }
}

#[test]
fn an_unreachable_alpha_names_alpha_and_the_reachable_range() {
    let base = ScoopConfig::default();
    let (lo, hi) = ScoopPlan::alpha_range(&base).unwrap();
    assert!(lo > 0.5 && lo < 40f64.to_radians(), "lowest reachable alpha {lo} rad");
    assert!(hi > 70f64.to_radians());
    // Attack angles that no finger distance makes feasible are blamed on alpha.
    for bad in [30f64.to_radians(), 20f64.to_radians()] {
        match ScoopPlan::new(&ScoopConfig { alpha: bad, ..base }) {
            Err(ScoopError::Unreachable { name: "alpha", value, min, max, .. }) => {
                assert_eq!(value, bad);
                assert!((min - lo).abs() < 1e-9 && (max - hi).abs() < 1e-9);
            }
            other => panic!("alpha {bad}: {other:?}"),
        }
    }
    // Just inside the range is fine; just outside it is not (with this d; another d may
    // make it feasible, and then the error names d).
    assert!(ScoopPlan::new(&ScoopConfig { alpha: lo + 1e-6, ..base }).is_ok());
    match ScoopPlan::new(&ScoopConfig { alpha: lo - 1e-4, ..base }) {
        Err(ScoopError::Unreachable { name, .. }) => assert!(name == "alpha" || name == "d"),
        other => panic!("{other:?}"),
    }
    // Out of (0, pi/2) altogether: an invalid parameter.
    let err = ScoopPlan::new(&ScoopConfig { alpha: FRAC_PI_2, ..base }).unwrap_err();
    assert_eq!(err.to_string(), format!("alpha must be in (0, pi/2) rad, got {FRAC_PI_2}"));
}

#[test]
fn an_unreachable_d_names_d() {
    // With a shorter finger, the finger cannot press the card close to its far edge.
    let mut c = ScoopConfig::default();
    c.finger.link = 0.07;
    let (lo, hi) = ScoopPlan::d_range(&ScoopConfig { d: 0.04, ..c }).unwrap();
    assert!(lo > 0.015 && lo < 0.04 && hi > 0.05, "d range ({lo}, {hi})");
    match ScoopPlan::new(&ScoopConfig { d: 0.015, ..c }) {
        Err(ScoopError::Unreachable { name: "d", value, min, max, .. }) => {
            assert_eq!(value, 0.015);
            assert!((min - lo).abs() < 1e-9 && (max - hi).abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
    assert!(ScoopPlan::new(&ScoopConfig { d: lo + 1e-6, ..c }).is_ok());
    assert!(ScoopPlan::new(&ScoopConfig { d: lo - 1e-4, ..c }).is_err());
}

#[test]
fn bad_parameters_name_themselves() {
    let base = ScoopConfig::default();
    let cases: Vec<(ScoopConfig, &str)> = vec![
        (
            ScoopConfig {
                strike_gains: regrasp_control::strategies::scoop::CascadeGains { finger: 50.0, thumb: -1.0 },
                ..base
            },
            "strike_gains.thumb must be >= 0, got -1",
        ),
        (
            ScoopConfig {
                approach_gains: regrasp_control::strategies::scoop::CascadeGains { finger: -20.0, thumb: 20.0 },
                ..base
            },
            "approach_gains.finger must be >= 0, got -20",
        ),
        (ScoopConfig { torque_limit: 0.0, ..base }, "torque_limit must be > 0, got 0"),
        (ScoopConfig { d: 0.06, ..base }, "d must be in [0, card_width) m, got 0.06"),
        (ScoopConfig { approach_speed: f64::NAN, ..base }, "approach_speed must be finite, got NaN"),
        (ScoopConfig { debounce: 0, ..base }, "debounce must be >= 1 sample, got 0"),
        (ScoopConfig { card_thickness: -1e-3, ..base }, "card_thickness must be > 0, got -0.001"),
    ];
    for (c, message) in cases {
        assert_eq!(ScoopPlan::new(&c).unwrap_err().to_string(), message);
    }
}

#[test]
fn single_digit_parks_the_finger() {
    let c = ScoopConfig { single_digit: true, ..ScoopConfig::default() };
    let plan = ScoopPlan::new(&c).unwrap();
    let (a, g) = (plan.approach(), plan.goal());
    assert_eq!((a[2], a[3]), (c.finger_park[0], c.finger_park[1]));
    assert_eq!((g[2], g[3]), (c.finger_park[0], c.finger_park[1]));
    // Parked well clear of the card.
    assert!(plan.finger_touchdown().y - plan.thumb_touchdown().y > 0.015);
}
