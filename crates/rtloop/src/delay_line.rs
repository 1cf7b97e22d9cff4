//! A delay line: a measurement sampled at `t` becomes visible at `t + latency`, with an
//! optional stale-data watchdog. Storage is preallocated; pushing and reading never allocate.

use nalgebra::SVector;

use crate::error::{Result, RtloopError};

/// A ring of timestamped samples of `width` values, visible after `latency_ns`.
///
/// The watchdog (`limit_ns`) measures freshness as the age `t_now - t_sample` of the
/// newest visible sample (or, before any sample is visible, the time since `start_ns`);
/// when the age exceeds the limit, [`DelayLine::check`] and [`DelayLine::latest`] return
/// [`RtloopError::StaleData`]. The limit must exceed the latency (every visible sample is
/// at least `latency_ns` old).
#[derive(Debug, Clone)]
pub struct DelayLine {
    latency_ns: u64,
    width: usize,
    capacity: usize,
    limit_ns: Option<u64>,
    start_ns: u64,
    times: Vec<u64>,
    values: Vec<f64>,
    /// Index of the oldest sample and number of samples stored.
    head: usize,
    len: usize,
}

/// One sample: its time and its values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<'a> {
    pub t_sample_ns: u64,
    pub values: &'a [f64],
}

/// The most values (`width * capacity`) a delay line holds, 2^24 (128 MiB): far above
/// any sensor's need; more is refused instead of aborting the process on allocation.
pub const MAX_DELAY_LINE_VALUES: usize = 1 << 24;

impl DelayLine {
    /// A delay line of samples of `width` values, holding up to `capacity` of them.
    pub fn new(latency_ns: u64, width: usize, capacity: usize) -> Result<Self> {
        crate::error::positive_ns("width", width as u64)?;
        crate::error::positive_ns("capacity", capacity as u64)?;
        if width.checked_mul(capacity).is_none_or(|values| values > MAX_DELAY_LINE_VALUES) {
            return Err(RtloopError::InvalidValue {
                name: "width * capacity",
                value: (width as u64).saturating_mul(capacity as u64),
                requirement: "at most 2^24 values (MAX_DELAY_LINE_VALUES)",
            });
        }
        Ok(Self {
            latency_ns,
            width,
            capacity,
            limit_ns: None,
            start_ns: 0,
            times: vec![0; capacity],
            values: vec![0.0; capacity * width],
            head: 0,
            len: 0,
        })
    }

    /// Arms the stale-data watchdog: stale when nothing fresher than `limit_ns` is visible;
    /// before the first visible sample, the age counts from `start_ns`.
    pub fn with_watchdog(mut self, limit_ns: u64, start_ns: u64) -> Result<Self> {
        if limit_ns <= self.latency_ns {
            return Err(RtloopError::InvalidValue {
                name: "limit_ns",
                value: limit_ns,
                requirement: "greater than latency_ns (every visible sample is that old)",
            });
        }
        self.limit_ns = Some(limit_ns);
        self.start_ns = start_ns;
        Ok(self)
    }

    pub fn latency_ns(&self) -> u64 {
        self.latency_ns
    }
    pub fn width(&self) -> usize {
        self.width
    }
    pub fn capacity(&self) -> usize {
        self.capacity
    }
    pub fn limit_ns(&self) -> Option<u64> {
        self.limit_ns
    }
    /// Samples stored (visible or still in flight).
    pub fn len(&self) -> usize {
        self.len
    }
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn slot(&self, i: usize) -> usize {
        (self.head + i) % self.capacity
    }

    /// Stores `values` sampled at `t_sample_ns` (non-decreasing from push to push).
    ///
    /// When full, the oldest sample is dropped, unless it would not yet be visible at
    /// `t_sample_ns`: then the line is too short for its latency and this is an error,
    /// not a silent loss.
    pub fn push(&mut self, t_sample_ns: u64, values: &[f64]) -> Result<()> {
        if values.len() != self.width {
            return Err(RtloopError::WidthMismatch { name: "values", expected: self.width, got: values.len() });
        }
        if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(RtloopError::NonFinite { name: "values", index, value });
        }
        if self.len > 0 {
            let previous = self.times[self.slot(self.len - 1)];
            if t_sample_ns < previous {
                return Err(RtloopError::NotMonotonic { name: "t_sample_ns", value: t_sample_ns, previous });
            }
        }
        if self.len == self.capacity {
            let oldest = self.times[self.head];
            if oldest.saturating_add(self.latency_ns) > t_sample_ns {
                return Err(RtloopError::DelayLineOverflow {
                    capacity: self.capacity,
                    latency_ns: self.latency_ns,
                    t_sample_ns,
                    evicted_ns: oldest,
                });
            }
            self.head = (self.head + 1) % self.capacity;
            self.len -= 1;
        }
        let s = self.slot(self.len);
        self.times[s] = t_sample_ns;
        self.values[s * self.width..(s + 1) * self.width].copy_from_slice(values);
        self.len += 1;
        Ok(())
    }

    /// The newest sample visible at `t_now_ns` (`t_sample + latency <= t_now`), or `None`;
    /// an error when the watchdog finds the data stale.
    pub fn latest(&self, t_now_ns: u64) -> Result<Option<Sample<'_>>> {
        let newest = self.newest_visible(t_now_ns);
        self.watch(t_now_ns, newest)?;
        Ok(newest
            .map(|s| Sample { t_sample_ns: self.times[s], values: &self.values[s * self.width..(s + 1) * self.width] }))
    }

    /// Like [`latest`](Self::latest), as a fixed-size vector; `N` must equal the width.
    pub fn latest_vector<const N: usize>(&self, t_now_ns: u64) -> Result<Option<(u64, SVector<f64, N>)>> {
        if N != self.width {
            return Err(RtloopError::WidthMismatch { name: "N", expected: self.width, got: N });
        }
        Ok(self.latest(t_now_ns)?.map(|s| (s.t_sample_ns, SVector::<f64, N>::from_column_slice(s.values))))
    }

    /// The stale-data watchdog alone: `Ok` when fresh enough (or unarmed).
    pub fn check(&self, t_now_ns: u64) -> Result<()> {
        self.watch(t_now_ns, self.newest_visible(t_now_ns))
    }

    fn newest_visible(&self, t_now_ns: u64) -> Option<usize> {
        (0..self.len).rev().map(|i| self.slot(i)).find(|&s| self.times[s].saturating_add(self.latency_ns) <= t_now_ns)
    }

    fn watch(&self, t_now_ns: u64, newest: Option<usize>) -> Result<()> {
        let Some(limit_ns) = self.limit_ns else {
            return Ok(());
        };
        let since = newest.map_or(self.start_ns, |s| self.times[s]);
        let age_ns = t_now_ns.saturating_sub(since);
        if age_ns > limit_ns {
            return Err(RtloopError::StaleData { t_now_ns, age_ns, limit_ns });
        }
        Ok(())
    }
}

