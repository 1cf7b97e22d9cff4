//! What a task is to the loop: the [`Task`] trait (a Rust controller), its [`TaskSpec`]
//! (rate, phase, order, budget, overrun policy) and the [`Plant`] the loop advances
//! between event instants.

use crate::error::{Result, RtloopError};
use crate::fault::Fault;
use crate::rate::Rate;

/// The time a run is handed, all in integer nanoseconds of loop time.
///
/// * `nominal_ns`: this release instant minus the task's previous release instant,
///   whether or not that one ran (`t_k - t_(k-1)`). Exact: for 700 Hz it alternates
///   between 1 428 571 and 1 428 572 ns, and the values sum to the elapsed schedule.
///   For a task's first release it is the period rounded to the nearest ns.
/// * `elapsed_ns`: this release instant minus the release instant of the task's previous
///   run that actually executed. Equal to `nominal_ns` unless runs were skipped or
///   releases missed; the `dt` a controller should integrate over. Deterministic.
/// * `measured_ns`: the start of this run minus the start of the previous executed run,
///   on the loop's clock. On the wall clock this is the real interval (with jitter); on the
///   simulated clock it includes virtual compute delays, and is deterministic.
///   For a task's first run it equals `elapsed_ns`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Period {
    pub nominal_ns: u64,
    pub elapsed_ns: u64,
    pub measured_ns: u64,
}

/// What a run (or a plant step) tells the loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TaskOutcome {
    /// Carry on.
    Continue,
    /// The work is done: the loop stops after the tasks due at this instant.
    Finish,
    /// Something is wrong (stale data, an unreachable target): the loop makes a safe stop.
    Fault(RtloopError),
}

/// Whether the output of a run is to be applied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Publish this run's output (the new command).
    Apply,
    /// The run overran its budget under a policy that holds the last command: drop this
    /// run's output and keep the previous one.
    Hold,
}

/// A task the loop runs at its rate: a Rust controller, say.
///
/// Each run is `run` followed by `complete` with the loop's verdict on its output, so a
/// controller computes into a pending command in `run` and makes it the active command on
/// [`Verdict::Apply`]. Nothing here may allocate, lock or block: it runs inside the tick.
pub trait Task {
    /// Computes the output for release instant `t_ns` (loop time, ns).
    fn run(&mut self, t_ns: u64, period: Period) -> TaskOutcome;

    /// The loop's verdict on the run just made.
    fn complete(&mut self, verdict: Verdict) {
        let _ = verdict;
    }

    /// The compute time to charge for run number `run` (0-based count of executed runs)
    /// at `t_ns` on a simulated clock; `None` falls back to the spec's
    /// `virtual_compute_ns` (0 when unset). Ignored on the wall clock.
    fn virtual_compute_ns(&mut self, run: u64, t_ns: u64) -> Option<u64> {
        let _ = (run, t_ns);
        None
    }

    /// The loop faulted: bring the actuators this task drives to a safe state.
    fn safe_stop(&mut self, fault: &Fault) {
        let _ = fault;
    }
}

/// What the loop advances between event instants: a simulator or a robot interface.
pub trait Plant {
    /// Advances from the previous event instant `from_ns` to the instant `to_ns` whose
    /// tasks are about to run (`from_ns == to_ns` only at the loop's first instant).
    fn advance(&mut self, from_ns: u64, to_ns: u64) -> TaskOutcome;

    /// The loop faulted: stop safely.
    fn safe_stop(&mut self, fault: &Fault) {
        let _ = fault;
    }
}

/// No plant: only the tasks run.
impl Plant for () {
    #[inline]
    fn advance(&mut self, _from_ns: u64, _to_ns: u64) -> TaskOutcome {
        TaskOutcome::Continue
    }
}

/// What the loop does when a run's compute time exceeds the task's budget.
/// Every policy counts the overrun.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OverrunPolicy {
    /// Count it, apply the output anyway.
    Record,
    /// Drop the late output and hold the last command.
    HoldLast,
    /// Apply the output, and skip the task's next release to catch up.
    SkipNext,
    /// Hold the last command (as a robot does when a cycle's command is missing), and
    /// make a safe stop after `max_consecutive` overruns in a row. libfranka's behaviour
    /// is `Fault { max_consecutive: 20 }` on a 1 ms budget.
    Fault { max_consecutive: u32 },
}

impl OverrunPolicy {
    /// libfranka's: a safe stop after 20 consecutive missed cycles.
    pub const LIBFRANKA: Self = Self::Fault { max_consecutive: Self::LIBFRANKA_LIMIT };
    /// libfranka's limit of consecutive missed cycles.
    pub const LIBFRANKA_LIMIT: u32 = 20;

