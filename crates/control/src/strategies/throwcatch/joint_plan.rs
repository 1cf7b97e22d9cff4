//! A plan's joint references ([`JointPlan`]): what Algorithm 1 ([`super::Planner`])
//! writes, sample by sample, into storage allocated once, and what the controller and the
//! trajectory's sampling read.

use regrasp_kinematics::serial_chain::JointVector;

/// Joint reference at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSample {
    pub q: JointVector,
    pub qd: JointVector,
    pub qdd: JointVector,
}

impl PlanSample {
    /// At rest at `q`.
    pub fn at_rest(q: JointVector) -> Self {
        Self { q, qd: JointVector::zeros(), qdd: JointVector::zeros() }
    }
}

/// Figures of a finished plan.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct PlanStats {
    /// Largest |planned torque| / limit over joints and samples (controller's model).
    pub max_torque_ratio: f64,
    /// Joint and plan time of that largest ratio.
    pub max_torque_joint: usize,
    pub max_torque_time: f64,
    /// Smallest singular value of the Jacobian on the plan.
    pub min_singular_value: f64,
    /// Largest |q̇_d| (rad/s).
    pub max_joint_speed: f64,
    /// Most IK iterations any sample needed.
    pub max_ik_iterations: usize,
    /// Largest IK residual accepted.
    pub max_ik_residual: f64,
}

impl Default for PlanStats {
    fn default() -> Self {
        Self {
            max_torque_ratio: 0.0,
            max_torque_joint: 0,
            max_torque_time: 0.0,
            min_singular_value: f64::INFINITY,
            max_joint_speed: 0.0,
            max_ik_iterations: 0,
            max_ik_residual: 0.0,
        }
    }
}

/// The joint references of a plan, sampled every `period` from plan time 0.
#[derive(Debug, Clone)]
pub struct JointPlan {
    pub(super) samples: Box<[PlanSample]>,
    pub(super) len: usize,
    pub(super) period: f64,
    pub(super) stats: PlanStats,
}

impl JointPlan {
    /// Storage for `capacity` samples: the one allocation a controller makes.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            samples: vec![PlanSample::at_rest(JointVector::zeros()); capacity].into_boxed_slice(),
            len: 0,
            period: 0.0,
            stats: PlanStats::default(),
        }
    }

    pub fn capacity(&self) -> usize {
        self.samples.len()
    }
    /// Samples written so far.
    pub fn len(&self) -> usize {
        self.len
    }
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    pub fn period(&self) -> f64 {
        self.period
    }
    pub fn samples(&self) -> &[PlanSample] {
        &self.samples[..self.len]
    }
    pub fn stats(&self) -> &PlanStats {
        &self.stats
    }

    /// The reference at plan time `t` (s): linear between samples, the first sample
    /// before 0 and the last one, at rest, after the end.
    pub fn sample_at(&self, t: f64) -> PlanSample {
        if self.len == 0 {
            return PlanSample::at_rest(JointVector::zeros());
        }
        let last = self.len - 1;
        let x = if t.is_finite() { t / self.period } else { 0.0 };
        if x <= 0.0 {
            return self.samples[0];
        }
        if x >= last as f64 {
            return PlanSample::at_rest(self.samples[last].q);
        }
        let k = x.floor() as usize;
        let f = x - k as f64;
        let (a, b) = (&self.samples[k], &self.samples[k + 1]);
        PlanSample { q: a.q.lerp(&b.q, f), qd: a.qd.lerp(&b.qd, f), qdd: a.qdd.lerp(&b.qdd, f) }
    }
}

/// Number of samples a plan of `duration` seconds at `period` takes (both ends included).
pub fn samples_needed(duration: f64, period: f64) -> usize {
    (duration / period - 1e-9).ceil().max(0.0) as usize + 1
}
