//! The learned spin profile as the controller holds it: a fixed-size table of the GMR
//! means `theta_d(t)` (4 joint angles) and `F_d(t)` (2 tangential fingertip forces) on a
//! uniform time grid, with `theta_d'(t)` precomputed, read by linear interpolation. It
//! is filled once when the controller is built; a tick only reads it.

use nalgebra::Vector4;

use super::error::{Result, SpinError};

/// Most samples a profile may hold (at 5 ms a sample, 10 s of motion).
pub const MAX_PROFILE_SAMPLES: usize = 2048;

/// The learned profile as plain data (what Python hands over): the sample period `dt`
/// (s), one row of 4 joint angles (rad) and one of 2 tangential forces (N) per sample,
/// and the times (s, from the profile's start) where its phases begin.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
pub struct ProfileData {
    pub dt: f64,
    pub theta: Vec<[f64; 4]>,
    pub force: Vec<[f64; 2]>,
    /// End of the grasp (the tips touch the disk), start of the fling, start of the release.
    pub t_contact: f64,
    pub t_spin: f64,
    pub t_release: f64,
}

/// One interpolated sample of the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileSample {
    pub theta: Vector4<f64>,
    pub theta_rate: Vector4<f64>,
    pub force: [f64; 2],
}

/// The table: `len` samples every `dt` seconds.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileTable {
    dt: f64,
    len: usize,
    theta: Box<[[f64; 4]; MAX_PROFILE_SAMPLES]>,
    rate: Box<[[f64; 4]; MAX_PROFILE_SAMPLES]>,
    force: Box<[[f64; 2]; MAX_PROFILE_SAMPLES]>,
    t_contact: f64,
    t_spin: f64,
    t_release: f64,
}

impl ProfileTable {
    pub fn new(data: &ProfileData) -> Result<Self> {
        let len = data.theta.len();
        if data.force.len() != len {
            return Err(SpinError::ProfileWidths { theta: len, force: data.force.len() });
        }
        if !(2..=MAX_PROFILE_SAMPLES).contains(&len) {
            return Err(SpinError::ProfileLength { got: len, min: 2, max: MAX_PROFILE_SAMPLES });
        }
        if !(data.dt.is_finite() && data.dt > 0.0) {
            return Err(SpinError::ProfileNonFinite { column: "dt", index: 0, value: data.dt });
        }
        let mut theta = Box::new([[0.0; 4]; MAX_PROFILE_SAMPLES]);
        let mut force = Box::new([[0.0; 2]; MAX_PROFILE_SAMPLES]);
        for (i, (t, f)) in data.theta.iter().zip(&data.force).enumerate() {
            if let Some(&v) = t.iter().find(|v| !v.is_finite()) {
                return Err(SpinError::ProfileNonFinite { column: "theta", index: i, value: v });
            }
            if let Some(&v) = f.iter().find(|v| !v.is_finite()) {
                return Err(SpinError::ProfileNonFinite { column: "force", index: i, value: v });
            }
            theta[i] = *t;
            force[i] = *f;
        }
        // Central differences inside, one-sided at the ends.
        let mut rate = Box::new([[0.0; 4]; MAX_PROFILE_SAMPLES]);
        for i in 0..len {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(len - 1));
            for j in 0..4 {
                rate[i][j] = (theta[b][j] - theta[a][j]) / ((b - a) as f64 * data.dt);
            }
        }
        let end = (len - 1) as f64 * data.dt;
        let mut previous = 0.0;
        for (name, value) in [("t_contact", data.t_contact), ("t_spin", data.t_spin), ("t_release", data.t_release)] {
            if !(value.is_finite() && value >= previous && value <= end) {
                return Err(SpinError::PhaseTimes { name, value, end });
            }
            previous = value;
        }
        Ok(Self {
            dt: data.dt,
            len,
            theta,
            rate,
            force,
            t_contact: data.t_contact,
            t_spin: data.t_spin,
            t_release: data.t_release,
        })
    }

    /// The profile's duration (s).
    #[inline]
    pub fn duration(&self) -> f64 {
        (self.len - 1) as f64 * self.dt
    }
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// (t_contact, t_spin, t_release) (s).
    #[inline]
    pub fn phase_times(&self) -> (f64, f64, f64) {
        (self.t_contact, self.t_spin, self.t_release)
    }

    /// The profile at `t` (s from its start), held at its ends.
    pub fn at(&self, t: f64) -> ProfileSample {
        let x = (t / self.dt).clamp(0.0, (self.len - 1) as f64);
        let i = (x.floor() as usize).min(self.len - 2);
        let w = x - i as f64;
        let lerp = |a: f64, b: f64| a + w * (b - a);
        let mut s = ProfileSample { theta: Vector4::zeros(), theta_rate: Vector4::zeros(), force: [0.0; 2] };
        for j in 0..4 {
            s.theta[j] = lerp(self.theta[i][j], self.theta[i + 1][j]);
            s.theta_rate[j] = lerp(self.rate[i][j], self.rate[i + 1][j]);
        }
        for j in 0..2 {
            s.force[j] = lerp(self.force[i][j], self.force[i + 1][j]);
        }
        s
    }
}
