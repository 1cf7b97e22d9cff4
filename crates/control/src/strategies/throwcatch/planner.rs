//! Algorithm 1 of "Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic
//! System": the end-effector trajectory turned into joint references at
//! every control period,
//!
//! ```text
//! q_d   = inverse_kinematics(x_d^EE)        (damped least squares from the previous q_d)
//! q̇_d  = J† v_d^EE
//! q̈_d  = J† (a_d^EE - J̇ q̇_d)
//! ```
//!
//! with `J†` the Moore-Penrose pseudo-inverse (SVD) of the tip Jacobian at `q_d`. Each
//! sample is checked before the plan may run: reachable (IK converged within the joint
//! ranges), away from singularities, joint rates within a limit, and torques within a
//! fraction of each motor's limit by the controller's own model.
//!
//! The plan is written into storage allocated once ([`JointPlan::with_capacity`]), and
//! [`Planner::advance`] converts a bounded number of samples per call, so a controller
//! can plan inside its real-time loop, a few samples per tick, without allocating.

use nalgebra::{SMatrix, Vector6};
use regrasp_kinematics::serial_chain::{ChainError, IkOptions, JointVector, MAX_DOF, SerialChain};

use super::error::{ThrowCatchError, ThrowCatchResult};
use super::joint_plan::{JointPlan, PlanSample, PlanStats, samples_needed};
use super::trajectory::ThrowCatchTrajectory;
use crate::dynamics::inverse_dynamics;
use crate::error::{in_range, positive};

/// How the planner samples and what it accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// Time between samples (s): the control period.
    pub period: f64,
    /// Damped-least-squares IK settings (warm-started from the previous sample).
    pub ik: IkOptions,
    /// Smallest singular value of the Jacobian accepted on the plan.
    pub singular_threshold: f64,
    /// Each motor's torque limit (N m).
    pub torque_limit: JointVector,
    /// Fraction (0, 1] of each limit the plan may need by the controller's model; the
    /// rest is left to the feedback.
    pub torque_margin: f64,
    /// Largest joint rate the plan may ask for (rad/s).
    pub max_joint_speed: f64,
}

impl PlanOptions {
    pub fn validated(self, dof: usize) -> crate::Result<Self> {
        in_range("period", self.period, 1e-5, 0.1, "within [1e-5, 0.1] s")?;
        positive("singular_threshold", self.singular_threshold)?;
        in_range("torque_margin", self.torque_margin, 1e-3, 1.0, "within (0, 1]")?;
        positive("max_joint_speed", self.max_joint_speed)?;
        for i in 0..dof {
            positive("torque_limit", self.torque_limit[i])?;
        }
        Ok(self)
    }
}

/// Algorithm 1, run incrementally into a [`JointPlan`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planner {
    trajectory: ThrowCatchTrajectory,
    options: PlanOptions,
    total: usize,
    next: usize,
    q_previous: JointVector,
    stats: PlanStats,
}

impl Planner {
    /// A planner of `trajectory` whose IK starts from `q_start` (the measured joints);
    /// clears `plan`. Fails if `plan` cannot hold the whole trajectory.
    pub fn new(
        trajectory: ThrowCatchTrajectory,
        options: PlanOptions,
        q_start: &JointVector,
        model: &SerialChain,
        plan: &mut JointPlan,
    ) -> ThrowCatchResult<Self> {
        let options = options.validated(model.dof())?;
        model.check_state("q_start", q_start)?;
        let total = samples_needed(trajectory.apex_time(), options.period);
        if total > plan.capacity() {
            return Err(ThrowCatchError::PlanTooLong { needed: total, capacity: plan.capacity() });
        }
        plan.len = 0;
        plan.period = options.period;
        plan.stats = PlanStats::default();
        Ok(Self { trajectory, options, total, next: 0, q_previous: *q_start, stats: PlanStats::default() })
    }

    pub fn trajectory(&self) -> &ThrowCatchTrajectory {
        &self.trajectory
    }
    /// Samples of the whole plan.
    pub fn total(&self) -> usize {
        self.total
    }
    pub fn is_done(&self) -> bool {
        self.next >= self.total
    }

    /// Converts up to `budget` more samples; `Ok(true)` once the plan is complete.
    pub fn advance(&mut self, model: &SerialChain, plan: &mut JointPlan, budget: usize) -> ThrowCatchResult<bool> {
        let end = (self.next + budget).min(self.total);
        while self.next < end {
            let t = self.next as f64 * self.options.period;
            let sample = self.sample(model, t)?;
            plan.samples[self.next] = sample;
            self.q_previous = sample.q;
            self.next += 1;
            plan.len = self.next;
        }
        plan.stats = self.stats;
        Ok(self.is_done())
    }

