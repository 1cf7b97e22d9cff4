//! The in-hand cube's state estimator against independent oracles: the paper's eq. 4
//! written out here (the rolling kinematics' forward map), the closed form of a spin under
//! constant friction, the alpha-beta filter's steady state (Kalata's closed form), and a
//! filter given each frame at its exposure tick (the late frames' replay must match it).

use core::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3, Vector4};
use regrasp_control::strategies::inhand::{
    AngleEstimator, EstimatorConfig, FrameOutcome, FreeSpin, HISTORY_TICKS, Motion, rolling_rate,
};
use regrasp_kinematics::{PlanarFinger, Side};

const MS: i64 = 1_000_000;

/// Eqs. 3-8 of the paper, transcribed: A of finger `n` (0 left, 1 right).
fn paper_a(n: i32, q: (f64, f64), theta_obj: f64) -> Matrix3<f64> {
    let (l1, l2, r, d) = (0.0635, 0.0365, 0.0085, 0.045);
    let sgn = if n == 0 { 1.0 } else { -1.0 };
    let (t1, t2) = q;
    let tf = t1 + t2 + theta_obj - sgn * FRAC_PI_2;
    let (s12f, c12f) = (t2 + t1 - tf).sin_cos();
    Matrix3::new(
        -sgn * d,
        l1 * t1.sin() - sgn * d,
        (-l2 * (t2 + t1).sin() - l1 * t1.sin() + sgn * d) / r - s12f,
        0.0,
        l1 * t1.cos(),
        (-l2 * (t2 + t1).cos() - l1 * t1.cos()) / r - c12f,
        -1.0,
        -1.0,
        1.0 / r,
    )
}

/// Joint rates of both fingers for a cube turning at `omega` in place about `center`
/// (eq. 4 solved by LU, not by the crate's eq. 13).
fn joint_rates(q: &Vector4<f64>, theta_obj: f64, center: &Vector2<f64>, omega: (f64, f64)) -> Vector4<f64> {
    let mut out = Vector4::zeros();
    for (n, w) in [(0, omega.0), (1, omega.1)] {
        let o = 2 * n as usize;
        let v = Vector3::new(center[1] * w, -center[0] * w, w);
        let x = paper_a(n, (q[o], q[o + 1]), theta_obj).lu().solve(&v).unwrap();
        out[o] = x[0];
        out[o + 1] = x[1];
    }
    out
}

fn grasp() -> (PlanarFinger, PlanarFinger, Vector4<f64>) {
    let (left, right) = (PlanarFinger::paper(Side::Left), PlanarFinger::paper(Side::Right));
    let ql = left.tip_center_ik(&Vector2::new(0.086, 0.0336), left.side().grasping_elbow()).unwrap();
    let qr = right.tip_center_ik(&Vector2::new(0.086, -0.0336), right.side().grasping_elbow()).unwrap();
    (left, right, Vector4::new(ql[0], ql[1], qr[0], qr[1]))
}

#[test]
fn the_rolling_rate_inverts_the_papers_forward_kinematics() {
    let (left, right, q) = grasp();
    let center = Vector2::new(0.104, 0.0);
    for (theta, omega) in [(0.0, 15.0), (0.3, -4.0), (0.7, 22.5)] {
        let q_dot = joint_rates(&q, theta, &center, (omega, omega));
        let got = rolling_rate([&left, &right], &q, &q_dot, theta, &center).unwrap();
        assert!((got - omega).abs() < 1e-9 * omega.abs(), "theta {theta}: {got} for {omega}");
    }
    // Fingers that disagree: the least-squares omega lies between theirs, weighted by the
    // size of each finger's rates per unit omega.
    let q_dot = joint_rates(&q, 0.2, &center, (10.0, 20.0));
    let got = rolling_rate([&left, &right], &q, &q_dot, 0.2, &center).unwrap();
    let unit = joint_rates(&q, 0.2, &center, (1.0, 1.0));
    let (wl, wr) = (unit.fixed_rows::<2>(0).norm_squared(), unit.fixed_rows::<2>(2).norm_squared());
    assert!((got - (10.0 * wl + 20.0 * wr) / (wl + wr)).abs() < 1e-9, "{got}");
}

fn config() -> EstimatorConfig {
    EstimatorConfig { camera_angle_std: 0.01, free_spin_friction: 0.0, ..EstimatorConfig::default() }
}

/// An estimator rolling at `omega` (the kinematics say so every tick) for `ticks` ms.
fn rolled(config: EstimatorConfig, omega: f64, ticks: i64) -> AngleEstimator {
    let mut e = AngleEstimator::new(config, 0.05);
    e.reset(0);
    for k in 1..=ticks {
        e.tick(k * MS, 1e-3, Motion::Rolling { rate: Some(omega) });
    }
    e
}

