//! Test tasks and plants that record what the loop hands them.
#![allow(dead_code)]

use regrasp_rtloop::{Fault, Period, Plant, Task, TaskOutcome, Verdict};

/// Records every run; its command is the release instant of the last applied run.
pub struct Recorder {
    pub runs: Vec<(u64, Period)>,
    pub verdicts: Vec<Verdict>,
    pub command: Option<u64>,
    pending: u64,
    pub safe_stopped: Option<Fault>,
    /// Keep at most this many runs (preallocated), or all when `None`.
    limit: Option<usize>,
    /// Virtual compute time of run `n` at `t` (fault injection).
    pub compute: Box<dyn FnMut(u64, u64) -> Option<u64>>,
    /// What run `n` reports.
    pub outcome: Box<dyn FnMut(u64, u64) -> TaskOutcome>,
}

impl Recorder {
    pub fn new() -> Self {
        let mut r = Self::with_capacity(0);
        r.limit = None;
        r
    }

    /// Keeps the first `n` runs, in storage preallocated now.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            limit: Some(n),
            runs: Vec::with_capacity(n),
            verdicts: Vec::with_capacity(n),
            command: None,
            pending: 0,
            safe_stopped: None,
            compute: Box::new(|_, _| None),
            outcome: Box::new(|_, _| TaskOutcome::Continue),
        }
    }

    pub fn computing(mut self, f: impl FnMut(u64, u64) -> Option<u64> + 'static) -> Self {
        self.compute = Box::new(f);
        self
    }

    pub fn reporting(mut self, f: impl FnMut(u64, u64) -> TaskOutcome + 'static) -> Self {
        self.outcome = Box::new(f);
        self
    }

    pub fn times(&self) -> Vec<u64> {
        self.runs.iter().map(|(t, _)| *t).collect()
    }
}

impl Task for Recorder {
    fn run(&mut self, t_ns: u64, period: Period) -> TaskOutcome {
        let n = self.runs.len() as u64;
        if self.limit.is_none_or(|n| self.runs.len() < n) {
            self.runs.push((t_ns, period));
        }
        self.pending = t_ns;
        (self.outcome)(n, t_ns)
    }
    fn complete(&mut self, verdict: Verdict) {
        if self.limit.is_none_or(|n| self.verdicts.len() < n) {
            self.verdicts.push(verdict);
        }
        if verdict == Verdict::Apply {
            self.command = Some(self.pending);
        }
    }
    fn virtual_compute_ns(&mut self, run: u64, t_ns: u64) -> Option<u64> {
        (self.compute)(run, t_ns)
    }
    fn safe_stop(&mut self, fault: &Fault) {
        self.safe_stopped = Some(*fault);
    }
}

/// A plant that records the intervals it is advanced over.
#[derive(Default)]
pub struct PlantLog {
    pub steps: Vec<(u64, u64)>,
    pub safe_stopped: Option<Fault>,
}

impl Plant for PlantLog {
    fn advance(&mut self, from_ns: u64, to_ns: u64) -> TaskOutcome {
        self.steps.push((from_ns, to_ns));
        TaskOutcome::Continue
    }
    fn safe_stop(&mut self, fault: &Fault) {
        self.safe_stopped = Some(*fault);
    }
}
