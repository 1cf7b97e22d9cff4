//! The phases of one scoop and the arm's motion in each.

use crate::phase_enum::phase_enum;

phase_enum! {
    /// Where a scoop is.
    pub enum ScoopPhase {
        /// The arm descends at constant speed; the digits hold the approach configuration
        /// with low gains; the collision detector is armed.
        Approach => "approach",
        /// Collision detected: the digits are commanded to the goal with the strike gains
        /// (the thumb strikes, the finger presses, they close); the arm comes to rest.
        Strike => "strike",
        /// The arm lifts the closed gripper.
        Lift => "lift",
        /// The arm holds still at the top.
        Hold => "hold",
        /// The scoop is over; the controller keeps holding.
        Done => "done",
        /// No collision within the approach timeout: the arm stops, the digits keep the
        /// approach configuration.
        Missed => "missed",
    }
}

impl ScoopPhase {
    /// Whether the scoop has ended (successfully or not, as a judge will tell).
    pub fn is_final(self) -> bool {
        matches!(self, ScoopPhase::Done | ScoopPhase::Missed)
    }
}

/// A piece of the arm's vertical reference: from `(t0, z0, v0)`, accelerate at `accel`
/// toward `v_end` and keep it. Positions are relative to the arm's start (m, z up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ArmSegment {
    pub t0: f64,
    pub z0: f64,
    pub v0: f64,
    pub accel: f64,
    pub v_end: f64,
}

impl ArmSegment {
    pub fn constant(t0: f64, z0: f64, v: f64) -> Self {
        Self { t0, z0, v0: v, accel: 0.0, v_end: v }
    }

    /// Change the velocity from `v0` to `v_end` at `|accel|`.
    pub fn ramp(t0: f64, z0: f64, v0: f64, v_end: f64, accel: f64) -> Self {
        Self { t0, z0, v0, accel: accel.abs().copysign(v_end - v0), v_end }
    }

    /// (position, velocity) at `t >= t0`.
    pub fn at(&self, t: f64) -> (f64, f64) {
        let dt = (t - self.t0).max(0.0);
        if self.accel == 0.0 {
            return (self.z0 + self.v0 * dt, self.v0);
        }
        let t_ramp = (self.v_end - self.v0) / self.accel; // >= 0 by construction
        if dt < t_ramp {
            (self.z0 + self.v0 * dt + 0.5 * self.accel * dt * dt, self.v0 + self.accel * dt)
        } else {
            let z_ramp = self.z0 + self.v0 * t_ramp + 0.5 * self.accel * t_ramp * t_ramp;
            (z_ramp + self.v_end * (dt - t_ramp), self.v_end)
        }
    }
}
