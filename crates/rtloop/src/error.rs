//! The one error type of the rtloop crate.
//!
//! Every variant names the offending quantity and its value, so that the message is
//! useful on its own (and across the Python binding). No variant allocates, so a task
//! can hand one back from inside a tick.

/// Why a loop, clock, task or delay line could not do what was asked.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RtloopError {
    /// An integer parameter (nanoseconds, a count) is outside its allowed range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidValue { name: &'static str, value: u64, requirement: &'static str },
    /// A real-valued parameter (a rate in Hz) is NaN, infinite or outside its range.
    #[error("{name} must be {requirement}, got {value}")]
    InvalidFloat { name: &'static str, value: f64, requirement: &'static str },
    /// One element of a measurement is NaN or infinite.
    #[error("{name}[{index}] must be finite, got {value}")]
    NonFinite { name: &'static str, index: usize, value: f64 },
    /// A measurement has the wrong number of elements.
    #[error("{name} must have {expected} elements, got {got}")]
    WidthMismatch { name: &'static str, expected: usize, got: usize },
    /// More tasks than the loop was built for.
    #[error("{name}: the loop was built for at most {capacity}, all in use")]
    CapacityExceeded { name: &'static str, capacity: usize },
    /// A task's rate was given both as a frequency and as a period, or neither way.
    #[error("give exactly one of rate_hz and period_ns, got {}", if *both { "both" } else { "neither" })]
    RateNotGiven { both: bool },
    /// A task of that name was added already (names are unique).
    #[error("a task of that name exists already: task {index}; task names must be unique")]
    DuplicateTaskName { index: usize },
    /// `Loop::run` was handed a different number of tasks than were added.
    #[error("run was given {got} tasks, but {expected} were added to the loop")]
    TaskCountMismatch { expected: usize, got: usize },
    /// A timestamp went backwards.
    #[error("{name} must not decrease: got {value} ns after {previous} ns")]
    NotMonotonic { name: &'static str, value: u64, previous: u64 },
    /// A delay line would evict a sample before it ever became visible.
    #[error(
        "delay line overflow: capacity {capacity} cannot hold the samples in flight over a latency \
         of {latency_ns} ns (pushing t = {t_sample_ns} ns evicts the sample of t = {evicted_ns} ns, \
         visible only at {visible_ns} ns)",
        visible_ns = evicted_ns + latency_ns
    )]
    DelayLineOverflow { capacity: usize, latency_ns: u64, t_sample_ns: u64, evicted_ns: u64 },
    /// The stale-data watchdog of a channel fired.
    #[error(
        "stale data at t = {t_now_ns} ns: nothing fresh for {age_ns} ns, more than the limit of \
         {limit_ns} ns"
    )]
    StaleData { t_now_ns: u64, age_ns: u64, limit_ns: u64 },
    /// A virtual compute time was given to a task of a loop that runs on the wall clock.
    #[error(
        "task {task} has a virtual compute time, which only a simulated clock can honour \
         (virtual_compute_ns is for sim mode)"
    )]
    VirtualComputeOnWallClock { task: usize },
    /// The loop made a safe stop earlier and will not run again.
    #[error("the loop faulted (safe stop) at t = {t_ns} ns and does not run again; build a new one")]
    Faulted { t_ns: u64 },
    /// A task reported a fault of its own (its code is the task's business).
    #[error("task fault (code {code})")]
    TaskFailed { code: u32 },
    /// A system call of the clock failed.
    #[error("{call} failed: {}", std::io::Error::from_raw_os_error(*errno))]
    Clock { call: &'static str, errno: i32 },
    /// A real-time setting that was required (strict) was refused by the system.
    #[error("{what} was refused: {}", std::io::Error::from_raw_os_error(*errno))]
    RealtimeRefused { what: &'static str, errno: i32 },
}

/// Result alias of this crate.
pub type Result<T> = core::result::Result<T, RtloopError>;

/// `value` if it is strictly positive.
#[inline]
pub fn positive_ns(name: &'static str, value: u64) -> Result<u64> {
    if value > 0 { Ok(value) } else { Err(RtloopError::InvalidValue { name, value, requirement: "> 0" }) }
}
