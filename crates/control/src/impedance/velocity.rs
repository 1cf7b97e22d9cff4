//! Joint velocity from encoder positions: a backward difference over the measured
//! period, smoothed by a first-order low-pass (the drive's velocity estimate; the
//! controller has no tachometer).

use nalgebra::SVector;

use super::error::{Element, ImpedanceError, Result, each, finite, non_negative};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityEstimator<const N: usize> {
    time_constant: f64,
    last: Option<(f64, SVector<f64, N>)>,
    estimate: SVector<f64, N>,
}

impl<const N: usize> VelocityEstimator<N> {
    /// `time_constant` (s, `>= 0`) of the low-pass; 0 gives the raw difference.
    pub fn new(time_constant: f64) -> Result<Self> {
        non_negative("velocity_time_constant", Element(None), time_constant)?;
        Ok(Self { time_constant, last: None, estimate: SVector::zeros() })
    }

    /// Forget the history: the next sample starts from rest.
    pub fn reset(&mut self) {
        self.last = None;
        self.estimate = SVector::zeros();
    }

    /// The velocity estimate after the sample `q` taken at `t`. The first sample after
    /// a reset gives zero (the joints are assumed at rest).
    pub fn update(&mut self, t: f64, q: &SVector<f64, N>) -> Result<SVector<f64, N>> {
        finite("t", Element(None), t)?;
        each("encoder position", q, finite)?;
        if let Some((t0, q0)) = self.last {
            if t <= t0 {
                return Err(ImpedanceError::TimeNotIncreasing { t, previous: t0 });
            }
            let dt = t - t0;
            let raw = (q - q0) / dt;
            let blend = dt / (self.time_constant + dt);
            // Checked before it is kept: a refused sample leaves the estimator as it was.
            let estimate = self.estimate + (raw - self.estimate) * blend;
            each("joint velocity", &estimate, finite)?;
            self.estimate = estimate;
        }
        self.last = Some((t, *q));
        Ok(self.estimate)
    }

    #[inline]
    pub fn estimate(&self) -> &SVector<f64, N> {
        &self.estimate
    }

    #[inline]
    pub fn time_constant(&self) -> f64 {
        self.time_constant
    }
}
