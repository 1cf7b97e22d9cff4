//! Rolling-contact kinematics against independent oracles: the numeric determinant,
//! a position-level model of a circle rolling without slip on a flat face (solved by
//! Newton's method and differentiated numerically), and the paper's own numbers.

use nalgebra::{Matrix2, Rotation2, Vector2, Vector3};
use proptest::prelude::*;
use regrasp_kinematics::{KinematicsError, PlanarFinger, Side};

fn side_strategy() -> impl Strategy<Value = Side> {
    prop_oneof![Just(Side::Left), Just(Side::Right)]
}

/// Fingers of all proportions, not only the paper's.
fn finger_strategy() -> impl Strategy<Value = PlanarFinger> {
    (0.02..0.12f64, 0.01..0.08f64, 0.002..0.02f64, 0.0..0.08f64, side_strategy())
        .prop_map(|(l1, l2, r, d, side)| PlanarFinger::new(l1, l2, r, d, side).unwrap())
}

fn angle() -> impl Strategy<Value = f64> {
    -3.0..3.0f64
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn closed_form_det_matches_numeric_det(f in finger_strategy(), t1 in angle(), t2 in angle(), to in angle()) {
        let q = Vector2::new(t1, t2);
        let numeric = f.rolling_jacobian(&q, to).determinant();
        let closed = f.rolling_det(&q, to);
        let scale = f.l1() / f.tip_radius() * (f.l2() + f.tip_radius());
        prop_assert!((numeric - closed).abs() <= 1e-12 * scale, "numeric {numeric} closed {closed}");
    }

    #[test]
    fn ik_solves_a_x_equals_v(
        f in finger_strategy(), t1 in angle(), t2 in angle(), to in angle(),
        ox in -0.2..0.2f64, oy in -0.2..0.2f64,
        vx in -1.0..1.0f64, vy in -1.0..1.0f64, w in -30.0..30.0f64,
    ) {
        let q = Vector2::new(t1, t2);
        let center = Vector2::new(ox, oy);
        let vel = Vector3::new(vx, vy, w);
        let twist = Vector3::new(oy * w + vx, -ox * w + vy, w); // eq. 9, written out again
        match f.rolling_ik(&q, to, &center, &vel) {
            Ok(x) => {
                let a = f.rolling_jacobian(&q, to);
                let residual = (a * x - twist).norm();
                // Conditioning: the error bound grows like |A| |x| eps.
                let bound = 1e-12 * (1.0 + a.norm() * x.norm());
                prop_assert!(residual <= bound, "residual {residual} > {bound}");
                prop_assert!(f.rolling_det(&q, to).abs() >= f.singular_tolerance() * 0.999);
            }
            Err(KinematicsError::Singular { det, .. }) => {
                prop_assert!(det.abs() < f.singular_tolerance());
            }
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }

    #[test]
    fn singular_theta2_zeroes_det(f in finger_strategy(), theta_f in -1.5..1.5f64, t1 in angle()) {
        for branch in [0.0, -core::f64::consts::PI] {
            let t2 = f.singular_theta2(theta_f).unwrap() + branch;
            // theta_f = t1 + t2 + t_obj - sign * 90deg  =>  t_obj for this theta_f.
            let to = theta_f - t1 - t2 + f.side().sign() * core::f64::consts::FRAC_PI_2;
            let q = Vector2::new(t1, t2);
            prop_assert!((f.theta_f(&q, to) - theta_f).abs() < 1e-12);
            prop_assert!(f.rolling_det(&q, to).abs() < 1e-12);
            let err = f.rolling_ik(&q, to, &Vector2::new(0.1, 0.0), &Vector3::new(0.0, 0.0, 1.0));
            prop_assert!(matches!(err, Err(KinematicsError::Singular { .. })), "{err:?}");
        }
    }

    #[test]
    fn rolling_ik_matches_position_level_rolling(
        f in finger_strategy(),
        t1 in -1.2..1.2f64,
        t2_mag in 0.3..2.6f64,
        theta_f0 in -1.3..1.3f64,
        half in 0.005..0.04f64,
        s0 in -0.02..0.02f64,
        vx in -0.5..0.5f64, vy in -0.5..0.5f64, w in -20.0..20.0f64,
    ) {
        let t2 = match f.side() { Side::Left => t2_mag, Side::Right => -t2_mag };
        let q0 = Vector2::new(t1, t2);
        let to0 = theta_f0 - t1 - t2 + f.side().sign() * core::f64::consts::FRAC_PI_2;
        // Away from the singularity, where the motion is smooth enough for a finite difference.
        prop_assume!(f.rolling_det(&q0, to0).abs() > 0.05 * f.l1() / f.tip_radius() * (f.l2() + f.tip_radius()));
        let world = RollingWorld::new(f, q0, to0, half, s0);
        let (vel, center) = (Vector3::new(vx, vy, w), world.center0);
        let predicted = f.rolling_ik(&q0, to0, &center, &vel).unwrap();
        let dt = 1e-6;
        let (qp, fp) = world.solve(&center, &vel, dt).unwrap();
        let (qm, fm) = world.solve(&center, &vel, -dt).unwrap();
        let rates = (qp - qm) / (2.0 * dt);
        let sigma = f.tip_radius() * (fp - fm) / (2.0 * dt);
        let scale = 1.0 + predicted.norm();
        prop_assert!((rates[0] - predicted[0]).abs() < 1e-4 * scale, "theta1_dot {} vs {}", rates[0], predicted[0]);
        prop_assert!((rates[1] - predicted[1]).abs() < 1e-4 * scale, "theta2_dot {} vs {}", rates[1], predicted[1]);
        prop_assert!((sigma - predicted[2]).abs() < 1e-4 * scale, "sigma {} vs {}", sigma, predicted[2]);
    }

    #[test]
    fn tip_center_ik_round_trips(f in finger_strategy(), t1 in angle(), t2 in 0.05..3.0f64, positive in any::<bool>()) {
        let q = Vector2::new(t1, if positive { t2 } else { -t2 });
        let elbow = if positive { regrasp_kinematics::Elbow::Positive } else { regrasp_kinematics::Elbow::Negative };
        let target = f.tip_center(&q);
        let back = f.tip_center_ik(&target, elbow).unwrap();
        prop_assert!((f.tip_center(&back) - target).norm() < 1e-10);
        prop_assert!((back[1] - q[1]).abs() < 1e-6);
    }

    #[test]
    fn tip_jacobian_matches_finite_differences(f in finger_strategy(), t1 in angle(), t2 in angle()) {
        let q = Vector2::new(t1, t2);
        let h = 1e-6;
        let mut numeric = Matrix2::zeros();
        for j in 0..2 {
            let mut dq = Vector2::zeros();
            dq[j] = h;
            numeric.set_column(j, &((f.tip_center(&(q + dq)) - f.tip_center(&(q - dq))) / (2.0 * h)));
        }
        prop_assert!((numeric - f.tip_jacobian(&q)).norm() < 1e-8);
    }
}

/// A finger tip touching a flat face of an object, for the rolling oracle. The object's
/// frame has its touched face at local normal (0, sign) (the paper's convention: the left
/// finger touches the face whose outward normal is at theta_obj + 90 deg).
struct RollingWorld {
    finger: PlanarFinger,
    q0: Vector2<f64>,
    theta_obj0: f64,
    theta_f0: f64,
    half: f64,
    s0: f64,
    center0: Vector2<f64>,
}

impl RollingWorld {
    fn new(finger: PlanarFinger, q0: Vector2<f64>, theta_obj0: f64, half: f64, s0: f64) -> Self {
        let rot = Rotation2::new(theta_obj0);
        let (n_l, t_l) = Self::face(&finger);
        let contact = finger.contact_point(&q0, theta_obj0);
        let center0 = contact - rot * (half * n_l + s0 * t_l);
        Self { finger, q0, theta_obj0, theta_f0: finger.theta_f(&q0, theta_obj0), half, s0, center0 }
    }

    /// Outward normal and tangent (normal turned +90 deg) of the touched face, object frame.
    fn face(finger: &PlanarFinger) -> (Vector2<f64>, Vector2<f64>) {
        let n = Vector2::new(0.0, finger.side().sign());
        (n, Vector2::new(-n[1], n[0]))
    }

    /// Joint angles and theta_f after the object moved for `t` seconds at `vel` about
    /// `center`, the tip rolling without slip: the contact slides along the face by
    /// `-r * (theta_f - theta_f0)` (arc lengths on tip and face are equal).
    fn solve(&self, center: &Vector2<f64>, vel: &Vector3<f64>, t: f64) -> Option<(Vector2<f64>, f64)> {
        let theta_obj = self.theta_obj0 + vel[2] * t;
        let center_t = center + Vector2::new(vel[0], vel[1]) * t;
        let rot = Rotation2::new(theta_obj);
        let (n_l, t_l) = Self::face(&self.finger);
        let r = self.finger.tip_radius();
        let residual = |q: &Vector2<f64>| {
            let s = self.s0 - r * (self.finger.theta_f(q, theta_obj) - self.theta_f0);
            let target = center_t + rot * ((self.half + r) * n_l + s * t_l);
            self.finger.tip_center(q) - target
        };
        let mut q = self.q0;
        for _ in 0..50 {
            let f0 = residual(&q);
            if f0.norm() < 1e-15 {
                return Some((q, self.finger.theta_f(&q, theta_obj)));
            }
            let h = 1e-7;
            let mut jac = Matrix2::zeros();
            for j in 0..2 {
                let mut dq = Vector2::zeros();
                dq[j] = h;
                jac.set_column(j, &((residual(&(q + dq)) - residual(&(q - dq))) / (2.0 * h)));
            }
            q -= jac.lu().solve(&f0)?;
        }
        (residual(&q).norm() < 1e-13).then(|| (q, self.finger.theta_f(&q, theta_obj)))
    }
}

#[test]
fn paper_singularity_value_is_atan_r_over_l2_not_the_printed_7_62_deg() {
    let f = PlanarFinger::paper(Side::Left);
    let ours = f.singular_theta2(90f64.to_radians()).unwrap().to_degrees();
    assert!((ours - 13.109).abs() < 1e-3, "{ours}");
    // The paper's 7.62 deg is atan(r / L1): the value eq. 11 would give with L1 for L2.
    let printed = (f.tip_radius() / f.l1()).atan().to_degrees();
    assert!((printed - 7.62).abs() < 5e-3, "{printed}");
    // And eq. 11 is not zero at the printed value.
    let t2 = 7.62f64.to_radians();
    let q = Vector2::new(0.0, t2);
    let to = 90f64.to_radians() - t2 + core::f64::consts::FRAC_PI_2;
    assert!(f.rolling_det(&q, to).abs() > 0.02, "{}", f.rolling_det(&q, to));
}

#[test]
fn bad_parameters_name_the_argument() {
    let e = PlanarFinger::new(-0.1, 0.03, 0.01, 0.04, Side::Left).unwrap_err();
    assert_eq!(e.to_string(), "l1 must be > 0, got -0.1");
    let e = PlanarFinger::new(0.1, f64::NAN, 0.01, 0.04, Side::Left).unwrap_err();
    assert_eq!(e.to_string(), "l2 must be finite, got NaN");
    let e = PlanarFinger::new(0.1, 0.03, 0.0, 0.04, Side::Left).unwrap_err();
    assert!(e.to_string().starts_with("tip_radius must be > 0"));
    let e = PlanarFinger::new(0.1, 0.03, 0.01, -1.0, Side::Left).unwrap_err();
    assert!(e.to_string().starts_with("base_offset must be >= 0"));
    let f = PlanarFinger::paper(Side::Right);
    let e = f.rolling_ik(&Vector2::new(0.1, 0.2), f64::INFINITY, &Vector2::zeros(), &Vector3::zeros());
    assert_eq!(e.unwrap_err().to_string(), "theta_obj must be finite, got inf");
    let e = f.tip_center_ik(&Vector2::new(1.0, 0.0), regrasp_kinematics::Elbow::Negative).unwrap_err();
    assert!(matches!(e, KinematicsError::Unreachable { .. }));
}
