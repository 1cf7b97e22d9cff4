//! The disk as the camera shows it: successive frames unwrapped into a rotation from the
//! first frame, the rate from the last two (the numerical differentiation of successive
//! vision data the paper suggests under eq. 10), and eq. 10's catch trigger.

use super::config::CatchTiming;
use super::measurements::DiskFrame;
use crate::error::{ControlError, Result};

/// Unwrapped rotation and rate of the disk from camera frames.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DiskTracker {
    last_raw: f64,
    /// (exposure time s, rotation rad) of the newest and the previous frame.
    newest: Option<(f64, f64)>,
    previous: Option<(f64, f64)>,
    last_t_ns: Option<i64>,
}

fn wrap(a: f64) -> f64 {
    let two_pi = core::f64::consts::TAU;
    a - two_pi * (a / two_pi).round()
}

impl DiskTracker {
    pub fn clear(&mut self) {
        *self = Self::default();
    }

    /// Takes the tick's frame; returns whether it is a new one. The first frame sets the
    /// zero of the rotation.
    pub fn observe(&mut self, frame: Option<&DiskFrame>) -> Result<bool> {
        let Some(f) = frame else { return Ok(false) };
        if self.last_t_ns == Some(f.t_ns) {
            return Ok(false);
        }
        if !f.angle.is_finite() {
            return Err(ControlError::NonFiniteMeasurement { name: "camera.angle", value: f.angle });
        }
        self.last_t_ns = Some(f.t_ns);
        let t = f.t_ns as f64 * 1e-9;
        // A frame turns less than half a turn from the last (at 12.5 Hz, under 39 rad/s).
        let rotation = match self.newest {
            Some((_, previous)) => previous + wrap(f.angle - self.last_raw),
            None => 0.0,
        };
        self.last_raw = f.angle;
        self.previous = self.newest;
        self.newest = Some((t, rotation));
        Ok(true)
    }

    /// The newest frame: (exposure time s, rotation since the first frame rad).
    #[inline]
    pub fn newest(&self) -> Option<(f64, f64)> {
        self.newest
    }

    /// The rate from the last two frames (rad/s).
    pub fn rate(&self) -> Option<f64> {
        match (self.previous, self.newest) {
            (Some((t0, a0)), Some((t1, a1))) if t1 > t0 => Some((a1 - a0) / (t1 - t0)),
            _ => None,
        }
    }

    /// Eq. 10: whether the catch must be commanded at `t` (s) to stop the disk at
    /// `target`, with closing time `t_a` and frame period `t_v`. `new_frame` says a frame
    /// arrived this tick (the [`CatchTiming::Frame`] rule decides only then).
    pub fn should_catch(&self, t: f64, target: f64, t_a: f64, t_v: f64, timing: CatchTiming, new_frame: bool) -> bool {
        let (Some((t_k, phi)), Some(omega)) = (self.newest, self.rate()) else { return false };
        match timing {
            CatchTiming::Frame => new_frame && phi >= target - omega * (t_v + t_a),
            CatchTiming::Extrapolated => phi + omega * (t - t_k) >= target - omega * t_a,
        }
    }
}
