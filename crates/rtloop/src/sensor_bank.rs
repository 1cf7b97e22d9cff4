//! A bank of sampled sensor channels: the per-sample arithmetic of the Python sensor
//! models (`regrasp.sensors`: encoders and force sensors) in front of a [`DelayLine`], so
//! that a simulated sensor costs one call a sample.
//!
//! A sample of the true values `x` goes through, in this order (numpy's arithmetic, bit
//! for bit: IEEE division and products, rounding half to even):
//!
//! 1. saturation at `±range` (a NaN or infinite value, or noise, is refused by name);
//! 2. noise, given by the caller in counts (the Python models draw it from their numpy
//!    generator, so the random stream stays theirs): at the signal,
//!    `round(x / resolution + noise)`, or at the counts, `round(x / resolution) + round(noise)`;
//! 3. back to units: `counts * resolution`;
//! 4. the delay: the newest sample whose latency has passed is read; before the first
//!    one is visible, the first sample (a drive reports its last value and has no older).
//!
//! Storage is allocated once, at construction; sampling and reading never allocate.

use crate::delay_line::DelayLine;
use crate::error::{Result, RtloopError};

/// Where a bank's noise enters (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoiseAt {
    /// Rounded to whole counts and added to the rounded value: count jitter.
    Counts,
    /// Added to the signal (in counts) before it is rounded.
    Signal,
}

/// `width` channels of one resolution each, a saturation and a latency (module docs).
#[derive(Debug, Clone)]
pub struct SensorBank {
    resolution: Vec<f64>,
    range: f64,
    noise_at: NoiseAt,
    line: Option<DelayLine>,
    sample: Vec<f64>,
    first: Vec<f64>,
    has_first: bool,
}

impl SensorBank {
    /// Channels of `resolution` (one value per channel, each finite and > 0), saturating
    /// at `±range` (> 0; infinite for none), noise at `noise_at`, visible `latency_ns`
    /// after sampling through a delay line of `capacity` samples (unused without latency).
    pub fn new(resolution: &[f64], range: f64, noise_at: NoiseAt, latency_ns: u64, capacity: usize) -> Result<Self> {
        let width = resolution.len();
        // One resolution a channel: their number is the bank's width.
        crate::error::positive_ns("len(resolution)", width as u64)?;
        if let Some(&value) = resolution.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
            return Err(RtloopError::InvalidFloat { name: "resolution", value, requirement: "finite and > 0" });
        }
        if range.is_nan() || range <= 0.0 {
            return Err(RtloopError::InvalidFloat { name: "range", value: range, requirement: "> 0 (inf for none)" });
        }
        let line = if latency_ns > 0 { Some(DelayLine::new(latency_ns, width, capacity)?) } else { None };
        Ok(Self {
            resolution: resolution.to_vec(),
            range,
            noise_at,
            line,
            sample: vec![0.0; width],
            first: vec![0.0; width],
            has_first: false,
        })
    }

    pub fn width(&self) -> usize {
        self.resolution.len()
    }

    pub fn noise_at(&self) -> NoiseAt {
        self.noise_at
    }

    pub fn latency_ns(&self) -> u64 {
        self.line.as_ref().map_or(0, DelayLine::latency_ns)
    }

    fn check_width(&self, name: &'static str, values: &[f64]) -> Result<()> {
        if values.len() == self.width() {
            Ok(())
        } else {
            Err(RtloopError::WidthMismatch { name, expected: self.width(), got: values.len() })
        }
    }

    /// One sample of `truth` (steps 1-3 of the module docs), not delayed; `noise` is one
    /// deviate per channel in counts, or none.
    pub fn sample(&mut self, truth: &[f64], noise: Option<&[f64]>) -> Result<&[f64]> {
        self.check_width("truth", truth)?;
        finite("truth", truth)?;
        if let Some(noise) = noise {
            self.check_width("noise", noise)?;
            finite("noise", noise)?;
        }
        let range = self.range;
        for (i, out) in self.sample.iter_mut().enumerate() {
            // The bounds are checked at construction, so f64::clamp cannot panic.
            let x = truth[i].clamp(-range, range);
            let r = self.resolution[i];
            let counts = match (noise, self.noise_at) {
                (None, _) => (x / r).round_ties_even(),
                (Some(n), NoiseAt::Signal) => (x / r + n[i]).round_ties_even(),
                (Some(n), NoiseAt::Counts) => (x / r).round_ties_even() + n[i].round_ties_even(),
            };
            *out = counts * r;
        }
        Ok(&self.sample)
    }

    /// Samples `truth` at `t_ns` and returns the newest sample visible then (module docs).
    pub fn read(&mut self, t_ns: u64, truth: &[f64], noise: Option<&[f64]>) -> Result<&[f64]> {
        self.sample(truth, noise)?;
        let Some(line) = self.line.as_mut() else {
            return Ok(&self.sample);
        };
        line.push(t_ns, &self.sample)?;
        if !self.has_first {
            self.first.copy_from_slice(&self.sample);
            self.has_first = true;
        }
        Ok(match line.latest(t_ns)? {
            Some(seen) => seen.values,
            None => &self.first,
        })
    }
}

