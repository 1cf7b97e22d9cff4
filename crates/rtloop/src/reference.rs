//! The minimal wall-clock loop that the jitter benchmark runs beside the scheduler: sleep
//! to each absolute deadline with `clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)`, read
//! the clock, record how late it woke. Like the scheduler, it drops the deadlines that
//! passed while it was late instead of waking for each in a burst, so both count the same
//! wake-ups. Nothing else, so the difference is the scheduler's.

use crate::error::{Result, positive_ns};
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
