//! What a loop reports of a task after a run: its schedule and its statistics, as one
//! value that serializes (the `serde` feature) for logs and the Python binding.

use crate::stats::TaskStats;
use crate::task::TaskSpec;

/// A task's schedule and statistics.
#[derive(Debug, Clone, Copy)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct TaskReport<'a> {
    pub rate_hz: f64,
    pub period_ns: u64,
    pub offset_ns: u64,
    pub order: i32,
    pub budget_ns: Option<u64>,
    /// The overrun policy's name (as [`PolicyName`](crate::PolicyName) spells it).
    pub policy: &'static str,
    #[cfg_attr(feature = "serde", serde(flatten))]
    pub stats: &'a TaskStats,
}

impl<'a> TaskReport<'a> {
    pub fn new(spec: &TaskSpec, stats: &'a TaskStats) -> Self {
        Self {
            rate_hz: spec.rate.hz(),
            period_ns: spec.rate.nominal_period_ns(),
            offset_ns: spec.offset_ns,
            order: spec.order,
            budget_ns: spec.budget_ns,
            policy: spec.policy.name(),
            stats,
        }
    }
}

/// A distribution as its count, extremes, mean, quantiles (p50, p99, p999), saturated
/// count and histogram (`hist_lo_ns`, `hist_hi_ns`, `hist_count`: one entry per bucket).
#[cfg(feature = "serde")]
impl serde::Serialize for crate::stats::Distribution {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let (mut lo, mut hi, mut n) = (Vec::new(), Vec::new(), Vec::new());
        for (l, h, c) in self.buckets() {
            lo.push(l);
            hi.push(h);
            n.push(c);
        }
        let mut s = serializer.serialize_struct("Distribution", 11)?;
        s.serialize_field("count", &self.count())?;
        s.serialize_field("min", &self.min())?;
        s.serialize_field("p50", &self.quantile(0.5))?;
        s.serialize_field("p99", &self.quantile(0.99))?;
        s.serialize_field("p999", &self.quantile(0.999))?;
        s.serialize_field("max", &self.max())?;
        s.serialize_field("mean", &self.mean())?;
        s.serialize_field("saturated", &self.saturated())?;
        s.serialize_field("hist_lo_ns", &lo)?;
        s.serialize_field("hist_hi_ns", &hi)?;
        s.serialize_field("hist_count", &n)?;
        s.end()
    }
}
