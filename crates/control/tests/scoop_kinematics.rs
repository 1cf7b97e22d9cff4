//! The five-bar digit against independent oracles: the loop closed as the intersection
//! of the two distal links' circles, finite differences for the Jacobian, and the
//! inverse kinematics round trip.

use core::f64::consts::PI;

use nalgebra::Vector2;
use proptest::prelude::*;
use regrasp_control::strategies::scoop::{FiveBarDigit, ScoopError, link_direction};
use regrasp_kinematics::Elbow;

fn digit() -> FiveBarDigit {
    FiveBarDigit::new("thumb", Vector2::new(-0.015, 0.0), 0.075, 0.015, 0.2, 2.9, -3.1, 3.1).unwrap()
}

/// The distal joint from the knees alone: of the two points at distance `l` from both
/// knees, the one that is not the motor axis.
fn closed_loop(base: Vector2<f64>, l: f64, q: &Vector2<f64>) -> Vector2<f64> {
    let k0 = base + l * Vector2::new(q.x.cos(), -q.x.sin());
    let k1 = base + l * Vector2::new(q.y.cos(), -q.y.sin());
    let mid = 0.5 * (k0 + k1);
    let half = 0.5 * (k1 - k0).norm();
    let h = (l * l - half * half).sqrt();
    let normal = Vector2::new(-(k1 - k0).y, (k1 - k0).x) / (2.0 * half);
    let (a, b) = (mid + h * normal, mid - h * normal);
    if (a - base).norm() > (b - base).norm() { a } else { b }
}

fn angles() -> impl Strategy<Value = (f64, f64)> {
    (0.3..2.8f64, 0.3..2.8f64).prop_filter("regular", |(a, b)| (a - b).abs() > 0.25 && (a - b).abs() < 2.8)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn distal_joint_closes_the_loop((t0, t1) in angles()) {
        let f = digit();
        let q = Vector2::new(t0, t1);
        let p = f.distal_joint(&q);
        let oracle = closed_loop(f.base(), f.link(), &q);
        prop_assert!((p - oracle).norm() < 1e-12, "{p} vs {oracle}");
        // Both distal links have the link length.
        prop_assert!(((p - f.knee0(&q)).norm() - f.link()).abs() < 1e-12);
        prop_assert!(((p - f.knee1(&q)).norm() - f.link()).abs() < 1e-12);
        // The tip continues distal link 0 (knee0 -> P) by tip_length.
        let tip = f.tip(&q);
        let dir = (p - f.knee0(&q)).normalize();
        prop_assert!((tip - (p + f.tip_length() * dir)).norm() < 1e-12);
        prop_assert!((dir - link_direction(f.tip_angle(&q))).norm() < 1e-12);
    }

    #[test]
    fn jacobian_matches_finite_differences((t0, t1) in angles()) {
        let f = digit();
        let q = Vector2::new(t0, t1);
        let h = 1e-6;
        let j = f.tip_jacobian(&q);
        for c in 0..2 {
            let mut dq = Vector2::zeros();
            dq[c] = h;
            let fd = (f.tip(&(q + dq)) - f.tip(&(q - dq))) / (2.0 * h);
            prop_assert!((j.column(c) - fd).norm() < 1e-8, "column {c}: {} vs {fd}", j.column(c));
        }
    }

    #[test]
    fn ik_round_trips((t0, t1) in angles()) {
        let f = digit();
        let q = Vector2::new(t0, t1);
        let elbow = if t1 > t0 { Elbow::Positive } else { Elbow::Negative };
        let back = f.tip_ik(&f.tip(&q), elbow).unwrap();
        prop_assert!((f.tip(&back) - f.tip(&q)).norm() < 1e-12);
        prop_assert!((back - q).norm() < 1e-9, "{back} vs {q}");
    }
}

#[test]
fn ik_reports_reach_singularity_and_stops() {
    let f = digit();
    match f.tip_ik(&Vector2::new(0.5, 0.0), Elbow::Negative) {
        Err(ScoopError::OutOfReach { digit: "thumb", distance, max_reach, .. }) => {
            assert!(distance > max_reach && (max_reach - 0.165).abs() < 1e-12)
        }
        other => panic!("{other:?}"),
    }
    // Nearly straight: the proximal links almost align.
    let q = Vector2::new(1.5, 1.55);
    assert!(matches!(f.check_regular(&q), Err(ScoopError::SingularLinkage { .. })));
    let stops = FiveBarDigit::new("finger", Vector2::zeros(), 0.075, 0.015, 0.2, 2.9, 0.4, PI - 0.4).unwrap();
    let err = stops.check_regular(&Vector2::new(0.3, 1.5)).unwrap_err();
    assert!(matches!(err, ScoopError::JointLimit { digit: "finger", joint: 0, .. }));
    assert!(err.to_string().starts_with("finger motor 0 angle 0.3 rad is outside its stops"));
    assert!(FiveBarDigit::new("d", Vector2::zeros(), -0.01, 0.0, 0.2, 2.9, -3.0, 3.0).is_err());
    assert!(FiveBarDigit::new("d", Vector2::zeros(), 0.07, 0.0, 0.2, 3.5, -3.0, 3.0).is_err());
    assert!(f.tip_ik(&Vector2::new(f64::NAN, 0.0), Elbow::Positive).is_err());
}