#[test]
fn a_free_spin_follows_the_constant_friction_closed_form() {
    let config = EstimatorConfig { free_spin_friction: 0.3, ..EstimatorConfig::default() };
    let mut e = rolled(config, 20.0, 200);
    let (theta0, omega0) = (e.angle(), e.rate());
    assert!((omega0 - 20.0).abs() < 1e-3, "{omega0}");
    let alpha = 0.3 * 9.806_65 / 0.05;
    for k in 1..=400i64 {
        e.tick((200 + k) * MS, 1e-3, Motion::Free);
        let t = k as f64 * 1e-3;
        let stop = omega0 / alpha;
        let expected =
            if t < stop { theta0 + omega0 * t - 0.5 * alpha * t * t } else { theta0 + omega0 * omega0 / (2.0 * alpha) };
        assert!((e.angle() - expected).abs() < 1e-9, "t {t}: {} vs {expected}", e.angle());
    }
    assert_eq!(e.rate(), 0.0);
    assert_eq!(FreeSpin::new(0.3, 0.05).deceleration, alpha);
}

#[test]
fn the_steady_state_gain_is_the_alpha_beta_filters_closed_form() {
    // Frames every tick at its instant, a free cube without friction: the filter is the
    // alpha-beta filter of the discrete white-noise acceleration model, whose steady gains
    // Kalata (1984) gives in closed form from the tracking index lambda.
    for (psd, sigma) in [(1e3, 0.01), (1e4, 0.002), (10.0, 0.05)] {
        let config = EstimatorConfig { free_accel_psd: psd, camera_angle_std: sigma, ..config() };
        let mut e = AngleEstimator::new(config, 0.05);
        e.reset(0);
        let dt = 1e-3;
        for k in 1..=20_000i64 {
            e.tick(k * MS, dt, Motion::Free);
            assert_eq!(e.fuse_frame(k * MS, 0.0), FrameOutcome::Fused);
        }
        e.tick(20_001 * MS, dt, Motion::Free);
        let before = (e.angle(), e.rate());
        e.fuse_frame(20_001 * MS, before.0 + 0.1);
        let gain = ((e.angle() - before.0) / 0.1, (e.rate() - before.1) / 0.1);
        let lambda = (psd / dt).sqrt() * dt * dt / sigma;
        let root = (lambda * lambda + 8.0 * lambda).sqrt();
        let alpha = -(lambda * lambda + 8.0 * lambda - (lambda + 4.0) * root) / 8.0;
        let beta = (lambda * lambda + 4.0 * lambda - lambda * root) / 4.0;
        assert!((gain.0 - alpha).abs() < 1e-9, "psd {psd}: alpha {} vs {alpha}", gain.0);
        assert!((gain.1 - beta / dt).abs() < 1e-6 * (beta / dt), "psd {psd}: beta/dt {} vs {}", gain.1, beta / dt);
    }
}

/// Camera angle of a cube at `theta`, modulo 90 deg.
fn wrapped(theta: f64) -> f64 {
    theta - FRAC_PI_2 * (theta / FRAC_PI_2).round()
}

#[test]
fn a_late_frame_replayed_matches_the_frame_fused_at_its_exposure() {
    let truth = |t: f64| 0.2 + 12.0 * t;
    let rate = |k: i64| Motion::Rolling { rate: Some(12.0 + 0.5 * (k as f64 * 0.37).sin()) };
    let (mut late, mut on_time) = (AngleEstimator::new(config(), 0.05), AngleEstimator::new(config(), 0.05));
    late.reset(0);
    on_time.reset(0);
    let latency = 23;
    for k in 1..=120i64 {
        late.tick(k * MS, 1e-3, rate(k));
        on_time.tick(k * MS, 1e-3, rate(k));
        if k % 8 == 0 {
            on_time.fuse_frame(k * MS, wrapped(truth(k as f64 * 1e-3)));
        }
        let exposed = k - latency;
        if exposed > 0 && exposed % 8 == 0 {
            assert_eq!(late.fuse_frame(exposed * MS, wrapped(truth(exposed as f64 * 1e-3))), FrameOutcome::Fused);
        }
    }
    let mut replay = AngleEstimator::new(config(), 0.05);
    replay.reset(0);
    for k in 1..=120i64 {
        replay.tick(k * MS, 1e-3, rate(k));
        if k % 8 == 0 && k <= 120 - latency {
            replay.fuse_frame(k * MS, wrapped(truth(k as f64 * 1e-3)));
        }
    }
    assert!((late.angle() - replay.angle()).abs() < 1e-12, "{} vs {}", late.angle(), replay.angle());
    assert!((late.rate() - replay.rate()).abs() < 1e-9);
    assert!((late.angle_std() - replay.angle_std()).abs() < 1e-15);
    // And the estimate is good: within a few camera sigmas of the truth, unwrapped past 45 deg.
    assert!((late.angle() - truth(0.120)).abs() < 0.03, "{} vs {}", late.angle(), truth(0.120));
    assert!(on_time.angle_std() <= late.angle_std());
}

