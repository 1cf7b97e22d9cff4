//! Which grasp acts when, and with what share: the linear shift of the grasping
//! parameters (eqs. 20-21) and the instantaneous switch.
//!
//! The paper writes `h_a(t) = (t_f - t) / t_f h_a(t_0)` and `h_b(t) = t / t_f h_b(t_f)`,
//! which start at t = 0, not at t_0 (at t_0 = 6 s, t_f = 8 s it would start the shift
//! at 25 %); this module shifts over `[t_0, t_f]`:
//! `h_a(t) = (t_f - t) / (t_f - t_0) h_a(t_0)`, `h_b(t) = (t - t_0) / (t_f - t_0) h_b(t_f)`.
//! The resultant the fingers must give the object is shared by [`load_shares`]: the
//! squares of those shares, normalised, so that a finger joining or leaving the grasp
//! carries mostly grasping force (along the lines between contacts, well inside its
//! friction cone) while its share is small, and the load moves to it once it presses.

use super::config::{FourFingerConfig, RegraspMode};

/// The shares `(s_a, s_b)` of the initial and final grasps at `t` (s from the reset).
#[inline]
pub fn shares(c: &FourFingerConfig, t: f64) -> (f64, f64) {
    match c.mode {
        RegraspMode::Hold => (1.0, 0.0),
        RegraspMode::Instantaneous => {
            if t < c.switch_time {
                (1.0, 0.0)
            } else {
                (0.0, 1.0)
            }
        }
        RegraspMode::Smooth => {
            if t < c.t0 {
                (1.0, 0.0)
            } else if t >= c.tf {
                (0.0, 1.0)
            } else {
                let s = (t - c.t0) / (c.tf - c.t0);
                (1.0 - s, s)
            }
        }
    }
}

/// The shares of the resultant `T` the initial and final grasps carry for the grasp
/// shares `(s_a, s_b)`: `s_a² / (s_a² + s_b²)` and `s_b² / (s_a² + s_b²)`.
#[inline]
pub fn load_shares(s_a: f64, s_b: f64) -> (f64, f64) {
    let (a, b) = (s_a * s_a, s_b * s_b);
    let sum = a + b;
    if sum > 0.0 { (a / sum, b / sum) } else { (1.0, 0.0) }
}

/// When the joining finger's approach ends (s): when its transition starts, at t0 for
/// the smooth shift and at the switch for the instantaneous one (with
/// `instantaneous_approach`: the same pre-contact in both modes); `None` for the lift
/// and for an instantaneous switch without the approach, whose joining finger waits
/// where it is until the switch.
#[inline]
pub fn approach_end(c: &FourFingerConfig) -> Option<f64> {
    match c.mode {
        RegraspMode::Smooth => Some(c.t0),
        RegraspMode::Instantaneous if c.instantaneous_approach => Some(c.switch_time),
        RegraspMode::Hold | RegraspMode::Instantaneous => None,
    }
}

/// The joining finger's approach force (N) at `t` (s) for an approach that ends at
/// `end`: 0 before `end - approach_time`, then ramping linearly to `approach_force` at
/// `end` (the caller fades it with the final grasp's share).
#[inline]
pub fn approach_force(c: &FourFingerConfig, end: f64, t: f64) -> f64 {
    let begin = end - c.approach_time;
    if t < begin || c.approach_time <= 0.0 {
        return 0.0;
    }
    c.approach_force * ((t - begin) / c.approach_time).min(1.0)
}

/// Minimum-jerk profile of the lift: `(s, ds/dt, d²s/dt²)` with s from 0 to 1 over
/// `[start, start + duration]`.
#[inline]
pub fn minimum_jerk(t: f64, start: f64, duration: f64) -> (f64, f64, f64) {
    let x = ((t - start) / duration).clamp(0.0, 1.0);
    if x <= 0.0 || x >= 1.0 {
        return (x, 0.0, 0.0);
    }
    let (x2, x3) = (x * x, x * x * x);
    let s = 10.0 * x3 - 15.0 * x3 * x + 6.0 * x3 * x2;
    let ds = (30.0 * x2 - 60.0 * x3 + 30.0 * x2 * x2) / duration;
    let dds = (60.0 * x - 180.0 * x2 + 120.0 * x3) / (duration * duration);
    (s, ds, dds)
}
