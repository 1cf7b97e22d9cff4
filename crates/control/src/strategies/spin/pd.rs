//! Eq. 9's joint PD with its encoder-rate filter and the torque limit, shared by the
//! spin and the gaiting controllers.

use nalgebra::Vector4;

use super::config::PdGains;
use crate::error::{ControlError, Result, in_range};

/// Joint PD on filtered encoder rates, saturating at the motors' limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointPd {
    gains: PdGains,
    q_prev: Option<(f64, Vector4<f64>)>,
    rate: Vector4<f64>,
}

impl JointPd {
    pub fn new(gains: PdGains) -> Result<Self> {
        for i in 0..4 {
            in_range("gains.kp", gains.kp[i], 0.0, 1e4, "finite, in [0, 1e4] N m/rad")?;
            in_range("gains.kd", gains.kd[i], 0.0, 1e3, "finite, in [0, 1e3] N m s/rad")?;
        }
        in_range("gains.torque_limit", gains.torque_limit, 1e-6, 1e3, "in (0, 1e3] N m")?;
        in_range("gains.velocity_cutoff_hz", gains.velocity_cutoff_hz, 1e-3, 1e5, "in (0, 1e5] Hz")?;
        Ok(Self { gains, q_prev: None, rate: Vector4::zeros() })
    }

    #[inline]
    pub fn gains(&self) -> &PdGains {
        &self.gains
    }

    pub fn reset(&mut self, t: f64, q: &Vector4<f64>) {
        self.q_prev = Some((t, *q));
        self.rate = Vector4::zeros();
    }

    /// Updates the joint-rate estimate from the encoders `q` at `t` (s).
    pub fn observe(&mut self, t: f64, q: &Vector4<f64>) {
        if let Some((t0, q0)) = self.q_prev.filter(|(t0, _)| t > *t0) {
            let dt = t - t0;
            let alpha = 1.0 - (-core::f64::consts::TAU * self.gains.velocity_cutoff_hz * dt).exp();
            self.rate += alpha * ((q - q0) / dt - self.rate);
        }
        self.q_prev = Some((t, *q));
    }

    /// The filtered joint rates (rad/s).
    #[inline]
    pub fn rate(&self) -> &Vector4<f64> {
        &self.rate
    }

    /// `feedforward + K_P (theta_d - q) + K_D (theta_d' - q')`, each joint clamped to the
    /// torque limit; a non-finite result is an error naming the joint.
    pub fn torque(
        &self,
        q: &Vector4<f64>,
        theta_d: &Vector4<f64>,
        rate_d: &Vector4<f64>,
        feedforward: &Vector4<f64>,
    ) -> Result<(Vector4<f64>, [bool; 4])> {
        let mut tau = Vector4::zeros();
        let mut saturated = [false; 4];
        let limit = self.gains.torque_limit;
        for i in 0..4 {
            let raw =
                feedforward[i] + self.gains.kp[i] * (theta_d[i] - q[i]) + self.gains.kd[i] * (rate_d[i] - self.rate[i]);
            if !raw.is_finite() {
                return Err(ControlError::NonFiniteCommand { name: "torque", index: i, value: raw });
            }
            saturated[i] = raw.abs() > limit;
            tau[i] = raw.clamp(-limit, limit);
        }
        Ok((tau, saturated))
    }
}
