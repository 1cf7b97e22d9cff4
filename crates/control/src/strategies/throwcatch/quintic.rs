//! Quintic polynomials that meet a position, velocity and acceleration at both ends:
//! the smooth segments the throw and catch trajectories are made of.

use crate::error::{ControlError, positive};

/// Position, velocity and acceleration of one coordinate at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematic {
    pub p: f64,
    pub v: f64,
    pub a: f64,
}

impl Kinematic {
    pub const fn new(p: f64, v: f64, a: f64) -> Self {
        Self { p, v, a }
    }
}

/// `p(t) = c0 + c1 t + ... + c5 t^5` on `[0, duration]` with `p, p', p''` given at both
/// ends. Outside the interval it is extended by the end states' constant-acceleration
/// motion (before 0 and after `duration`), which keeps it C2 at the joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quintic {
    c: [f64; 6],
    duration: f64,
    start: Kinematic,
    end: Kinematic,
}

impl Quintic {
    /// The quintic from `start` at t = 0 to `end` at t = `duration` (> 0).
    pub fn new(start: Kinematic, end: Kinematic, duration: f64) -> Result<Self, ControlError> {
        let t = positive("quintic duration", duration)?;
        for (name, value) in [
            ("quintic start position", start.p),
            ("quintic start velocity", start.v),
            ("quintic start acceleration", start.a),
            ("quintic end position", end.p),
            ("quintic end velocity", end.v),
            ("quintic end acceleration", end.a),
        ] {
            if !value.is_finite() {
                return Err(ControlError::InvalidConfig { name, value, requirement: "finite" });
            }
        }
        let (p0, v0, a0, p1, v1, a1) = (start.p, start.v, start.a, end.p, end.v, end.a);
        let (t2, t3) = (t * t, t * t * t);
        let c = [
            p0,
            v0,
            0.5 * a0,
            (20.0 * (p1 - p0) - (8.0 * v1 + 12.0 * v0) * t - (3.0 * a0 - a1) * t2) / (2.0 * t3),
            (30.0 * (p0 - p1) + (14.0 * v1 + 16.0 * v0) * t + (3.0 * a0 - 2.0 * a1) * t2) / (2.0 * t3 * t),
            (12.0 * (p1 - p0) - 6.0 * (v1 + v0) * t - (a0 - a1) * t2) / (2.0 * t3 * t2),
        ];
        Ok(Self { c, duration: t, start, end })
    }

    /// The segment's length in time (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Position, velocity and acceleration at `t`.
    pub fn at(&self, t: f64) -> Kinematic {
        if t <= 0.0 {
            return extend(&self.start, t);
        }
        if t >= self.duration {
            return extend(&self.end, t - self.duration);
        }
        let c = &self.c;
        let p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
        let v = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
        let a = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
        Kinematic { p, v, a }
    }
}

/// The state `s` carried on at constant acceleration for `dt`.
fn extend(s: &Kinematic, dt: f64) -> Kinematic {
    Kinematic { p: s.p + s.v * dt + 0.5 * s.a * dt * dt, v: s.v + s.a * dt, a: s.a }
}
