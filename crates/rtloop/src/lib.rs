//! Deterministic multi-rate scheduler of `regrasp`: integer-nanosecond clocks, tasks at
//! exact rates, timing budgets, delay lines, watchdogs and statistics.
//!
//! * [`Loop`] runs [`Task`]s (Rust controllers; the Python binding wraps callables) at
//!   exact [`Rate`]s with a fixed order at equal instants, advancing a [`Plant`] in
//!   between; each task has a compute budget and an [`OverrunPolicy`]. See the
//!   [`scheduler`] module for one instant step by step.
//! * Clocks: [`SimClock`] (lockstep with a simulator, virtual compute times for
//!   deterministic fault injection) and [`WallClock`] (CLOCK_MONOTONIC absolute deadlines,
//!   optional busy-wait, SCHED_FIFO, affinity and locked memory, see [`realtime`]).
//! * [`DelayLine`]: measurements visible after a latency, with a stale-data watchdog;
//!   [`SensorBank`]: a simulated sensor's saturation, noise and quantisation before it.
//! * [`TickKernel`]: a lockstep trial's whole control tick natively (sensors, delay
//!   lines, the controller through a [`TickLaw`], the command, the record), over
//!   [`RawView`]s of MuJoCo's arrays, with MuJoCo stepped by [`MjStepper`].
//! * Statistics per task ([`TaskStats`]) and an FNV-1a hash of the event trace ([`Trace`]).
//!
//! ```
//! use regrasp_rtloop::{Loop, LoopConfig, OverrunPolicy, Period, Rate, SimClock, Stop, Task, TaskOutcome, TaskSpec, Verdict};
//!
//! /// A controller: computes into `pending` in `run`, makes it the command on `Apply`.
//! #[derive(Default)]
//! struct Hold { pending: f64, command: f64 }
//! impl Task for Hold {
//!     fn run(&mut self, t_ns: u64, period: Period) -> TaskOutcome {
//!         self.pending = t_ns as f64 * 1e-9 + period.elapsed_ns as f64 * 1e-9;
//!         TaskOutcome::Continue
//!     }
//!     fn complete(&mut self, verdict: Verdict) {
//!         if verdict == Verdict::Apply {
//!             self.command = self.pending;
//!         }
//!     }
//! }
//!
//! let mut lp = Loop::new(LoopConfig::default())?;
//! lp.add_task(
//!     TaskSpec::new("control", Rate::from_hz(1000)?).budget_ns(1_000_000).policy(OverrunPolicy::LIBFRANKA),
//! )?;
//! lp.add_task(TaskSpec::new("vision", Rate::from_hz(700)?).order(1))?;
//! let (mut control, mut vision) = (Hold::default(), Hold::default());
//! let summary = lp.run(&mut SimClock::new(), 1_000_000_000, &mut (), &mut [&mut control, &mut vision])?;
//! assert_eq!(summary.stop, Stop::Duration);
//! assert_eq!(lp.stats(1).unwrap().runs, 700);
//! # Ok::<(), regrasp_rtloop::RtloopError>(())
//! ```
//!
//! Time is `u64` nanoseconds of loop time throughout. Nothing in a tick allocates, locks,
//! does I/O or panics; every fallible call returns an [`RtloopError`]. Linux only (the
//! wall clock uses Linux system calls).

pub mod alloc_counter;
mod call_period;
mod clock;
mod delay_line;
mod error;
mod fault;
mod mj_stepper;
mod rate;
pub mod realtime;
mod reference;
mod report;
pub mod scheduler;
mod sensor_bank;
mod stats;
mod task;
mod tick_kernel;
mod trace;
mod wall_clock;

pub use call_period::CallPeriod;
pub use clock::{Clock, SimClock, WaitThrough};
pub use delay_line::{DelayLine, Sample};
pub use error::{Result, RtloopError};
pub use fault::{Fault, FaultCause};
pub use mj_stepper::{MjStepFn, MjStepper, RawView, StepRule};
pub use rate::{NS_PER_S, Rate};
pub use realtime::{Grant, RealtimeGuard, RealtimeRequest, RealtimeStatus};
pub use reference::{MAX_REFERENCE_WAKEUPS, latency_buffer, reference_loop};
pub use report::TaskReport;
pub use scheduler::{Loop, LoopConfig, RunSummary, Stop};
pub use sensor_bank::{NoiseAt, SensorBank};
pub use stats::{Distribution, MAX_TRACKED_NS, TaskStats};
pub use task::{OverrunPolicy, Period, Plant, PolicyName, Task, TaskConfig, TaskOutcome, TaskSpec, Verdict};
pub use tick_kernel::{
    ExtraBank, Gather, KernelOptions, KernelSpec, LAW_FAILED_CODE, LawTick, RefusalHold, TickKernel, TickLaw,
};
pub use trace::{EventKind, NO_TASK, Trace, TraceEvent, flags};
pub use wall_clock::{WallClock, WallConfig, monotonic_ns, sleep_until_monotonic};