/// `DelayLine(latency_ns=.., width=.., capacity=.., limit_ns=.., len=..)`.
impl core::fmt::Display for DelayLine {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "DelayLine(latency_ns={}, width={}, capacity={}, limit_ns={:?}, len={})",
            self.latency_ns(),
            self.width(),
            self.capacity(),
            self.limit_ns(),
            self.len()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_becomes_visible_after_its_latency() {
        let mut line = DelayLine::new(5, 2, 8).unwrap();
        line.push(10, &[1.0, 2.0]).unwrap();
        line.push(20, &[3.0, 4.0]).unwrap();
        assert_eq!(line.latest(14).unwrap(), None);
        assert_eq!(line.latest(15).unwrap().unwrap().t_sample_ns, 10);
        assert_eq!(line.latest(24).unwrap().unwrap().values, &[1.0, 2.0]);
        let (t, v) = line.latest_vector::<2>(25).unwrap().unwrap();
        assert_eq!((t, v[1]), (20, 4.0));
        assert!(line.latest_vector::<3>(25).is_err());
    }

    #[test]
    fn bad_samples_are_errors_naming_the_value() {
        let mut line = DelayLine::new(0, 3, 2).unwrap();
        let e = line.push(0, &[0.0, f64::NAN, 0.0]).unwrap_err();
        assert_eq!(e.to_string(), "values[1] must be finite, got NaN");
        assert!(matches!(line.push(0, &[0.0]), Err(RtloopError::WidthMismatch { expected: 3, got: 1, .. })));
        line.push(5, &[0.0; 3]).unwrap();
        assert!(matches!(line.push(4, &[0.0; 3]), Err(RtloopError::NotMonotonic { value: 4, previous: 5, .. })));
        assert!(DelayLine::new(0, 0, 2).is_err());
        assert!(DelayLine::new(10, 1, 2).unwrap().with_watchdog(10, 0).is_err());
    }

    #[test]
    fn a_line_too_short_for_its_latency_says_so() {
        let mut line = DelayLine::new(100, 1, 2).unwrap();
        line.push(0, &[0.0]).unwrap();
        line.push(10, &[1.0]).unwrap();
        let e = line.push(20, &[2.0]).unwrap_err();
        assert!(matches!(e, RtloopError::DelayLineOverflow { evicted_ns: 0, .. }), "{e}");
        // Once the oldest has been visible, it may go.
        line.push(100, &[2.0]).unwrap();
        assert_eq!(line.len(), 2);
        assert_eq!(line.latest(110).unwrap().unwrap().values, &[1.0]);
    }

    #[test]
    fn the_watchdog_fires_when_nothing_fresh_arrives() {
        let mut line = DelayLine::new(2, 1, 4).unwrap().with_watchdog(10, 0).unwrap();
        assert_eq!(line.check(10), Ok(()));
        assert_eq!(line.check(11), Err(RtloopError::StaleData { t_now_ns: 11, age_ns: 11, limit_ns: 10 }));
        line.push(8, &[1.0]).unwrap();
        assert!(line.check(11).is_ok()); // the sample of 8 is visible at 10, 3 ns old
        assert!(line.check(18).is_ok());
        assert!(matches!(line.latest(19), Err(RtloopError::StaleData { age_ns: 11, .. })));
    }

    /// Regression (fuzzing): a huge width or capacity aborted the process with
    /// "capacity overflow" instead of returning an error.
    #[test]
    fn a_huge_delay_line_is_an_error_not_an_abort() {
        for (width, capacity) in [(usize::MAX, 2), (2, usize::MAX), (1 << 13, 1 << 12)] {
            let e = DelayLine::new(0, width, capacity).unwrap_err();
            assert!(matches!(e, RtloopError::InvalidValue { name: "width * capacity", .. }), "{e}");
        }
        assert!(DelayLine::new(0, 1 << 12, 1 << 12).is_ok());
    }
}