/// A NaN or infinite value is refused, naming it: a sensor of a broken state reads nothing.
fn finite(name: &'static str, values: &[f64]) -> Result<()> {
    match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(RtloopError::NonFinite { name, index, value }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantises_half_to_even_and_saturates() {
        let mut bank = SensorBank::new(&[0.5, 0.5, 1.0], 2.0, NoiseAt::Counts, 0, 1).unwrap();
        // 0.25 / 0.5 = 0.5 -> 0 (even); 0.75 / 0.5 = 1.5 -> 2; 5 saturates at 2.
        assert_eq!(bank.sample(&[0.25, 0.75, 5.0], None).unwrap(), &[0.0, 1.0, 2.0]);
        let err = bank.sample(&[0.0, f64::NAN, 0.0], None).unwrap_err();
        assert_eq!(err.to_string(), "truth[1] must be finite, got NaN");
        let err = bank.sample(&[0.0, 0.0, 0.0], Some(&[0.0, 0.0, f64::INFINITY])).unwrap_err();
        assert_eq!(err.to_string(), "noise[2] must be finite, got inf");
    }

    #[test]
    fn noise_enters_at_the_counts_or_at_the_signal() {
        let mut counts = SensorBank::new(&[1.0], f64::INFINITY, NoiseAt::Counts, 0, 1).unwrap();
        let mut signal = SensorBank::new(&[1.0], f64::INFINITY, NoiseAt::Signal, 0, 1).unwrap();
        // 0.4 + 0.4: rounded apart 0 + 0, rounded together 1.
        assert_eq!(counts.sample(&[0.4], Some(&[0.4])).unwrap(), &[0.0]);
        assert_eq!(signal.sample(&[0.4], Some(&[0.4])).unwrap(), &[1.0]);
    }

    #[test]
    fn a_sample_is_read_after_its_latency_and_the_first_before() {
        let mut bank = SensorBank::new(&[1.0], f64::INFINITY, NoiseAt::Counts, 2, 4).unwrap();
        assert_eq!(bank.read(0, &[1.0], None).unwrap(), &[1.0]);
        assert_eq!(bank.read(1, &[2.0], None).unwrap(), &[1.0]);
        assert_eq!(bank.read(2, &[3.0], None).unwrap(), &[1.0]);
        assert_eq!(bank.read(3, &[4.0], None).unwrap(), &[2.0]);
        assert_eq!(bank.latency_ns(), 2);
    }

    #[test]
    fn bad_construction_and_widths_are_refused_by_name() {
        let err = SensorBank::new(&[1.0, 0.0], 1.0, NoiseAt::Counts, 0, 1).unwrap_err();
        assert_eq!(err.to_string(), "resolution must be finite and > 0, got 0");
        let err = SensorBank::new(&[1.0], f64::NAN, NoiseAt::Counts, 0, 1).unwrap_err();
        assert_eq!(err.to_string(), "range must be > 0 (inf for none), got NaN");
        let err = SensorBank::new(&[], 1.0, NoiseAt::Counts, 0, 1).unwrap_err();
        assert_eq!(err.to_string(), "len(resolution) must be > 0, got 0");
        let mut bank = SensorBank::new(&[1.0, 1.0], 1.0, NoiseAt::Signal, 0, 1).unwrap();
        let err = bank.sample(&[1.0], None).unwrap_err();
        assert_eq!(err.to_string(), "truth must have 2 elements, got 1");
        let err = bank.sample(&[1.0, 1.0], Some(&[0.0])).unwrap_err();
        assert_eq!(err.to_string(), "noise must have 2 elements, got 1");
    }
}
