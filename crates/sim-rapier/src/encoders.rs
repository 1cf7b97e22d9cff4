//! Joint encoders as the Python layer models them (`regrasp.sensors.encoders`, noise at
//! the counts): each angle rounded to a whole count of `2 pi / counts_per_rev`, plus a
//! rounded Gaussian count jitter of `noise_counts` (none by default), sampled when read.

use nalgebra::Vector4;

use crate::error::{Result, SimError, non_negative};
use crate::normal_deviates::NormalDeviates;

/// Four quantising encoders.
#[derive(Debug, Clone)]
pub struct Encoders {
    resolution: f64,
    noise_counts: f64,
    noise: NormalDeviates,
}

impl Encoders {
    /// `counts_per_rev` counts a turn (65 536 by default in the experiment), jitter of
    /// `noise_counts` counts (standard deviation), drawn from `seed`.
    pub fn new(counts_per_rev: u32, noise_counts: f64, seed: u64) -> Result<Self> {
        if counts_per_rev == 0 {
            return Err(SimError::InvalidParameter { name: "counts_per_rev", value: 0.0, requirement: "> 0" });
        }
        non_negative("noise_counts", noise_counts)?;
        Ok(Self {
            resolution: core::f64::consts::TAU / counts_per_rev as f64,
            noise_counts,
            noise: NormalDeviates::new(seed),
        })
    }

    /// The reading of the true angles `q` (rad).
    pub fn read(&mut self, q: &Vector4<f64>) -> Vector4<f64> {
        let mut counts = q.map(|v| (v / self.resolution).round());
        if self.noise_counts > 0.0 {
            for c in counts.iter_mut() {
                *c += (self.noise_counts * self.noise.standard_normal()).round();
            }
        }
        counts * self.resolution
    }
}
