//! The loop: releases tasks at their exact instants, advances the plant in between,
//! measures every run against its budget, applies the overrun policies and keeps the
//! statistics and the event trace.
//!
//! # One instant, step by step
//!
//! 1. The next event instant `t` is the earliest next release of any task.
//! 2. The clock waits until `t` (the simulated clock jumps; the wall clock sleeps).
//! 3. The plant is advanced from the previous instant to `t`.
//! 4. The tasks due at `t` run one after the other, in ascending `order`, ties in the
//!    order they were added. For each:
//!    * a release marked for skipping (`SkipNext` after an overrun) is skipped;
//!    * if the task starts at or after its *next* release, the period itself was missed:
//!      a late wake-up is counted, the releases that passed are dropped (counted as missed
//!      releases, not run in a burst) and the run is for the latest release due;
//!    * the run's compute time (virtual on a simulated clock, measured on the wall clock)
//!      is compared with the budget and the policy applied;
//!    * the task's output is applied or held ([`Verdict`]).
//!
//! A fault (N consecutive overruns under `Fault`, a task or plant reporting one, a clock
//! failure) makes a safe stop: the plant and every task get `safe_stop`, the loop stops and
//! will not run again. Everything preallocated at construction: a tick allocates nothing.

use crate::clock::Clock;
use crate::error::{Result, RtloopError};
use crate::fault::{Fault, FaultCause};
use crate::report::TaskReport;
use crate::stats::{Distribution, TaskStats};
use crate::task::{OverrunPolicy, Period, Plant, Task, TaskOutcome, TaskSpec, Verdict};
use crate::trace::{EventKind, NO_TASK, Trace, TraceEvent, flags};
use crate::wall_clock::monotonic_ns;

/// Sizes fixed at construction.
#[derive(Debug, Clone, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct LoopConfig {
    /// At most this many tasks.
    pub max_tasks: usize,
    /// Keep the first this many trace events (the hash covers all of them regardless).
    pub trace_capacity: usize,
    /// Also measure the host time of each run on a simulated clock (two clock reads per
    /// run; kept apart from the deterministic statistics).
    pub measure_host_compute: bool,
}

/// The most tasks a loop holds (the slots are allocated at construction).
pub const MAX_TASKS: usize = 1 << 16;
/// The most trace events a loop keeps, 2^24 (the buffer is allocated at construction).
pub const MAX_TRACE_CAPACITY: usize = 1 << 24;

impl Default for LoopConfig {
    fn default() -> Self {
        Self { max_tasks: 16, trace_capacity: 0, measure_host_compute: false }
    }
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// The duration elapsed.
    Duration,
    /// A task (or the plant, `None`) returned [`TaskOutcome::Finish`].
    Finished { task: Option<usize> },
    /// A safe stop.
    Fault(Fault),
}

/// What [`Loop::run`] returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    pub stop: Stop,
    /// Loop time the next run resumes from.
    pub end_ns: u64,
    /// Event instants processed by this run.
    pub instants: u64,
}

#[derive(Debug, Clone)]
struct Slot {
    spec: TaskSpec,
    next_k: u64,
    next_release: u64,
    last_run_release: Option<u64>,
    last_start: Option<u64>,
    skip_next: bool,
    stats: TaskStats,
}

impl Slot {
    #[inline]
    fn release(&self, k: u64) -> u64 {
        self.spec.offset_ns.saturating_add(self.spec.rate.release_ns(k))
    }

    #[inline]
    fn advance_to(&mut self, k: u64) {
        self.next_k = k;
        self.next_release = self.release(k);
    }

    /// For a run starting at `start`: the release it serves (the latest one due when the
    /// run is late, the missed ones counted), that release, the [`Period`] it is handed,
    /// and the trace flags (late).
    fn due(&mut self, start: u64) -> (u64, u64, Period, u8) {
        let k = self.next_k;
        let mut event_flags = 0;
        let mut run_k = k;
        if start >= self.release(k + 1) {
            run_k = self.spec.rate.last_release_at_or_before(start - self.spec.offset_ns).max(k);
            self.stats.late_wakeups += 1;
            self.stats.missed_releases += run_k - k;
            event_flags |= flags::LATE;
        }
        let release = self.release(run_k);
        let nominal_ns =
            if run_k == 0 { self.spec.rate.nominal_period_ns() } else { release - self.release(run_k - 1) };
        let elapsed_ns = self.last_run_release.map_or(nominal_ns, |r| release - r);
        let measured_ns = self.last_start.map_or(elapsed_ns, |s| start - s);
        (run_k, release, Period { nominal_ns, elapsed_ns, measured_ns }, event_flags)
    }

