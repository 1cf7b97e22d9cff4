//! The impedance law, its gain schedule, the velocity estimate, the collision detector
//! and the reflex against independent oracles: the law written out element by element,
//! the position-velocity cascade it claims to equal, the closed-form response of a
//! damped oscillator, and hand-built encoder sequences.

use nalgebra::{SVector, Vector2};
use proptest::prelude::*;
use regrasp_control::impedance::*;

type V4 = SVector<f64, 4>;

fn v4(a: [f64; 4]) -> V4 {
    V4::from_column_slice(&a)
}

fn gains4() -> impl Strategy<Value = ([f64; 4], [f64; 4])> {
    (proptest::array::uniform4(0.0..10.0f64), proptest::array::uniform4(0.0..0.2f64))
}

fn vec4(range: std::ops::Range<f64>) -> impl Strategy<Value = [f64; 4]> {
    proptest::array::uniform4(range)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 500, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn law_is_the_saturated_impedance_written_out(
        (k, d) in gains4(), q_star in vec4(-3.0..3.0), qd_star in vec4(-5.0..5.0), ff in vec4(-0.5..0.5),
        q in vec4(-3.0..3.0), qd in vec4(-20.0..20.0), limit in vec4(0.1..3.0),
    ) {
        let gains = JointGains::new(v4(k), v4(d)).unwrap();
        let sp = Setpoint::new(v4(q_star), v4(qd_star), v4(ff)).unwrap();
        let cfg = ImpedanceConfig::new(v4(limit), GainRateLimit::unbounded()).unwrap();
        let mut law = ImpedanceLaw::new(cfg, gains, sp);
        let out = law.update(0.0, &v4(q), &v4(qd)).unwrap();
        for i in 0..4 {
            let raw = k[i] * (q_star[i] - q[i]) + d[i] * (qd_star[i] - qd[i]) + ff[i];
            let expected = raw.clamp(-limit[i], limit[i]);
            prop_assert!((out.torque[i] - expected).abs() <= 1e-12 * (1.0 + raw.abs()));
            prop_assert_eq!(out.saturated[i], raw.abs() > limit[i]);
            prop_assert!(out.torque[i].abs() <= limit[i]);
        }
    }

    #[test]
    fn cascade_gains_reproduce_the_position_velocity_loop(
        kp in vec4(0.0..200.0), kv in vec4(0.0..0.1), q_star in vec4(-3.0..3.0), q in vec4(-3.0..3.0),
        qd_star in vec4(-5.0..5.0), qd in vec4(-20.0..20.0),
    ) {
        let gains = JointGains::from_cascade(v4(kp), v4(kv)).unwrap();
        let sp = Setpoint::new(v4(q_star), v4(qd_star), V4::zeros()).unwrap();
        let tau = impedance_torque(&gains, &sp, &v4(q), &v4(qd));
        for i in 0..4 {
            // The drive's loop: velocity setpoint from the position error, torque from the velocity error.
            let velocity_setpoint = kp[i] * (q_star[i] - q[i]) + qd_star[i];
            let cascade = kv[i] * (velocity_setpoint - qd[i]);
            prop_assert!((tau[i] - cascade).abs() <= 1e-12 * (1.0 + cascade.abs()));
        }
    }

    #[test]
    fn gain_changes_never_exceed_the_rate_bound(
        k0 in vec4(0.0..5.0), k1 in vec4(0.0..5.0), rate in 1.0..5000.0f64, dt in 1e-4..5e-3f64,
    ) {
        let d = V4::repeat(0.01);
        let start = JointGains::new(v4(k0), d).unwrap();
        let target = JointGains::new(v4(k1), d).unwrap();
        let cfg = ImpedanceConfig::new(V4::repeat(f64::INFINITY), GainRateLimit::uniform(rate, rate).unwrap()).unwrap();
        let mut law = ImpedanceLaw::new(cfg, start, Setpoint::hold(V4::zeros()).unwrap());
        law.update(0.0, &V4::zeros(), &V4::zeros()).unwrap();
        law.set_target_gains(target);
        let mut previous = *law.gains().stiffness();
        let gap = (v4(k1) - v4(k0)).abs().max();
        let ticks = (gap / (rate * dt)).ceil() as usize;
        for n in 1..=ticks + 1 {
            let out = law.update(n as f64 * dt, &V4::zeros(), &V4::zeros()).unwrap();
            let step = (out.gains.stiffness() - previous).abs().max();
            prop_assert!(step <= rate * dt * (1.0 + 1e-9), "step {step} > {}", rate * dt);
            previous = *out.gains.stiffness();
        }
        // Reached exactly, after no more ticks than the bound allows.
        prop_assert_eq!(*law.gains().stiffness(), v4(k1));
    }
}