#[test]
fn a_frame_between_ticks_is_fused_at_its_exposure_instant() {
    // With no rate measurements, fusing 0.4 ms after a tick equals two sub-ticks around it.
    let free = EstimatorConfig { free_spin_friction: 0.5, ..config() };
    let mut a = rolled(free, 10.0, 50);
    let mut b = a.clone();
    a.tick(51 * MS, 1e-3, Motion::Free);
    a.tick(52 * MS, 1e-3, Motion::Free);
    assert_eq!(a.fuse_frame(50 * MS + 400_000, 0.5), FrameOutcome::Fused);
    b.tick(50 * MS + 400_000, 0.4e-3, Motion::Free);
    b.fuse_frame(50 * MS + 400_000, 0.5);
    b.tick(51 * MS, 0.6e-3, Motion::Free);
    b.tick(52 * MS, 1e-3, Motion::Free);
    assert!((a.angle() - b.angle()).abs() < 1e-12 && (a.rate() - b.rate()).abs() < 1e-9);
}

#[test]
fn a_frame_older_than_the_history_is_dropped_and_changes_nothing() {
    let mut e = rolled(config(), 5.0, HISTORY_TICKS as i64 + 10);
    let before = (e.angle(), e.rate(), e.angle_std());
    assert_eq!(e.fuse_frame(5 * MS, 0.3), FrameOutcome::OutOfHistory);
    assert_eq!((e.angle(), e.rate(), e.angle_std()), before);
}

#[test]
fn the_estimate_is_deterministic() {
    let run = || {
        let mut e = rolled(config(), 7.0, 40);
        e.fuse_frame(17 * MS + 123, 0.1);
        (e.angle().to_bits(), e.rate().to_bits(), e.angle_std().to_bits())
    };
    assert_eq!(run(), run());
}

/// A textbook Kalman filter on (angle, rate) with full matrices and Joseph-form updates:
/// the oracle of the estimator's written-out covariance algebra.
struct TextbookFilter {
    x: Vector2<f64>,
    p: Matrix2<f64>,
}

impl TextbookFilter {
    fn predict(&mut self, dt: f64, psd: f64) {
        let f = Matrix2::new(1.0, dt, 0.0, 1.0);
        let q = psd * Matrix2::new(dt.powi(3) / 4.0, dt * dt / 2.0, dt * dt / 2.0, dt);
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + q;
    }

    fn update(&mut self, h: Vector2<f64>, z: f64, r: f64) {
        let s = (h.transpose() * self.p * h)[0] + r;
        let k = self.p * h / s;
        self.x += k * (z - h.dot(&self.x));
        let a = Matrix2::identity() - k * h.transpose();
        self.p = a * self.p * a.transpose() + k * k.transpose() * r;
    }
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config::with_cases(64))]
    #[test]
    fn the_filter_is_a_textbook_kalman_filter(
        rates in proptest::collection::vec(-30.0..30.0f64, 40..120),
        frame_every in 2usize..12,
        frame_error in -0.2..0.2f64,
    ) {
        let config = EstimatorConfig { free_spin_friction: 0.0, ..EstimatorConfig::default() };
        let mut e = AngleEstimator::new(config, 0.05);
        e.reset(0);
        let s0 = config.initial_angle_std;
        let mut oracle = TextbookFilter { x: Vector2::zeros(), p: Matrix2::new(s0 * s0, 0.0, 0.0, 1e-4) };
        let (r_rate, r_cam) = (config.rolling_rate_std.powi(2), config.camera_angle_std.powi(2));
        let mut truth = 0.0;
        for (k, &rate) in rates.iter().enumerate() {
            let t = (k as i64 + 1) * MS;
            truth += rate * 1e-3;
            e.tick(t, 1e-3, Motion::Rolling { rate: Some(rate) });
            oracle.predict(1e-3, config.rolling_accel_psd);
            oracle.update(Vector2::new(0.0, 1.0), rate, r_rate);
            if k % frame_every == 0 {
                // A frame at this tick, in the branch nearest the prediction (small angles).
                let theta = truth + frame_error;
                proptest::prop_assert_eq!(e.fuse_frame(t, theta), FrameOutcome::Fused);
                oracle.update(Vector2::new(1.0, 0.0), theta, r_cam);
            }
            let scale = 1.0 + oracle.x.abs().max();
            proptest::prop_assert!((e.angle() - oracle.x[0]).abs() < 1e-11 * scale, "tick {}: {} vs {}", k, e.angle(), oracle.x[0]);
            proptest::prop_assert!((e.rate() - oracle.x[1]).abs() < 1e-11 * scale, "tick {}: {} vs {}", k, e.rate(), oracle.x[1]);
            let std = oracle.p[(0, 0)].sqrt();
            proptest::prop_assert!((e.angle_std() - std).abs() < 1e-11 * std, "tick {}: std {} vs {}", k, e.angle_std(), std);
        }
    }
}