    /// The budget's verdict on a run of `compute_ns` released at `release`: an overrun is
    /// counted and its policy applied (hold the last command, skip the next release, or
    /// fault after too many in a row). Returns the verdict, the result and the trace flags.
    fn judge(&mut self, compute_ns: u64, release: u64) -> (Verdict, SlotResult, u8) {
        let mut event_flags = 0;
        let mut verdict = Verdict::Apply;
        let mut result = SlotResult::Continue;
        let overrun = self.spec.budget_ns.is_some_and(|b| compute_ns > b);
        if overrun {
            event_flags |= flags::OVERRUN;
            let stats = &mut self.stats;
            stats.overruns += 1;
            stats.consecutive_overruns += 1;
            stats.max_consecutive_overruns = stats.max_consecutive_overruns.max(stats.consecutive_overruns);
            match self.spec.policy {
                OverrunPolicy::Record => {}
                OverrunPolicy::HoldLast => verdict = Verdict::Hold,
                OverrunPolicy::SkipNext => {
                    self.skip_next = true;
                    event_flags |= flags::SKIP_NEXT;
                }
                OverrunPolicy::Fault { max_consecutive } => {
                    verdict = Verdict::Hold;
                    if stats.consecutive_overruns >= max_consecutive {
                        let cause = FaultCause::ConsecutiveOverruns {
                            count: stats.consecutive_overruns,
                            limit: max_consecutive,
                        };
                        result = SlotResult::Fault(release, cause);
                    }
                }
            }
        } else {
            self.stats.consecutive_overruns = 0;
        }
        if verdict == Verdict::Hold {
            self.stats.held += 1;
            event_flags |= flags::HELD;
        }
        (verdict, result, event_flags)
    }

    /// A run of release `run_k` (at `release`, started at `start`, `compute_ns` long) in
    /// the statistics; the next release is the one after it.
    fn record_run(&mut self, run_k: u64, release: u64, start: u64, compute_ns: u64) {
        self.stats.runs += 1;
        self.stats.compute.record(compute_ns);
        self.stats.latency.record(start - release);
        self.last_run_release = Some(release);
        self.last_start = Some(start);
        self.advance_to(run_k + 1);
    }
}

enum SlotResult {
    Continue,
    Finish,
    Fault(u64, FaultCause),
}

/// A deterministic multi-rate loop of at most `max_tasks` tasks.
#[derive(Debug, Clone)]
pub struct Loop {
    config: LoopConfig,
    slots: Vec<Slot>,
    /// Indices of `slots` in the order tasks due at one instant run.
    order: Vec<usize>,
    now_ns: u64,
    last_instant: Option<u64>,
    trace: Trace,
    wakeup: Distribution,
    fault: Option<Fault>,
    instants: u64,
}

impl Loop {
    pub fn new(config: LoopConfig) -> Result<Self> {
        crate::error::positive_ns("max_tasks", config.max_tasks as u64)?;
        // Sizes are allocated here: beyond these, refuse rather than abort the process.
        for (name, value, max, requirement) in [
            ("max_tasks", config.max_tasks, MAX_TASKS, "at most 2^16 (MAX_TASKS)"),
            ("trace_capacity", config.trace_capacity, MAX_TRACE_CAPACITY, "at most 2^24 events (MAX_TRACE_CAPACITY)"),
        ] {
            if value > max {
                return Err(RtloopError::InvalidValue { name, value: value as u64, requirement });
            }
        }
        Ok(Self {
            slots: Vec::with_capacity(config.max_tasks),
            order: Vec::with_capacity(config.max_tasks),
            now_ns: 0,
            last_instant: None,
            trace: Trace::with_capacity(config.trace_capacity),
            wakeup: Distribution::new(),
            fault: None,
            instants: 0,
            config,
        })
    }

    /// Adds a task; its first release is the first one at or after the loop's current
    /// time. Returns its index (the position of its [`Task`] in `run`'s `tasks`). Task
    /// names are unique: a name taken already is [`RtloopError::DuplicateTaskName`].
    pub fn add_task(&mut self, spec: TaskSpec) -> Result<usize> {
        spec.validate()?;
        if let Some(index) = self.slots.iter().position(|s| s.spec.name == spec.name) {
            return Err(RtloopError::DuplicateTaskName { index });
        }
        if self.slots.len() == self.config.max_tasks {
            return Err(RtloopError::CapacityExceeded { name: "tasks", capacity: self.config.max_tasks });
        }
        let index = self.slots.len();
        let k = if self.now_ns <= spec.offset_ns {
            0
        } else {
            spec.rate.first_release_at_or_after(self.now_ns - spec.offset_ns)
        };
        let position = self.order.partition_point(|&i| self.slots[i].spec.order <= spec.order);
        let mut slot = Slot {
            spec,
            next_k: 0,
            next_release: 0,
            last_run_release: None,
            last_start: None,
            skip_next: false,
            stats: TaskStats::default(),
        };
        slot.advance_to(k);
        self.slots.push(slot);
        self.order.insert(position, index);
        Ok(index)
    }

