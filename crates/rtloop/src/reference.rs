//! The minimal wall-clock loop that the jitter benchmark runs beside the scheduler: sleep
//! to each absolute deadline with `clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)`, read
//! the clock, record how late it woke. Like the scheduler, it drops the deadlines that
//! passed while it was late instead of waking for each in a burst, so both count the same
//! wake-ups. Nothing else, so the difference is the scheduler's.

use crate::error::{Result, RtloopError, positive_ns};
use crate::realtime::{RealtimeGuard, RealtimeRequest, RealtimeStatus};
use crate::wall_clock::{monotonic_ns, sleep_until_monotonic};

/// Runs for `latencies_ns.len()` periods of `period_ns` from now, writing the lateness
/// (clock reading minus deadline, ns) of each wake-up into `latencies_ns`, with `realtime`
/// applied meanwhile. Returns how many wake-ups there were (fewer than periods when
/// deadlines were missed and dropped) and what became of the real-time settings.
pub fn reference_loop(
    period_ns: u64,
    latencies_ns: &mut [u64],
    realtime: &RealtimeRequest,
) -> Result<(usize, RealtimeStatus)> {
    positive_ns("period_ns", period_ns)?;
    let (guard, status) = RealtimeGuard::apply(realtime);
    let start = monotonic_ns();
    let periods = latencies_ns.len() as u64;
    let (mut k, mut wakeups) = (0u64, 0usize);
    while k < periods {
        let deadline = start + k * period_ns;
        sleep_until_monotonic(deadline)?;
        let now = monotonic_ns();
        latencies_ns[wakeups] = now - deadline;
        wakeups += 1;
        // The next deadline still ahead (those passed meanwhile are dropped).
        k = k.max((now - start) / period_ns) + 1;
    }
    drop(guard);
    Ok((wakeups, status))
}

/// The most wakeups one reference run records, 2^27 (1 GiB of latencies, days of 1 ms
/// periods): more is refused instead of aborting the process on allocation.
pub const MAX_REFERENCE_WAKEUPS: usize = 1 << 27;

/// A zeroed latency buffer for `count` wakeups of [`reference_loop`].
pub fn latency_buffer(count: usize) -> Result<Vec<u64>> {
    if count > MAX_REFERENCE_WAKEUPS {
        return Err(RtloopError::InvalidValue {
            name: "count",
            value: count as u64,
            requirement: "at most 2^27 wakeups (MAX_REFERENCE_WAKEUPS)",
        });
    }
    Ok(vec![0; count])
}

#[cfg(test)]
mod buffer_tests {
    use super::*;

    /// Regression (fuzzing): a count of 2^62 aborted with "capacity overflow".
    #[test]
    fn a_huge_count_is_an_error_not_an_abort() {
        for count in [usize::MAX, 1 << 62, MAX_REFERENCE_WAKEUPS + 1] {
            let e = latency_buffer(count).unwrap_err();
            assert!(matches!(e, RtloopError::InvalidValue { name: "count", .. }), "{e}");
        }
        assert_eq!(latency_buffer(3).unwrap(), vec![0, 0, 0]);
    }
}
