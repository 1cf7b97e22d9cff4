//! The rolling-contact solve never returns a NaN or an infinite rate: finite inputs of
//! any magnitude give a finite solution or a typed error naming the quantity, also
//! next to the singularity of eq. 12.

use nalgebra::{Vector2, Vector3};
use proptest::prelude::*;
use regrasp_kinematics::{KinematicsError, PlanarFinger, Side};

/// Regression: the fuzz suite's first find. The twist `Oy * omega` is 1e300 * -1e300,
/// which used to give [nan, nan, -inf] instead of an error.
#[test]
fn a_huge_centre_turning_at_a_huge_rate_is_an_overflow_error() {
    let finger = PlanarFinger::paper(Side::Left);
    let e = finger.rotate_in_place(&Vector2::new(0.0, 4.95), -1.11, &Vector2::new(1e8, 1e300), -1e300).unwrap_err();
    assert!(matches!(e, KinematicsError::Overflow { name: "object twist V.x", .. }), "{e}");
    assert_eq!(e.to_string(), "object twist V.x overflows to -inf: the inputs are too large for a finite result");
}

/// A twist that is finite but whose solution is not: |V| near f64::MAX over a small det.
#[test]
fn a_finite_twist_with_an_overflowing_solution_is_an_overflow_error() {
    let finger = PlanarFinger::paper(Side::Left);
    let e = finger
        .rolling_ik(&Vector2::new(0.3, 0.9), 0.0, &Vector2::new(0.0, 0.0), &Vector3::new(1.7e308, -1.7e308, 0.0))
        .unwrap_err();
    assert!(matches!(e, KinematicsError::Overflow { .. }), "{e}");
}

/// Any finite f64, from subnormals to 1e308, with a bias towards the extremes.
fn any_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0f64,
        prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL | prop::num::f64::ZERO,
        Just(1e300),
        Just(-1e300),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
    ]
}

fn side() -> impl Strategy<Value = Side> {
    prop_oneof![Just(Side::Left), Just(Side::Right)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 5000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn finite_inputs_give_finite_rates_or_a_typed_error(
        side in side(), t1 in any_finite(), t2 in any_finite(), to in any_finite(),
        ox in any_finite(), oy in any_finite(), vx in any_finite(), vy in any_finite(), w in any_finite(),
    ) {
        let finger = PlanarFinger::paper(side);
        match finger.rolling_ik(&Vector2::new(t1, t2), to, &Vector2::new(ox, oy), &Vector3::new(vx, vy, w)) {
            Ok(x) => prop_assert!(x.iter().all(|v| v.is_finite()), "non-finite rates {x:?}"),
            Err(KinematicsError::Singular { det, tolerance, .. }) => {
                prop_assert!(det.is_nan() || det.abs() < tolerance);
            }
            Err(KinematicsError::Overflow { name, value }) => {
                prop_assert!(!value.is_finite(), "{name} = {value} reported as an overflow");
            }
            Err(KinematicsError::InvalidParameter { value, .. }) => {
                prop_assert!(value.abs() > regrasp_kinematics::MAX_ANGLE, "angle {value} refused");
            }
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }

    /// Next to the singular theta2 of eq. 12 the solve refuses or stays finite.
    #[test]
    fn near_the_singularity_the_solve_refuses_or_stays_finite(
        side in side(), theta_f in -3.0..3.0f64, offset in -1e-6..1e-6f64, t1 in -3.0..3.0f64,
        w in -1e6..1e6f64,
    ) {
        let finger = PlanarFinger::paper(side);
        let t2 = finger.singular_theta2(theta_f).unwrap() + offset;
        // theta_obj that puts theta_f where asked (eq. 3).
        let to = theta_f - t1 - t2 + side.sign() * core::f64::consts::FRAC_PI_2;
        match finger.rotate_in_place(&Vector2::new(t1, t2), to, &Vector2::new(0.01, 0.0), w) {
            Ok(x) => prop_assert!(x.iter().all(|v| v.is_finite())),
            Err(KinematicsError::Singular { det, tolerance, .. }) => prop_assert!(det.abs() < tolerance),
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}