#[test]
fn an_unbounded_rate_is_a_true_step() {
    let cfg = ImpedanceConfig::new(V4::repeat(1.0), GainRateLimit::unbounded()).unwrap();
    let low = JointGains::new(V4::repeat(1.0), V4::repeat(0.1)).unwrap();
    let high = JointGains::new(V4::repeat(5.0), V4::repeat(0.2)).unwrap();
    let mut law = ImpedanceLaw::new(cfg, low, Setpoint::hold(V4::zeros()).unwrap());
    law.update(0.0, &V4::zeros(), &V4::zeros()).unwrap();
    law.set_target_gains(high);
    let out = law.update(0.001, &V4::zeros(), &V4::zeros()).unwrap();
    assert_eq!(out.gains, high);
}

#[test]
fn closed_loop_response_is_the_damped_oscillator() {
    // One joint of unit-free inertia I under tau = K (q* - q) - D qd, started at rest at q0:
    // q(t) = q* + (q0 - q*) e^{-zeta w t} (cos(wd t) + zeta w / wd sin(wd t)).
    let (inertia, k, d): (f64, f64, f64) = (2e-4, 2.0, 0.004);
    let w = (k / inertia).sqrt();
    let zeta = d / (2.0 * (k * inertia).sqrt());
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let cfg = ImpedanceConfig::new(SVector::<f64, 1>::repeat(f64::INFINITY), GainRateLimit::unbounded()).unwrap();
    let gains = JointGains::new(SVector::<f64, 1>::repeat(k), SVector::<f64, 1>::repeat(d)).unwrap();
    let q_star = 0.3;
    let mut law = ImpedanceLaw::new(cfg, gains, Setpoint::hold(SVector::<f64, 1>::repeat(q_star)).unwrap());
    let (mut q, mut qd) = (0.0f64, 0.0f64);
    let dt = 1e-6;
    let mut worst = 0.0f64;
    for n in 0..20_000 {
        let t = n as f64 * dt;
        let exact = q_star - q_star * (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
        worst = worst.max((q - exact).abs());
        let tau = law.update(t, &SVector::<f64, 1>::repeat(q), &SVector::<f64, 1>::repeat(qd)).unwrap().torque[0];
        qd += tau / inertia * dt; // semi-implicit Euler
        q += qd * dt;
    }
    assert!(worst < 1e-3 * q_star, "largest deviation from the closed form {worst}");
}

#[test]
fn bad_gains_and_inputs_are_errors_naming_them() {
    let err = JointGains::new(v4([1.0, -2.0, 1.0, 1.0]), V4::zeros()).unwrap_err();
    assert!(matches!(err, ImpedanceError::OutOfRange { name: "stiffness", element: Element(Some(1)), .. }));
    assert_eq!(err.to_string(), "stiffness[1] must be >= 0, got -2");
    let err = JointGains::new(V4::zeros(), v4([0.0, 0.0, f64::NAN, 0.0])).unwrap_err();
    assert_eq!(err.to_string(), "damping[2] must be finite, got NaN");
    assert!(ImpedanceConfig::new(v4([1.0, 0.0, 1.0, 1.0]), GainRateLimit::unbounded()).is_err());
    assert!(GainRateLimit::<4>::uniform(-1.0, 1.0).unwrap_err().to_string().contains("max_stiffness_rate"));
    let cfg = ImpedanceConfig::new(V4::repeat(1.0), GainRateLimit::unbounded()).unwrap();
    let mut law = ImpedanceLaw::new(cfg, JointGains::zero(), Setpoint::hold(V4::zeros()).unwrap());
    let err = law.update(0.0, &v4([0.0, f64::INFINITY, 0.0, 0.0]), &V4::zeros()).unwrap_err();
    assert_eq!(err.to_string(), "joint position[1] must be finite, got inf");
    law.update(0.0, &V4::zeros(), &V4::zeros()).unwrap();
    let err = law.update(0.0, &V4::zeros(), &V4::zeros()).unwrap_err();
    assert_eq!(err, ImpedanceError::TimeNotIncreasing { t: 0.0, previous: 0.0 });
    assert!(Setpoint::hold(v4([0.0, 0.0, 0.0, f64::NAN])).is_err());
}

#[test]
fn velocity_estimate_is_the_backward_difference_then_smoothed() {
    let mut raw = VelocityEstimator::<2>::new(0.0).unwrap();
    let dt = 1e-3;
    let q = |t: f64| Vector2::new(3.0 * t * t, -2.0 * t);
    assert_eq!(raw.update(0.0, &q(0.0)).unwrap(), Vector2::zeros());
    for n in 1..50 {
        let t = n as f64 * dt;
        let v = raw.update(t, &q(t)).unwrap();
        // (q(t) - q(t - dt)) / dt = 3 (2 t - dt) and -2.
        assert!((v.x - 3.0 * (2.0 * t - dt)).abs() < 1e-9);
        assert!((v.y + 2.0).abs() < 1e-9);
    }
    // With a time constant, a constant velocity is approached geometrically.
    let tau = 2e-3;
    let mut smooth = VelocityEstimator::<2>::new(tau).unwrap();
    smooth.update(0.0, &Vector2::zeros()).unwrap();
    let blend = dt / (tau + dt);
    for n in 1..20 {
        let t = n as f64 * dt;
        let v = smooth.update(t, &Vector2::new(t, 0.0)).unwrap();
        let expected = 1.0 - (1.0 - blend).powi(n);
        assert!((v.x - expected).abs() < 1e-12, "tick {n}: {} vs {expected}", v.x);
    }
    assert!(smooth.update(0.0, &Vector2::zeros()).is_err());
    assert!(VelocityEstimator::<2>::new(-1.0).is_err());
}

fn detector(deviation: f64, effort: f64, debounce: u32) -> CollisionDetector<4> {
    CollisionDetector::new(CollisionConfig::new(V4::repeat(deviation), V4::repeat(effort), debounce).unwrap())
}

#[test]
fn detector_fires_after_debounce_on_the_worst_joint() {
    let mut det = detector(0.01, f64::INFINITY, 2);
    let base = v4([0.1, 0.2, 0.3, 0.4]);
    det.arm();
    assert_eq!(det.update(0.0, &base, &V4::zeros()).unwrap(), None); // baseline
    // Noise below the threshold never fires, however long.
    for n in 1..100 {
        let q = base + V4::repeat(0.009 * if n % 2 == 0 { 1.0 } else { -1.0 });
        assert_eq!(det.update(n as f64 * 1e-3, &q, &V4::zeros()).unwrap(), None);
    }
    // One sample over, then back: the debounce resets.
    assert_eq!(det.update(0.1, &(base + v4([0.02, 0.0, 0.0, 0.0])), &V4::zeros()).unwrap(), None);
    assert_eq!(det.update(0.101, &base, &V4::zeros()).unwrap(), None);
    // Two samples over: joint 2 deviates most (0.05 vs 0.03).
    let hit = base + v4([0.03, 0.0, -0.05, 0.0]);
    assert_eq!(det.update(0.102, &hit, &V4::zeros()).unwrap(), None);
    let c = det.update(0.103, &hit, &V4::zeros()).unwrap().expect("collision");
    assert_eq!((c.t, c.joint, c.signal), (0.103, 2, CollisionSignal::EncoderDeviation));
    assert!((c.value - 0.05).abs() < 1e-12 && c.threshold == 0.01);
    // Latched: reported once.
    assert_eq!(det.update(0.104, &hit, &V4::zeros()).unwrap(), None);
    assert_eq!(det.detected().map(|d| d.joint), Some(2));
}

#[test]
fn detector_uses_motor_effort_and_ignores_switched_off_signals() {
    let mut det = detector(f64::INFINITY, 0.05, 1);
    det.arm();
    det.update(0.0, &V4::zeros(), &v4([0.01, 0.0, 0.0, 0.0])).unwrap();
    // A large deviation does not count: that signal is off.
    assert_eq!(det.update(0.001, &V4::repeat(1.0), &v4([0.01, 0.0, 0.0, 0.0])).unwrap(), None);
    let c = det.update(0.002, &V4::zeros(), &v4([0.01, 0.07, 0.0, 0.0])).unwrap().unwrap();
    assert_eq!((c.joint, c.signal), (1, CollisionSignal::MotorEffort));
    // An unarmed detector never fires.
    let mut idle = detector(0.01, 0.01, 1);
    assert_eq!(idle.update(0.0, &V4::repeat(5.0), &V4::repeat(5.0)).unwrap(), None);
    assert!(CollisionConfig::<4>::new(V4::repeat(0.01), V4::repeat(0.01), 0).is_err());
}

#[test]
fn reflex_commands_the_goal_with_ramped_gains_on_collision() {
    let kv = V4::repeat(0.02);
    let approach_gains = JointGains::from_cascade(V4::repeat(20.0), kv).unwrap();
    let reflex_gains = JointGains::from_cascade(v4([100.0, 100.0, 50.0, 50.0]), kv).unwrap();
    let rate = 200.0; // N m/rad per s: the step of 1.6 N m/rad takes 8 ticks of 1 ms
    let cfg = ReflexConfig {
        impedance: ImpedanceConfig::new(V4::repeat(10.0), GainRateLimit::uniform(rate, f64::INFINITY).unwrap())
            .unwrap(),
        collision: CollisionConfig::new(V4::repeat(0.01), V4::repeat(f64::INFINITY), 2).unwrap(),
        velocity_time_constant: 0.0,
        approach: Setpoint::hold(v4([1.0, 0.5, 0.7, 1.5])).unwrap(),
        approach_gains,
        goal: Setpoint::hold(v4([0.4, 0.6, 0.8, 1.2])).unwrap(),
        reflex_gains,
    };
    let mut r = ReflexController::new(cfg).unwrap();
    r.reset();
    r.arm();
    let q = v4([1.0, 0.5, 0.7, 1.5]);
    let dt = 1e-3;
    for n in 0..10 {
        let out = r.update(n as f64 * dt, &q).unwrap();
        assert_eq!(out.phase, ReflexPhase::Approach);
        assert_eq!(out.command.gains, approach_gains);
        assert!(out.command.torque.norm() < 1e-12, "holding its setpoint");
    }
    let bumped = q + v4([0.0, 0.02, 0.0, 0.0]);
    assert!(r.update(10.0 * dt, &bumped).unwrap().fired.is_none());
    let out = r.update(11.0 * dt, &bumped).unwrap();
    assert!(out.fired.is_some());
    assert_eq!(out.phase, ReflexPhase::Reflex);
    assert_eq!(r.law().setpoint(), &cfg.goal);
    // The stiffness climbs by rate * dt per tick until it reaches the reflex gains.
    let mut k_prev = *out.command.gains.stiffness();
    let mut ticks = 0;
    while r.law().gains() != &reflex_gains {
        ticks += 1;
        let out = r.update((11 + ticks) as f64 * dt, &bumped).unwrap();
        let step = (out.command.gains.stiffness() - k_prev).abs().max();
        assert!(step <= rate * dt + 1e-12);
        k_prev = *out.command.gains.stiffness();
        assert!(ticks < 100);
    }
    let needed = ((reflex_gains.stiffness() - approach_gains.stiffness()).abs().max() / (rate * dt)).ceil() as usize;
    assert!(ticks + 1 >= needed && ticks <= needed, "{ticks} ticks for {needed} steps");
}

#[test]
fn a_refused_sample_leaves_the_velocity_estimate_as_it_was() {
    // A 1e307 rad jump in 1 ms overflows the difference: refused, and not kept.
    let mut v = VelocityEstimator::<2>::new(2e-3).unwrap();
    v.update(0.0, &Vector2::zeros()).unwrap();
    let before = v.update(1e-3, &Vector2::new(1e-3, 0.0)).unwrap();
    let err = v.update(2e-3, &Vector2::new(1e307, 0.0)).unwrap_err();
    assert!(matches!(err, ImpedanceError::NonFinite { name: "joint velocity", .. }), "{err}");
    assert_eq!(*v.estimate(), before);
    // The next sample is differenced against the last accepted one, as if the glitch never came.
    let mut clean = VelocityEstimator::<2>::new(2e-3).unwrap();
    clean.update(0.0, &Vector2::zeros()).unwrap();
    clean.update(1e-3, &Vector2::new(1e-3, 0.0)).unwrap();
    assert_eq!(
        v.update(3e-3, &Vector2::new(2e-3, 0.0)).unwrap(),
        clean.update(3e-3, &Vector2::new(2e-3, 0.0)).unwrap()
    );
}
