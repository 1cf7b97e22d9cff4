//! A learned-looking spin profile for the spin tests and bench: the tips approach the
//! disk, wind up counter-clockwise, fling clockwise (accelerating, pushing) and open.

#![allow(dead_code)]

use regrasp_control::strategies::spin::{HandGeometry, ProfileData, SpinConfig, SpinHand};
use regrasp_rtloop::Period;

/// The period of a 1 kHz loop running on schedule.
pub const TICK: Period = Period { nominal_ns: 1_000_000, elapsed_ns: 1_000_000, measured_ns: 1_000_000 };

pub fn profile() -> ProfileData {
    let hand = SpinHand::new(HandGeometry::SCALED).unwrap();
    let r = hand.contact_radius();
    let dt = 0.005;
    let (mut theta, mut force) = (Vec::new(), Vec::new());
    for k in 0..400 {
        let t = k as f64 * dt;
        let smooth = |u: f64| {
            let u = u.clamp(0.0, 1.0);
            u * u * (3.0 - 2.0 * u)
        };
        let (radius, beta, push) = if t < 0.3 {
            (r + 0.012 - 0.016 * smooth(t / 0.3), 0.0, 0.0)
        } else if t < 1.1 {
            (r - 0.004, 0.33 * smooth((t - 0.3) / 0.8), 0.0)
        } else if t < 1.55 {
            let u = (t - 1.1) / 0.45;
            (r - 0.004, 0.33 - 0.47 * u * u, 2.5 * u)
        } else {
            (r - 0.004 + 0.024 * smooth((t - 1.55) / 0.25), -0.14, 0.0)
        };
        let q = hand.pose(radius, beta).unwrap();
        theta.push([q[0], q[1], q[2], q[3]]);
        force.push([push, push]);
    }
    ProfileData { dt, theta, force, t_contact: 0.3, t_spin: 1.1, t_release: 1.55 }
}

pub fn config(target: f64) -> SpinConfig {
    SpinConfig { profile: profile(), target, ..SpinConfig::default() }
}
