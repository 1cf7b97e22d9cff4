//! Exact task rates in integer nanoseconds.
//!
//! A period is kept as the exact fraction `num / den` ns, so that rates that do not divide
//! a second into whole nanoseconds (700 Hz: 1 428 571.43 ns, 30 Hz) still have exact
//! release instants: release `k` of a task with offset `o` is at
//! `o + floor(k * num / den)` ns. Over one second a 700 Hz task is released exactly 700
//! times, and its releases never drift from the ideal ones by a nanosecond or more.

use crate::error::{Result, RtloopError};

/// Nanoseconds per second.
pub const NS_PER_S: u64 = 1_000_000_000;
const MICRO_HZ_PER_HZ: u64 = 1_000_000;

/// The period of a task as the exact fraction `num / den` nanoseconds (reduced, `num >= den`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rate {
    num: u64,
    den: u64,
}

const fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rate {
    /// The rate given as exactly one of a frequency `hz` (see [`from_hz_f64`](Self::from_hz_f64))
    /// and a period `period_ns` (see [`from_period_ns`](Self::from_period_ns)).
    pub fn from_hz_or_period(hz: Option<f64>, period_ns: Option<u64>) -> Result<Self> {
        match (hz, period_ns) {
            (Some(hz), None) => Self::from_hz_f64(hz),
            (None, Some(ns)) => Self::from_period_ns(ns),
            _ => Err(RtloopError::RateNotGiven { both: hz.is_some() }),
        }
    }

    /// A task every `period_ns` nanoseconds (at least 1).
    pub fn from_period_ns(period_ns: u64) -> Result<Self> {
        if period_ns == 0 {
            return Err(RtloopError::InvalidValue { name: "period_ns", value: period_ns, requirement: ">= 1" });
        }
        Ok(Self { num: period_ns, den: 1 })
    }

    /// A task at `hz` whole hertz (1 ..= 1e9).
    pub fn from_hz(hz: u64) -> Result<Self> {
        if hz == 0 || hz > NS_PER_S {
            return Err(RtloopError::InvalidValue { name: "rate_hz", value: hz, requirement: "in [1, 1e9] Hz" });
        }
        Ok(Self::reduced(NS_PER_S, hz))
    }

    /// A task at `micro_hz` micro-hertz (12.5 Hz is 12 500 000 uHz); at most 1 GHz.
    pub fn from_micro_hz(micro_hz: u64) -> Result<Self> {
        if micro_hz == 0 || micro_hz > NS_PER_S * MICRO_HZ_PER_HZ {
            return Err(RtloopError::InvalidValue {
                name: "rate_uhz",
                value: micro_hz,
                requirement: "in [1, 1e15] uHz",
            });
        }
        Ok(Self::reduced(NS_PER_S * MICRO_HZ_PER_HZ, micro_hz))
    }

    /// A task at `hz` hertz, which must be a whole number of micro-hertz (12.5, 700, 30,
    /// 0.5); other rates must be given as a period in nanoseconds instead.
    pub fn from_hz_f64(hz: f64) -> Result<Self> {
        if !hz.is_finite() || hz <= 0.0 || hz > NS_PER_S as f64 {
            return Err(RtloopError::InvalidFloat {
                name: "rate_hz",
                value: hz,
                requirement: "finite and in (0, 1e9] Hz",
            });
        }
        let micro = (hz * MICRO_HZ_PER_HZ as f64).round();
        if micro < 1.0 || (micro / MICRO_HZ_PER_HZ as f64 - hz).abs() > hz * 1e-12 {
            return Err(RtloopError::InvalidFloat {
                name: "rate_hz",
                value: hz,
                requirement: "a whole number of micro-hertz (give period_ns instead)",
            });
        }
        Self::from_micro_hz(micro as u64)
    }

    fn reduced(num: u64, den: u64) -> Self {
        let g = gcd(num, den);
        Self { num: num / g, den: den / g }
    }

    /// The period as the exact fraction (numerator, denominator) of nanoseconds.
    pub fn period_fraction_ns(&self) -> (u64, u64) {
        (self.num, self.den)
    }

    /// The period in nanoseconds, rounded to the nearest (for display and first runs).
    pub fn nominal_period_ns(&self) -> u64 {
        ((self.num as u128 * 2 + self.den as u128) / (self.den as u128 * 2)) as u64
    }

    /// The rate in hertz (rounded to f64).
    pub fn hz(&self) -> f64 {
        NS_PER_S as f64 * self.den as f64 / self.num as f64
    }

    /// Time of release `k` after the task's offset: `floor(k * num / den)` ns, saturating.
    #[inline]
    pub fn release_ns(&self, k: u64) -> u64 {
        let t = k as u128 * self.num as u128 / self.den as u128;
        u64::try_from(t).unwrap_or(u64::MAX)
    }

    /// The smallest `k` whose release (after the offset) is at or after `t_ns`.
    #[inline]
    pub fn first_release_at_or_after(&self, t_ns: u64) -> u64 {
        // floor(k num / den) >= t  <=>  k num >= t den  <=>  k >= ceil(t den / num)
        let k = (t_ns as u128 * self.den as u128).div_ceil(self.num as u128);
        u64::try_from(k).unwrap_or(u64::MAX)
    }

    /// The largest `k` whose release (after the offset) is at or before `t_ns`.
    #[inline]
    pub fn last_release_at_or_before(&self, t_ns: u64) -> u64 {
        // floor(k num / den) <= t  <=>  k num < (t + 1) den
        let k = ((t_ns as u128 + 1) * self.den as u128 - 1) / self.num as u128;
        u64::try_from(k).unwrap_or(u64::MAX)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seven_hundred_hertz_is_exact_over_a_second() {
        let r = Rate::from_hz(700).unwrap();
        assert_eq!(r.period_fraction_ns(), (10_000_000, 7));
        assert_eq!(r.release_ns(700), NS_PER_S);
        assert_eq!(r.release_ns(1), 1_428_571);
        assert_eq!(r.release_ns(2), 2_857_142);
        assert_eq!(r.first_release_at_or_after(NS_PER_S), 700);
        assert_eq!(r.last_release_at_or_before(NS_PER_S - 1), 699);
    }

    #[test]
    fn fractional_rates_in_micro_hertz() {
        assert_eq!(Rate::from_hz_f64(12.5).unwrap(), Rate::from_period_ns(80_000_000).unwrap());
        assert_eq!(Rate::from_hz_f64(30.0).unwrap(), Rate::from_hz(30).unwrap());
        assert_eq!(Rate::from_hz_f64(0.5).unwrap(), Rate::from_period_ns(2 * NS_PER_S).unwrap());
        assert!(matches!(Rate::from_hz_f64(1.0 / 3.0), Err(RtloopError::InvalidFloat { name: "rate_hz", .. })));
        assert!(Rate::from_hz_f64(f64::NAN).is_err());
        assert!(Rate::from_hz_f64(-1.0).is_err());
        assert!(Rate::from_period_ns(0).is_err());
        assert!(Rate::from_hz(0).is_err());
    }

    #[test]
    fn release_search_agrees_with_release_times() {
        for rate in [Rate::from_hz(700).unwrap(), Rate::from_hz(30).unwrap(), Rate::from_hz(1000).unwrap()] {
            for t in (0..50_000_000u64).step_by(99_991) {
                let k = rate.first_release_at_or_after(t);
                assert!(rate.release_ns(k) >= t);
                assert!(k == 0 || rate.release_ns(k - 1) < t);
                let j = rate.last_release_at_or_before(t);
                assert!(rate.release_ns(j) <= t);
                assert!(rate.release_ns(j + 1) > t);
            }
        }
    }
}