    /// Runs the tasks due in `[now, now + duration_ns)` on `clock`, advancing `plant`
    /// before each instant's tasks. `tasks[i]` is the task added as number `i`.
    ///
    /// Errors are for what prevents a run (a loop that faulted before, a task count
    /// that does not match, virtual compute on the wall clock, a strict real-time request
    /// refused); what goes wrong during the run is a safe stop, in the summary.
    pub fn run<C: Clock + ?Sized>(
        &mut self,
        clock: &mut C,
        duration_ns: u64,
        plant: &mut dyn Plant,
        tasks: &mut [&mut dyn Task],
    ) -> Result<RunSummary> {
        if let Some(f) = self.fault {
            return Err(RtloopError::Faulted { t_ns: f.t_ns });
        }
        if tasks.len() != self.slots.len() {
            return Err(RtloopError::TaskCountMismatch { expected: self.slots.len(), got: tasks.len() });
        }
        if !clock.is_virtual() {
            if let Some(task) = self.slots.iter().position(|s| s.spec.virtual_compute_ns.is_some()) {
                return Err(RtloopError::VirtualComputeOnWallClock { task });
            }
        }
        let end = self.now_ns.checked_add(duration_ns).ok_or(RtloopError::InvalidValue {
            name: "duration_ns",
            value: duration_ns,
            requirement: "small enough that the loop's time does not overflow",
        })?;
        clock.start(self.now_ns)?;
        let instants_before = self.instants;
        let stop = self.run_until(clock, end, plant, tasks);
        clock.finish();
        self.now_ns = match stop {
            Stop::Duration => end,
            _ => self.last_instant.unwrap_or(self.now_ns),
        };
        Ok(RunSummary { stop, end_ns: self.now_ns, instants: self.instants - instants_before })
    }

    fn run_until<C: Clock + ?Sized>(
        &mut self,
        clock: &mut C,
        end: u64,
        plant: &mut dyn Plant,
        tasks: &mut [&mut dyn Task],
    ) -> Stop {
        loop {
            let Some(t) = self.slots.iter().map(|s| s.next_release).min() else {
                return Stop::Duration;
            };
            if t >= end {
                return Stop::Duration;
            }
            let woke = match clock.wait_until(t) {
                Ok(w) => w,
                Err(e) => return self.safe_stop(None, t, FaultCause::Clock(e), plant, tasks),
            };
            if !clock.is_virtual() {
                self.wakeup.record(woke.saturating_sub(t));
            }
            let from = self.last_instant.unwrap_or(t);
            self.last_instant = Some(t);
            self.instants += 1;
            match plant.advance(from, t) {
                TaskOutcome::Continue => {}
                TaskOutcome::Finish => return Stop::Finished { task: None },
                TaskOutcome::Fault(e) => return self.safe_stop(None, t, FaultCause::Plant(e), plant, tasks),
            }
            let mut finished = None;
            for position in 0..self.order.len() {
                let i = self.order[position];
                if self.slots[i].next_release != t {
                    continue;
                }
                match self.run_slot(i, clock, &mut *tasks[i]) {
                    SlotResult::Continue => {}
                    SlotResult::Finish => finished = finished.or(Some(i)),
                    SlotResult::Fault(at, cause) => return self.safe_stop(Some(i), at, cause, plant, tasks),
                }
            }
            if let Some(task) = finished {
                return Stop::Finished { task: Some(task) };
            }
        }
    }

