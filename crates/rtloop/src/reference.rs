//! The minimal wall-clock loop that the jitter benchmark runs beside the scheduler: sleep
//! to each absolute deadline with `clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)`, read
//! the clock, record how late it woke. Nothing else, so the difference is the scheduler's.

use crate::error::{Result, positive_ns};
use crate::realtime::{RealtimeGuard, RealtimeRequest, RealtimeStatus};
use crate::wall_clock::{monotonic_ns, sleep_until_monotonic};

/// Wakes `latencies_ns.len()` times, every `period_ns` from now, writing each wake-up's
/// lateness (clock reading minus deadline, ns) into `latencies_ns`, with `realtime`
/// applied meanwhile.
pub fn reference_loop(period_ns: u64, latencies_ns: &mut [u64], realtime: &RealtimeRequest) -> Result<RealtimeStatus> {
    positive_ns("period_ns", period_ns)?;
    let (guard, status) = RealtimeGuard::apply(realtime);
    let start = monotonic_ns();
    for (k, latency) in latencies_ns.iter_mut().enumerate() {
        let deadline = start + k as u64 * period_ns;
        sleep_until_monotonic(deadline)?;
        *latency = monotonic_ns().saturating_sub(deadline);
    }
    drop(guard);
    Ok(status)
}
