//! What a safe stop of the loop is: which task, when, and why. Its own module, so that
//! the task interface ([`Task::safe_stop`](crate::Task::safe_stop)) and the scheduler
//! both use it without importing each other.

use std::fmt;

use crate::error::RtloopError;

/// Why the loop made a safe stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FaultCause {
    /// `count` overruns in a row reached the `Fault` policy's limit.
    ConsecutiveOverruns { count: u32, limit: u32 },
    /// The task reported a fault.
    Task(RtloopError),
    /// The plant reported a fault.
    Plant(RtloopError),
    /// The clock failed.
    Clock(RtloopError),
}

/// A safe stop: which task (none for the plant or clock), when, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fault {
    pub task: Option<usize>,
    pub t_ns: u64,
    pub cause: FaultCause,
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.cause {
            FaultCause::ConsecutiveOverruns { count, limit } => {
                write!(f, "{count} consecutive compute overruns reached the limit of {limit} at t = {} ns", self.t_ns)
            }
            FaultCause::Task(e) => write!(f, "task fault at t = {} ns: {e}", self.t_ns),
            FaultCause::Plant(e) => write!(f, "plant fault at t = {} ns: {e}", self.t_ns),
            FaultCause::Clock(e) => write!(f, "clock fault at t = {} ns: {e}", self.t_ns),
        }
    }
}
