//! What the loop asks of a clock, and the simulated clock that runs in lockstep with a plant.

use crate::error::Result;

/// A clock the loop runs on. Times are loop time: nanoseconds since the loop's instant 0.
pub trait Clock {
    /// True for a simulated clock: compute times then come from the tasks' virtual compute
    /// times (0 when none is set), so that every run gives the same timings; false for a
    /// clock where time passes by itself and compute times are measured.
    fn is_virtual(&self) -> bool;

    /// Called when `Loop::run` starts, with the loop time it resumes from.
    fn start(&mut self, loop_now_ns: u64) -> Result<()>;

    /// Called when `Loop::run` ends (whatever the reason).
    fn finish(&mut self) {}

    /// The current loop time.
    fn now_ns(&mut self) -> u64;

    /// Waits until loop time `t_ns` (returns at once when it has passed) and returns the
    /// loop time at wake-up.
    fn wait_until(&mut self, t_ns: u64) -> Result<u64>;

    /// Accounts for `compute_ns` of work just done (a simulated clock advances by it).
    fn charge(&mut self, compute_ns: u64);
}

/// Simulated time in integer nanoseconds, advanced by the loop alone.
///
/// `wait_until(t)` jumps to `t` unless the (virtual) processor is still busy past it;
/// `charge(c)` keeps it busy for `c` ns more. So virtual compute times delay the tasks
/// that follow exactly as on a single-core executor, identically on every run.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SimClock {
    now_ns: u64,
}

impl SimClock {
    pub fn new() -> Self {
        Self::default()
    }
}

impl Clock for SimClock {
    fn is_virtual(&self) -> bool {
        true
    }
    fn start(&mut self, loop_now_ns: u64) -> Result<()> {
        self.now_ns = self.now_ns.max(loop_now_ns);
        Ok(())
    }
    #[inline]
    fn now_ns(&mut self) -> u64 {
        self.now_ns
    }
    #[inline]
    fn wait_until(&mut self, t_ns: u64) -> Result<u64> {
        self.now_ns = self.now_ns.max(t_ns);
        Ok(self.now_ns)
    }
    #[inline]
    fn charge(&mut self, compute_ns: u64) {
        self.now_ns = self.now_ns.saturating_add(compute_ns);
    }
}

/// A clock whose waits go through `wait(clock, t_ns)`: to release a lock while it
/// sleeps, or to check for an interruption at each wake-up (the Python binding does
/// both). Everything else is the wrapped clock's.
pub struct WaitThrough<'a, C, W> {
    clock: &'a mut C,
    wait: W,
}

impl<'a, C: Clock, W: FnMut(&mut C, u64) -> Result<u64>> WaitThrough<'a, C, W> {
    pub fn new(clock: &'a mut C, wait: W) -> Self {
        Self { clock, wait }
    }
}

impl<C: Clock, W: FnMut(&mut C, u64) -> Result<u64>> Clock for WaitThrough<'_, C, W> {
    fn is_virtual(&self) -> bool {
        self.clock.is_virtual()
    }
    fn start(&mut self, loop_now_ns: u64) -> Result<()> {
        self.clock.start(loop_now_ns)
    }
    fn finish(&mut self) {
        self.clock.finish()
    }
    fn now_ns(&mut self) -> u64 {
        self.clock.now_ns()
    }
    fn wait_until(&mut self, t_ns: u64) -> Result<u64> {
        (self.wait)(self.clock, t_ns)
    }
    fn charge(&mut self, compute_ns: u64) {
        self.clock.charge(compute_ns)
    }
}
