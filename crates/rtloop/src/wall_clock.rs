//! The wall clock: absolute deadlines on CLOCK_MONOTONIC, slept with
//! `clock_nanosleep(TIMER_ABSTIME)`, optionally busy-waiting the last microseconds, with the
//! real-time settings of `realtime` applied for the duration of each run.

use crate::Clock;
use crate::error::{Result, RtloopError};
use crate::realtime::{RealtimeGuard, RealtimeRequest, RealtimeStatus};

/// CLOCK_MONOTONIC in nanoseconds.
#[inline]
pub fn monotonic_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Sleeps until CLOCK_MONOTONIC reads `deadline_ns` (absolute), resuming after signals.
pub fn sleep_until_monotonic(deadline_ns: u64) -> Result<()> {
    let ts = libc::timespec {
        tv_sec: (deadline_ns / 1_000_000_000) as libc::time_t,
        tv_nsec: (deadline_ns % 1_000_000_000) as libc::c_long,
    };
    loop {
        // SAFETY: `ts` is a valid timespec; the remainder pointer may be null with TIMER_ABSTIME.
        let rc =
            unsafe { libc::clock_nanosleep(libc::CLOCK_MONOTONIC, libc::TIMER_ABSTIME, &ts, std::ptr::null_mut()) };
        match rc {
            0 => return Ok(()),
            libc::EINTR => continue,
            errno => {
                return Err(RtloopError::Clock { call: "clock_nanosleep", errno });
            }
        }
    }
}

/// Settings of the wall clock.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct WallConfig {
    /// Sleep until this long before each deadline, then busy-wait to it (0: sleep only).
    pub spin_ns: u64,
    /// Scheduling policy, affinity and memory locking to request for each run.
    pub realtime: RealtimeRequest,
    /// Fail `start` when a requested real-time setting is refused (otherwise the refusal
    /// is reported in [`WallClock::realtime_status`] and the run goes on).
    pub strict: bool,
}

/// Loop time on CLOCK_MONOTONIC: loop time `t` is the monotonic instant `origin + t`.
///
/// Each run re-bases the origin so that loop time resumes where the last run ended.
#[derive(Debug)]
pub struct WallClock {
    config: WallConfig,
    origin_ns: u64,
    guard: Option<RealtimeGuard>,
    status: RealtimeStatus,
}

impl WallClock {
    pub fn new(config: WallConfig) -> Self {
        Self { config, origin_ns: monotonic_ns(), guard: None, status: RealtimeStatus::default() }
    }

    pub fn config(&self) -> &WallConfig {
        &self.config
    }

    /// What became of the real-time settings requested at the last `start`.
    pub fn realtime_status(&self) -> &RealtimeStatus {
        &self.status
    }
}

impl Clock for WallClock {
    fn is_virtual(&self) -> bool {
        false
    }

    fn start(&mut self, loop_now_ns: u64) -> Result<()> {
        let (guard, status) = RealtimeGuard::apply(&self.config.realtime);
        self.status = status;
        if self.config.strict {
            if let Some(err) = self.status.first_refusal() {
                drop(guard);
                return Err(err);
            }
        }
        self.guard = Some(guard);
        self.origin_ns = monotonic_ns().saturating_sub(loop_now_ns);
        Ok(())
    }

    fn finish(&mut self) {
        self.guard = None; // restores the thread's previous settings
    }

    #[inline]
    fn now_ns(&mut self) -> u64 {
        monotonic_ns().saturating_sub(self.origin_ns)
    }

    fn wait_until(&mut self, t_ns: u64) -> Result<u64> {
        let deadline = self.origin_ns.saturating_add(t_ns);
        let spin = self.config.spin_ns;
        let sleep_to = deadline.saturating_sub(spin);
        if monotonic_ns() < sleep_to {
            sleep_until_monotonic(sleep_to)?;
        }
        if spin > 0 {
            while monotonic_ns() < deadline {
                std::hint::spin_loop();
            }
        }
        Ok(self.now_ns())
    }

    #[inline]
    fn charge(&mut self, _compute_ns: u64) {}
}
