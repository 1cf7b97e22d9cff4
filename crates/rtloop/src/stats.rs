//! Statistics of each task: counts, and distributions of compute time and wake-up latency
//! kept in preallocated HDR histograms (3 significant digits), so recording never allocates.

use hdrhistogram::Histogram;

/// The largest value a distribution resolves (10 s); larger ones are counted at it, and
/// counted as saturated.
pub const MAX_TRACKED_NS: u64 = 10_000_000_000;
const SIGNIFICANT_DIGITS: u8 = 3;

/// A distribution of durations in ns: exact count, min, max and sum; quantiles to within
/// 0.1 % (the histogram's resolution).
#[derive(Debug, Clone)]
pub struct Distribution {
    histogram: Histogram<u64>,
    min: u64,
    max: u64,
    sum: u128,
    saturated: u64,
}

impl Default for Distribution {
    fn default() -> Self {
        Self::new()
    }
}

impl Distribution {
    pub fn new() -> Self {
        Self {
            histogram: Histogram::new_with_bounds(1, MAX_TRACKED_NS, SIGNIFICANT_DIGITS)
                .expect("constant, valid histogram bounds"),
            min: u64::MAX,
            max: 0,
            sum: 0,
            saturated: 0,
        }
    }

    #[inline]
    pub fn record(&mut self, value_ns: u64) {
        if value_ns > MAX_TRACKED_NS {
            self.saturated += 1;
        }
        self.histogram.saturating_record(value_ns);
        self.min = self.min.min(value_ns);
        self.max = self.max.max(value_ns);
        self.sum += value_ns as u128;
    }

    pub fn count(&self) -> u64 {
        self.histogram.len()
    }

    /// The smallest value recorded (0 when empty).
    pub fn min(&self) -> u64 {
        if self.count() == 0 { 0 } else { self.min }
    }

    /// The largest value recorded, exactly.
    pub fn max(&self) -> u64 {
        self.max
    }

    pub fn mean(&self) -> f64 {
        if self.count() == 0 { 0.0 } else { self.sum as f64 / self.count() as f64 }
    }

    /// How many values exceeded [`MAX_TRACKED_NS`].
    pub fn saturated(&self) -> u64 {
        self.saturated
    }

    /// The value at quantile `q` in [0, 1] (the highest value of its histogram bucket,
    /// never above the exact max); 0 when empty.
    pub fn quantile(&self, q: f64) -> u64 {
        if self.count() == 0 {
            return 0;
        }
        self.histogram.value_at_quantile(q.clamp(0.0, 1.0)).min(self.max)
    }

    /// The non-empty histogram buckets as (lowest value, highest value, count), ascending.
    pub fn buckets(&self) -> impl Iterator<Item = (u64, u64, u64)> + '_ {
        self.histogram.iter_recorded().map(|v| {
            let hi = v.value_iterated_to();
            (self.histogram.lowest_equivalent(hi), hi, v.count_at_value())
        })
    }
}

/// Everything counted for one task.
#[derive(Debug, Clone, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TaskStats {
    /// Runs executed.
    pub runs: u64,
    /// Releases not run because the previous run overran under `SkipNext`.
    pub skipped: u64,
    /// Releases that passed while the task could not start (dropped, not run late).
    pub missed_releases: u64,
    /// Runs whose compute time exceeded the budget.
    pub overruns: u64,
    /// Runs that started at or after their next release: the period itself was missed.
    pub late_wakeups: u64,
    /// Runs whose output was dropped and the last command held.
    pub held: u64,
    /// Faults this task caused (0 or 1: a fault stops the loop).
    pub faults: u64,
    /// Overruns in a row now, and the longest such streak.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub consecutive_overruns: u32,
    pub max_consecutive_overruns: u32,
    /// Compute time of each run: virtual on a simulated clock, measured on the wall clock.
    #[cfg_attr(feature = "serde", serde(rename = "compute_ns"))]
    pub compute: Distribution,
    /// Start of each run minus its release instant.
    #[cfg_attr(feature = "serde", serde(rename = "latency_ns"))]
    pub latency: Distribution,
    /// Host time each run took (measured even on a simulated clock, when asked for;
    /// informational, not part of the deterministic trace).
    #[cfg_attr(feature = "serde", serde(rename = "host_compute_ns"))]
    pub host_compute: Distribution,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_sorted_values_within_resolution() {
        let mut d = Distribution::new();
        let mut values: Vec<u64> = (0..10_000u64).map(|i| (i * 7919) % 100_003 + 1000).collect();
        for &v in &values {
            d.record(v);
        }
        values.sort_unstable();
        for q in [0.5, 0.99, 0.999] {
            let exact = values[((q * values.len() as f64).ceil() as usize).max(1) - 1];
            let got = d.quantile(q);
            assert!(got >= exact && (got - exact) as f64 <= exact as f64 * 1e-3, "q {q}: {got} vs {exact}");
        }
        assert_eq!(d.max(), *values.last().unwrap());
        assert_eq!(d.min(), values[0]);
        assert_eq!(d.count(), 10_000);
        let total: u64 = d.buckets().map(|(_, _, n)| n).sum();
        assert_eq!(total, 10_000);
        assert!(d.buckets().all(|(lo, hi, _)| lo <= hi));
    }

    #[test]
    fn saturation_is_counted() {
        let mut d = Distribution::new();
        d.record(MAX_TRACKED_NS * 3);
        assert_eq!(d.saturated(), 1);
        assert_eq!(d.max(), MAX_TRACKED_NS * 3);
    }
}
