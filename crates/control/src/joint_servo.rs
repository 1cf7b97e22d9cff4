//! Joint servo of N joints: a PD law on a rate-limited position reference, with torque
//! saturation. Velocity control is the same servo fed by an integrated velocity
//! reference, as on a position-controlled hand (the reference holds any preload).

use nalgebra::SVector;

use crate::error::{Result, non_negative, positive};

/// Gains and limits of a [`JointServo`], the same for every joint.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct ServoGains {
    /// Position gain (N m / rad).
    pub kp: f64,
    /// Velocity gain (N m s / rad).
    pub kd: f64,
    /// Torque limit (N m), symmetric.
    pub torque_limit: f64,
    /// Speed limit of the reference (rad / s).
    pub speed_limit: f64,
    /// Acceleration limit of the reference when it moves toward a target (rad / s^2).
    pub accel_limit: f64,
}

impl Default for ServoGains {
    /// The in-hand strategy's servo (its fingers' motors).
    fn default() -> Self {
        Self { kp: 8.0, kd: 0.08, torque_limit: 2.0, speed_limit: 40.0, accel_limit: 4000.0 }
    }
}

impl ServoGains {
    pub fn validated(self) -> Result<Self> {
        positive("kp", self.kp)?;
        non_negative("kd", self.kd)?;
        positive("torque_limit", self.torque_limit)?;
        positive("speed_limit", self.speed_limit)?;
        positive("accel_limit", self.accel_limit)?;
        Ok(self)
    }
}

/// A PD servo on a reference it moves itself, at most at the speed limit.
#[derive(Debug, Clone, Copy)]
pub struct JointServo<const N: usize> {
    gains: ServoGains,
    reference: SVector<f64, N>,
    reference_rate: SVector<f64, N>,
}

impl<const N: usize> JointServo<N> {
    pub fn new(gains: ServoGains) -> Result<Self> {
        Ok(Self { gains: gains.validated()?, reference: SVector::zeros(), reference_rate: SVector::zeros() })
    }

    pub fn gains(&self) -> &ServoGains {
        &self.gains
    }

    /// Puts the reference at `q` at rest.
    pub fn reset(&mut self, q: &SVector<f64, N>) {
        self.reference = *q;
        self.reference_rate = SVector::zeros();
    }

    pub fn reference(&self) -> &SVector<f64, N> {
        &self.reference
    }

    /// Moves the reference at `rate`, scaled down as a whole (keeping its direction) so
    /// that no joint exceeds `speed` (itself capped by the speed limit), for `dt` seconds.
    pub fn advance_by_rate(&mut self, rate: &SVector<f64, N>, speed: f64, dt: f64) {
        let speed = speed.min(self.gains.speed_limit);
        let peak = rate.amax();
        let scale = if peak > speed { speed / peak } else { 1.0 };
        self.reference_rate = rate * scale;
        self.reference += self.reference_rate * dt;
    }

    /// Moves the reference toward `target` on a trapezoidal profile: each joint at most
    /// at `speed` (itself capped by the speed limit) and the acceleration limit, braking
    /// so as to stop on the target rather than hit it at full speed.
    pub fn advance_toward(&mut self, target: &SVector<f64, N>, speed: f64, dt: f64) {
        let speed = speed.min(self.gains.speed_limit);
        let accel = self.gains.accel_limit;
        for i in 0..N {
            let error = target[i] - self.reference[i];
            let braking = (2.0 * accel * error.abs()).sqrt();
            let desired = error.signum() * speed.min(braking);
            let dv = (desired - self.reference_rate[i]).clamp(-accel * dt, accel * dt);
            let mut rate = self.reference_rate[i] + dv;
            // Do not step past the target.
            if (error > 0.0 && rate * dt > error) || (error < 0.0 && rate * dt < error) {
                rate = error / dt;
            }
            self.reference[i] += rate * dt;
            self.reference_rate[i] = rate;
            if error.abs() < 1e-12 {
                self.reference[i] = target[i];
                self.reference_rate[i] = 0.0;
            }
        }
    }

    /// Moves the reference toward `target` as a first-order lag of time constant `tau`
    /// (s): fast while far, slowing on the way in; each joint capped by the speed limit.
    pub fn advance_lag(&mut self, target: &SVector<f64, N>, tau: f64, dt: f64) {
        let limit = self.gains.speed_limit;
        for i in 0..N {
            let rate = ((target[i] - self.reference[i]) / tau.max(dt)).clamp(-limit, limit);
            self.reference[i] += rate * dt;
            self.reference_rate[i] = rate;
        }
    }

    /// How long [`Self::advance_toward`] takes from the current reference, at rest, to
    /// `target` at `speed`: the slowest joint's trapezoidal (or triangular) profile.
    pub fn travel_time(&self, target: &SVector<f64, N>, speed: f64) -> f64 {
        let v = speed.min(self.gains.speed_limit);
        let a = self.gains.accel_limit;
        let mut worst: f64 = 0.0;
        for i in 0..N {
            let d = (target[i] - self.reference[i]).abs();
            let t = if d >= v * v / a { d / v + v / a } else { 2.0 * (d / a).sqrt() };
            worst = worst.max(t);
        }
        worst
    }

    /// Holds the reference where it is.
    pub fn hold(&mut self) {
        self.reference_rate = SVector::zeros();
    }

    /// Torque from the measured position and velocity, saturated per joint.
    pub fn torque(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        let raw = (self.reference - q) * self.gains.kp + (self.reference_rate - qd) * self.gains.kd;
        raw.map(|t| t.clamp(-self.gains.torque_limit, self.gains.torque_limit))
    }
}