    /// Its name, as [`PolicyName`] spells it in a config.
    pub fn name(self) -> &'static str {
        match self {
            Self::Record => "record",
            Self::HoldLast => "hold",
            Self::SkipNext => "skip",
            Self::Fault { .. } => "fault",
        }
    }
}

/// A task's schedule as plain data (a config's form of [`TaskSpec`]): the rate as
/// exactly one of `rate_hz` and `period_ns`, the overrun policy by name.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct TaskConfig {
    pub name: String,
    pub rate_hz: Option<f64>,
    pub period_ns: Option<u64>,
    pub offset_ns: u64,
    pub order: i32,
    pub budget_ns: Option<u64>,
    pub policy: PolicyName,
    /// The limit of [`PolicyName::Fault`].
    pub max_consecutive_overruns: u32,
    pub virtual_compute_ns: Option<u64>,
}

/// An [`OverrunPolicy`] by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum PolicyName {
    #[default]
    Record,
    Hold,
    Skip,
    Fault,
}

impl Default for TaskConfig {
    fn default() -> Self {
        Self {
            name: String::new(),
            rate_hz: None,
            period_ns: None,
            offset_ns: 0,
            order: 0,
            budget_ns: None,
            policy: PolicyName::Record,
            max_consecutive_overruns: OverrunPolicy::LIBFRANKA_LIMIT,
            virtual_compute_ns: None,
        }
    }
}

impl TaskConfig {
    /// The spec: the rate from [`Rate::from_hz_or_period`], the policy from its name.
    pub fn spec(&self) -> Result<TaskSpec> {
        let policy = match self.policy {
            PolicyName::Record => OverrunPolicy::Record,
            PolicyName::Hold => OverrunPolicy::HoldLast,
            PolicyName::Skip => OverrunPolicy::SkipNext,
            PolicyName::Fault => OverrunPolicy::Fault { max_consecutive: self.max_consecutive_overruns },
        };
        let spec = TaskSpec {
            name: self.name.clone(),
            rate: Rate::from_hz_or_period(self.rate_hz, self.period_ns)?,
            offset_ns: self.offset_ns,
            order: self.order,
            budget_ns: self.budget_ns,
            policy,
            virtual_compute_ns: self.virtual_compute_ns,
        };
        spec.validate()?;
        Ok(spec)
    }
}

/// How a task is scheduled and budgeted.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSpec {
    pub name: String,
    pub rate: Rate,
    /// Phase: release `k` is at `offset_ns + rate.release_ns(k)`.
    pub offset_ns: u64,
    /// Tasks due at the same instant run in ascending `order`, then in the order added.
    pub order: i32,
    /// Compute budget of one run; `None`: no budget, never an overrun.
    pub budget_ns: Option<u64>,
    pub policy: OverrunPolicy,
    /// Compute time charged to every run on a simulated clock (fault injection), unless
    /// the task's own [`Task::virtual_compute_ns`] says otherwise. Not allowed on the wall clock.
    pub virtual_compute_ns: Option<u64>,
}

impl TaskSpec {
    /// A task at `rate`, phase 0, order 0, no budget, policy `Record`.
    pub fn new(name: impl Into<String>, rate: Rate) -> Self {
        Self {
            name: name.into(),
            rate,
            offset_ns: 0,
            order: 0,
            budget_ns: None,
            policy: OverrunPolicy::Record,
            virtual_compute_ns: None,
        }
    }

    pub fn offset_ns(mut self, offset_ns: u64) -> Self {
        self.offset_ns = offset_ns;
        self
    }

    pub fn order(mut self, order: i32) -> Self {
        self.order = order;
        self
    }

    pub fn budget_ns(mut self, budget_ns: u64) -> Self {
        self.budget_ns = Some(budget_ns);
        self
    }

    pub fn policy(mut self, policy: OverrunPolicy) -> Self {
        self.policy = policy;
        self
    }

    pub fn virtual_compute_ns(mut self, compute_ns: u64) -> Self {
        self.virtual_compute_ns = Some(compute_ns);
        self
    }

    /// Checks the values that the builder cannot.
    pub fn validate(&self) -> Result<()> {
        if let Some(b) = self.budget_ns {
            crate::error::positive_ns("budget_ns", b)?;
        }
        if let OverrunPolicy::Fault { max_consecutive } = self.policy {
            crate::error::positive_ns("max_consecutive_overruns", max_consecutive as u64)?;
        }
        if self.policy != OverrunPolicy::Record && self.budget_ns.is_none() {
            return Err(RtloopError::InvalidValue {
                name: "budget_ns",
                value: 0,
                requirement: "set for an overrun policy other than record",
            });
        }
        Ok(())
    }
}
