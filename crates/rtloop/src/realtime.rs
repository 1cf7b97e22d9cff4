//! Real-time settings of the thread that runs a wall-clock loop: SCHED_FIFO priority, CPU
//! affinity and locked memory. Each is requested where asked for and reported as granted
//! or refused (with the system's reason); none fails silently. A [`RealtimeGuard`] puts
//! the thread back as it was when it is dropped.

use std::fmt;

use crate::error::RtloopError;

/// What to ask the system for. The default asks for nothing.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(default, deny_unknown_fields))]
pub struct RealtimeRequest {
    /// SCHED_FIFO at this priority (1 ..= 99 on Linux) for the calling thread.
    pub fifo_priority: Option<i32>,
    /// Pin the calling thread to this CPU.
    pub cpu: Option<usize>,
    /// `mlockall(MCL_CURRENT | MCL_FUTURE)`: no page faults from swapped-out memory.
    pub lock_memory: bool,
}

/// The fate of one requested setting.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Grant {
    #[default]
    NotRequested,
    Granted,
    /// The system said no; `errno` says why (EPERM: no privilege, EINVAL: bad value).
    Refused {
        errno: i32,
    },
}

impl Grant {
    fn from_rc(rc: libc::c_int) -> Self {
        if rc == 0 {
            Grant::Granted
        } else {
            Grant::Refused { errno: std::io::Error::last_os_error().raw_os_error().unwrap_or(0) }
        }
    }
}

/// The fate of each setting of a [`RealtimeRequest`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RealtimeStatus {
    pub fifo: Grant,
    pub affinity: Grant,
    pub memory_lock: Grant,
}

/// The settings by name, each as its grant's text ("granted", "refused: ...").
#[cfg(feature = "serde")]
impl serde::Serialize for RealtimeStatus {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> core::result::Result<S::Ok, S::Error> {
        serializer.collect_map(self.items().iter().map(|(what, grant)| (*what, grant.to_string())))
    }
}

impl RealtimeStatus {
    /// The settings with their names, in a fixed order.
    pub fn items(&self) -> [(&'static str, Grant); 3] {
        [("SCHED_FIFO", self.fifo), ("CPU affinity", self.affinity), ("mlockall", self.memory_lock)]
    }

    /// The first refused setting as an error, if any was refused.
    pub fn first_refusal(&self) -> Option<RtloopError> {
        self.items().into_iter().find_map(|(what, g)| match g {
            Grant::Refused { errno } => Some(RtloopError::RealtimeRefused { what, errno }),
            _ => None,
        })
    }
}

impl fmt::Display for Grant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Grant::NotRequested => f.write_str("not requested"),
            Grant::Granted => f.write_str("granted"),
            Grant::Refused { errno } => {
                let hint = match *errno {
                    libc::EPERM => " (needs root, CAP_SYS_NICE / CAP_IPC_LOCK, or an rtprio / memlock limit)",
                    libc::EINVAL => " (value out of range for this system)",
                    libc::ENOMEM => " (memlock limit too small)",
                    _ => "",
                };
                write!(f, "refused: {}{hint}", std::io::Error::from_raw_os_error(*errno))
            }
        }
    }
}

/// Holds what the thread was before a request, and restores it when dropped.
#[derive(Debug)]
pub struct RealtimeGuard {
    previous_policy: Option<(libc::c_int, libc::sched_param)>,
    previous_affinity: Option<libc::cpu_set_t>,
    unlock_memory: bool,
}

impl RealtimeGuard {
    /// Applies `request` to the calling thread and says what was granted.
    pub fn apply(request: &RealtimeRequest) -> (Self, RealtimeStatus) {
        let mut guard = Self { previous_policy: None, previous_affinity: None, unlock_memory: false };
        let mut status = RealtimeStatus::default();
        if request.lock_memory {
            // SAFETY: plain system call without pointers.
            status.memory_lock = Grant::from_rc(unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) });
            guard.unlock_memory = status.memory_lock == Grant::Granted;
        }
        if let Some(cpu) = request.cpu {
            // SAFETY: cpu_set_t is plain data; pid 0 is the calling thread; sizes match.
            unsafe {
                let mut previous: libc::cpu_set_t = std::mem::zeroed();
                let have = libc::sched_getaffinity(0, size_of::<libc::cpu_set_t>(), &mut previous) == 0;
                if cpu >= libc::CPU_SETSIZE as usize {
                    status.affinity = Grant::Refused { errno: libc::EINVAL };
                } else {
                    let mut set: libc::cpu_set_t = std::mem::zeroed();
                    libc::CPU_SET(cpu, &mut set);
                    status.affinity = Grant::from_rc(libc::sched_setaffinity(0, size_of::<libc::cpu_set_t>(), &set));
                    if status.affinity == Grant::Granted && have {
                        guard.previous_affinity = Some(previous);
                    }
                }
            }
        }
        if let Some(priority) = request.fifo_priority {
            // SAFETY: sched_param is plain data; pid 0 is the calling thread.
            unsafe {
                let policy = libc::sched_getscheduler(0);
                let mut param: libc::sched_param = std::mem::zeroed();
                let have = policy >= 0 && libc::sched_getparam(0, &mut param) == 0;
                let wanted = libc::sched_param { sched_priority: priority };
                status.fifo = Grant::from_rc(libc::sched_setscheduler(0, libc::SCHED_FIFO, &wanted));
                if status.fifo == Grant::Granted && have {
                    guard.previous_policy = Some((policy, param));
                }
            }
        }
        (guard, status)
    }
}

impl Drop for RealtimeGuard {
    fn drop(&mut self) {
        // SAFETY: restoring values read from the same thread by `apply`.
        unsafe {
            if let Some((policy, param)) = self.previous_policy.take() {
                libc::sched_setscheduler(0, policy, &param);
            }
            if let Some(set) = self.previous_affinity.take() {
                libc::sched_setaffinity(0, size_of::<libc::cpu_set_t>(), &set);
            }
            if self.unlock_memory {
                libc::munlockall();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nothing_requested_nothing_changed() {
        let (_g, status) = RealtimeGuard::apply(&RealtimeRequest::default());
        assert_eq!(status, RealtimeStatus::default());
        assert!(status.first_refusal().is_none());
    }

    #[test]
    fn an_impossible_request_is_refused_with_a_reason() {
        // Priority 1000 and CPU 100000 exist nowhere: refused whatever the privileges.
        let request = RealtimeRequest { fifo_priority: Some(1000), cpu: Some(100_000), lock_memory: false };
        let (_g, status) = RealtimeGuard::apply(&request);
        assert_eq!(status.fifo, Grant::Refused { errno: libc::EINVAL });
        assert_eq!(status.affinity, Grant::Refused { errno: libc::EINVAL });
        let err = status.first_refusal().unwrap().to_string();
        assert!(err.starts_with("SCHED_FIFO was refused"), "{err}");
        assert!(status.fifo.to_string().contains("out of range"), "{}", status.fifo);
        // Refused settings leave the thread as it was.
        assert_eq!(unsafe { libc::sched_getscheduler(0) }, libc::SCHED_OTHER);
    }
}