    /// Lines 3-5 of Algorithm 1 at plan time `t`, with the checks.
    fn sample(&mut self, model: &SerialChain, t: f64) -> ThrowCatchResult<PlanSample> {
        let ee = self.trajectory.end_effector(t);
        let rotation = ee.pose.rotation.to_rotation_matrix().into_inner();
        let ik = model.ik(&ee.pose.translation.vector, Some(&rotation), &self.q_previous, &self.options.ik).map_err(
            |e| match e {
                ChainError::IkNotConverged { residual, .. } => ThrowCatchError::Unreachable { t, residual },
                other => ThrowCatchError::Chain(other),
            },
        )?;
        let q = ik.q;
        let n = model.dof();
        let jac = model.jacobian(&q)?;
        let (pinv, sigma_min) = pseudo_inverse(&jac, n);
        if sigma_min < self.options.singular_threshold {
            return Err(ThrowCatchError::Singular { t, sigma_min, threshold: self.options.singular_threshold });
        }
        let v = Vector6::new(
            ee.linear_velocity.x,
            ee.linear_velocity.y,
            ee.linear_velocity.z,
            ee.angular_velocity.x,
            ee.angular_velocity.y,
            ee.angular_velocity.z,
        );
        let a = Vector6::new(
            ee.linear_acceleration.x,
            ee.linear_acceleration.y,
            ee.linear_acceleration.z,
            ee.angular_acceleration.x,
            ee.angular_acceleration.y,
            ee.angular_acceleration.z,
        );
        let qd: JointVector = pinv * v;
        let drift = model.jacobian_dot_qdot(&q, &qd)?;
        let qdd: JointVector = pinv * (a - drift);
        let torque = inverse_dynamics(model, &q, &qd, &qdd)?;
        let s = &mut self.stats;
        s.min_singular_value = s.min_singular_value.min(sigma_min);
        s.max_ik_iterations = s.max_ik_iterations.max(ik.iterations);
        s.max_ik_residual = s.max_ik_residual.max(ik.residual);
        for i in 0..n {
            let speed = qd[i].abs();
            s.max_joint_speed = s.max_joint_speed.max(speed);
            if speed > self.options.max_joint_speed {
                return Err(ThrowCatchError::SpeedInfeasible {
                    joint: i,
                    t,
                    speed,
                    limit: self.options.max_joint_speed,
                });
            }
            let limit = self.options.torque_limit[i];
            let ratio = torque[i].abs() / limit;
            if ratio > s.max_torque_ratio {
                s.max_torque_ratio = ratio;
                s.max_torque_joint = i;
                s.max_torque_time = t;
            }
            if ratio > self.options.torque_margin {
                return Err(ThrowCatchError::TorqueInfeasible {
                    joint: i,
                    t,
                    torque: torque[i],
                    allowed: self.options.torque_margin * limit,
                });
            }
        }
        Ok(PlanSample { q, qd, qdd })
    }
}

/// Plans the whole trajectory at once (outside a real-time loop).
pub fn plan_all(
    trajectory: ThrowCatchTrajectory,
    options: PlanOptions,
    q_start: &JointVector,
    model: &SerialChain,
    plan: &mut JointPlan,
) -> ThrowCatchResult<()> {
    let mut planner = Planner::new(trajectory, options, q_start, model, plan)?;
    let total = planner.total();
    planner.advance(model, plan, total)?;
    Ok(())
}

/// `J†` (MAX_DOF x 6; rows past `dof` zero) by SVD, and the smallest of the
/// `min(dof, 6)` largest singular values (the chain's own rank).
fn pseudo_inverse(jac: &SMatrix<f64, 6, MAX_DOF>, dof: usize) -> (SMatrix<f64, MAX_DOF, 6>, f64) {
    let svd = jac.svd(true, true);
    let mut sigma = svd.singular_values;
    sigma.as_mut_slice().sort_unstable_by(|a, b| b.total_cmp(a));
    let rank = dof.min(6);
    let sigma_min = sigma[rank - 1];
    let eps = sigma[0] * 1e-12;
    let pinv = svd.pseudo_inverse(eps).unwrap_or_else(|_| SMatrix::zeros());
    (pinv, sigma_min)
}
