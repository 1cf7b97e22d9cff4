//! The [`Period`] of a caller that ticks a controller without a loop's schedule (Python
//! calling `update` itself, or a tick kernel handing the controller its own period).

use crate::task::Period;

/// The period of a caller's ticks: the interval between the times of its calls, each
/// call being a run at its release instant (so `nominal_ns`, `elapsed_ns` and
/// `measured_ns` are equal), and zero on the first call since construction or reset,
/// which has no interval yet.
#[derive(Debug, Default, Clone, Copy)]
pub struct CallPeriod {
    previous_ns: Option<i64>,
}

impl CallPeriod {
    /// The period of a call at `t_ns`; the call becomes the previous one.
    pub fn next(&mut self, t_ns: i64) -> Period {
        let ns = self.previous_ns.map_or(0, |p| u64::try_from(t_ns.saturating_sub(p)).unwrap_or(0));
        self.previous_ns = Some(t_ns);
        Period { nominal_ns: ns, elapsed_ns: ns, measured_ns: ns }
    }

    /// A reset: the next call has no interval.
    pub fn restart(&mut self) {
        self.previous_ns = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_call_has_no_interval_and_the_next_the_gap() {
        let mut p = CallPeriod::default();
        assert_eq!(p.next(5).elapsed_ns, 0);
        assert_eq!(p.next(12).elapsed_ns, 7);
        p.restart();
        assert_eq!(p.next(20).elapsed_ns, 0);
    }
}
