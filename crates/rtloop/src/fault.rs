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

impl Fault {
    /// What kind of stop: "overruns", "task", "plant" or "clock".
    pub fn kind(&self) -> &'static str {
        match self.cause {
            FaultCause::ConsecutiveOverruns { .. } => "overruns",
            FaultCause::Task(_) => "task",
            FaultCause::Plant(_) => "plant",
            FaultCause::Clock(_) => "clock",
        }
    }

    /// The message of this stop; a task or plant that failed with a message of its own
    /// (`own`, an exception's text in the Python binding, say) is described by it.
    pub fn message_with(&self, own: Option<&str>) -> String {
        match (self.cause, own) {
            (
                FaultCause::Task(RtloopError::TaskFailed { .. }) | FaultCause::Plant(RtloopError::TaskFailed { .. }),
                Some(m),
            ) => {
                format!("fault at t = {} ns: {m}", self.t_ns)
            }
            _ => self.to_string(),
        }
    }
}

/// A fault as `kind`, `task` (its index), `t_ns`, `message` and, for overruns, `count`
/// and `limit`.
#[cfg(feature = "serde")]
impl serde::Serialize for Fault {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = serializer.serialize_map(None)?;
        if let FaultCause::ConsecutiveOverruns { count, limit } = self.cause {
            m.serialize_entry("count", &count)?;
            m.serialize_entry("limit", &limit)?;
        }
        m.serialize_entry("kind", self.kind())?;
        m.serialize_entry("task", &self.task)?;
        m.serialize_entry("t_ns", &self.t_ns)?;
        m.serialize_entry("message", &self.to_string())?;
        m.end()
    }
}