    fn run_slot<C: Clock + ?Sized>(&mut self, i: usize, clock: &mut C, task: &mut dyn Task) -> SlotResult {
        if self.slots[i].skip_next {
            return self.skip(i);
        }
        let measure_host = self.config.measure_host_compute;
        let slot = &mut self.slots[i];
        let k = slot.next_k;
        let start = clock.now_ns();
        let (run_k, release, period, mut event_flags) = slot.due(start);

        let simulated = clock.is_virtual();
        let virtual_ns = if simulated {
            task.virtual_compute_ns(slot.stats.runs, release).or(slot.spec.virtual_compute_ns).unwrap_or(0)
        } else {
            0
        };
        let host_start = if measure_host { monotonic_ns() } else { 0 };
        let outcome = task.run(release, period);
        let compute_ns = if simulated {
            clock.charge(virtual_ns);
            virtual_ns
        } else {
            clock.now_ns().saturating_sub(start)
        };
        if measure_host {
            slot.stats.host_compute.record(monotonic_ns().saturating_sub(host_start));
        }

        let (verdict, mut result, budget_flags) = slot.judge(compute_ns, release);
        event_flags |= budget_flags;
        task.complete(verdict);
        slot.record_run(run_k, release, start, compute_ns);

        match outcome {
            TaskOutcome::Continue => {}
            TaskOutcome::Finish => {
                event_flags |= flags::FINISH;
                if matches!(result, SlotResult::Continue) {
                    result = SlotResult::Finish;
                }
            }
            TaskOutcome::Fault(e) => {
                event_flags |= flags::FAULT;
                result = SlotResult::Fault(release, FaultCause::Task(e));
            }
        }
        self.trace.record(TraceEvent {
            kind: EventKind::Run,
            flags: event_flags,
            task: i as u16,
            missed: u32::try_from(run_k - k).unwrap_or(u32::MAX),
            release_ns: release,
            start_ns: start,
            compute_ns,
        });
        result
    }

    /// Task `i`'s release skipped (its previous run overran under `SkipNext`).
    fn skip(&mut self, i: usize) -> SlotResult {
        let slot = &mut self.slots[i];
        let k = slot.next_k;
        slot.skip_next = false;
        slot.stats.skipped += 1;
        let release = slot.next_release;
        slot.advance_to(k + 1);
        self.trace.record(TraceEvent {
            kind: EventKind::Skip,
            flags: 0,
            task: i as u16,
            missed: 0,
            release_ns: release,
            start_ns: release,
            compute_ns: 0,
        });
        SlotResult::Continue
    }

    fn safe_stop(
        &mut self,
        task: Option<usize>,
        t_ns: u64,
        cause: FaultCause,
        plant: &mut dyn Plant,
        tasks: &mut [&mut dyn Task],
    ) -> Stop {
        let fault = Fault { task, t_ns, cause };
        self.fault = Some(fault);
        if let Some(i) = task {
            self.slots[i].stats.faults += 1;
        }
        self.trace.record(TraceEvent {
            kind: EventKind::Fault,
            flags: flags::FAULT,
            task: task.map_or(NO_TASK, |i| i as u16),
            missed: 0,
            release_ns: t_ns,
            start_ns: t_ns,
            compute_ns: 0,
        });
        plant.safe_stop(&fault);
        for &i in &self.order {
            tasks[i].safe_stop(&fault);
        }
        Stop::Fault(fault)
    }

    /// The number of tasks added.
    pub fn task_count(&self) -> usize {
        self.slots.len()
    }

    pub fn config(&self) -> &LoopConfig {
        &self.config
    }

    pub fn spec(&self, task: usize) -> Option<&TaskSpec> {
        self.slots.get(task).map(|s| &s.spec)
    }

    /// The schedule and statistics of task `task`, as one report.
    pub fn report(&self, task: usize) -> Option<TaskReport<'_>> {
        self.slots.get(task).map(|s| TaskReport::new(&s.spec, &s.stats))
    }

    pub fn stats(&self, task: usize) -> Option<&TaskStats> {
        self.slots.get(task).map(|s| &s.stats)
    }

    /// The next release instant of a task.
    pub fn next_release_ns(&self, task: usize) -> Option<u64> {
        self.slots.get(task).map(|s| s.next_release)
    }

    /// Task indices in the order tasks due at the same instant run.
    pub fn run_order(&self) -> &[usize] {
        &self.order
    }

    /// Loop time the next run resumes from.
    pub fn now_ns(&self) -> u64 {
        self.now_ns
    }

    /// Event instants processed so far.
    pub fn instants(&self) -> u64 {
        self.instants
    }

    /// Wake-up latency of the loop itself (wall clock only): the clock reading after each
    /// wait minus the instant waited for, before the plant and tasks run.
    pub fn wakeup(&self) -> &Distribution {
        &self.wakeup
    }

    pub fn trace(&self) -> &Trace {
        &self.trace
    }

    /// FNV-1a 64 of every event so far: equal hashes, equal runs.
    pub fn trace_hash(&self) -> u64 {
        self.trace.hash()
    }

    /// The safe stop the loop made, if any.
    pub fn fault(&self) -> Option<&Fault> {
        self.fault.as_ref()
    }
}
