//! The throw-and-catch controller of "Dynamic Regrasping with Asynchronous Vision Feedback using a
//! Minimalist Robotic System": a phase machine over Algorithm 1 and the
//! computed-torque law (eq. 2), fed by encoders and a slow camera.
//!
//! `update(t_ns, measurements)` runs once per control tick (`t_ns` is the loop's clock;
//! plan time is `t_ns` minus the tick at which the throw started, so the references
//! follow the clock, jitter included). Each tick:
//!
//! 1. a camera estimate not seen before is taken: while observing, frames exposed at
//!    least `observe_time` after `reset` are averaged into the start pose `X^O(0)`; after
//!    the release, the frame exposed nearest the planned apex is kept as `X^O(t_apex)`
//!    (frames during the flight are not used, as in the paper);
//! 2. the phase advances: observing until `start_frames` frames are in, planning (a few
//!    samples of Algorithm 1 per tick, the arm held still), throwing (the jaws open
//!    `open_lead` before the release instant), catching (they close `close_lead` before
//!    the apex), holding;
//! 3. the computed-torque law tracks the plan's reference from the encoder readings,
//!    using the controller's model (an identified one on a real robot).
//!
//! The controller never sees the simulator: the grasp `G0` it plans with is the camera's
//! start pose against the forward kinematics of its encoders.

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion};
use regrasp_kinematics::serial_chain::{JointVector, SerialChain};
use regrasp_rtloop::Period;

use super::config::ThrowCatchConfig;
use super::error::{ThrowCatchError, ThrowCatchResult as Result};
use super::joint_plan::{JointPlan, PlanSample};
use super::measurements::{PoseEstimate, ThrowCatchCommand, ThrowCatchMeasurements};
use super::phase::Phase;
use super::planner::{Planner, plan_all};
use super::pose_average::PoseAverage;
use super::refinement::ThrowError;
use super::trajectory::{ThrowCatchTrajectory, TrajectoryInput};
use crate::computed_torque::{ComputedTorque, ComputedTorqueConfig, JointReference, JointState};
use crate::controller::Controller;
use crate::error::{ControlError, measured};

/// Counters and instants a user reads after a throw. Times in ns of the loop's clock,
/// -1 where not reached.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct ThrowCatchDiagnostics {
    /// Start of each phase, indexed by `Phase as usize`.
    #[cfg_attr(feature = "serde", serde(serialize_with = "Phase::serialize_by_name"))]
    pub phase_start_ns: [i64; 6],
    /// The tick at which the throw started (plan time 0).
    pub throw_start_ns: i64,
    /// Planned release and apex instants.
    pub release_ns: i64,
    pub apex_ns: i64,
    /// When the jaws were commanded open and closed.
    pub open_command_ns: i64,
    pub close_command_ns: i64,
    /// Distinct camera frames received, and how many made the start pose.
    pub frames_seen: u32,
    pub start_frames_used: u32,
    /// Ticks on which the law clipped a torque.
    pub saturated_ticks: u32,
    /// Largest |reference - encoder reading| per joint while throwing and catching (rad):
    /// the controller's own view of its tracking.
    #[cfg_attr(feature = "serde", serde(skip))]
    pub max_tracking_error: JointVector,
}

impl Default for ThrowCatchDiagnostics {
    fn default() -> Self {
        Self {
            phase_start_ns: [-1; 6],
            throw_start_ns: -1,
            release_ns: -1,
            apex_ns: -1,
            open_command_ns: -1,
            close_command_ns: -1,
            frames_seen: 0,
            start_frames_used: 0,
            saturated_ticks: 0,
            max_tracking_error: JointVector::zeros(),
        }
    }
}

/// The controller. Construct, `reset`, then `update` each tick.
#[derive(Debug, Clone)]
pub struct ThrowCatchController {
    config: ThrowCatchConfig,
    model: SerialChain,
    law: ComputedTorque,
    plan: JointPlan,
    planner: Option<Planner>,
    phase: Phase,
    started: bool,
    reset_ns: i64,
    previous_ns: Option<i64>,
    reference: PlanSample,
    gripper: f64,
    q_sum: JointVector,
    q_count: usize,
    start: PoseAverage,
    start_estimate: Option<Isometry3<f64>>,
    apex_estimate: Option<PoseEstimate>,
    last_frame_ns: Option<i64>,
    diagnostics: ThrowCatchDiagnostics,
}

fn ns(seconds: f64) -> i64 {
    (seconds * 1e9).round() as i64
}

impl ThrowCatchController {
    /// A controller over `model` (the controller's model of the arm: kinematics for the
    /// planner, H̃, C̃, g̃ for the law). Allocates the plan's storage, once.
    pub fn new(model: SerialChain, config: ThrowCatchConfig) -> Result<Self> {
        let config = config.validated(model.dof())?;
        let g = model.gravity().norm();
        let flight = config.vertical_speed / g.max(1e-12);
        if g.is_nan() || g <= 0.0 || config.close_lead >= flight {
            return Err(ControlError::InvalidConfig {
                name: "close_lead",
                value: config.close_lead,
                requirement: "shorter than the flight to the apex (vertical_speed / gravity); gravity must be on",
            }
            .into());
        }
        let law = ComputedTorque::new(
            model,
            ComputedTorqueConfig {
                kp: config.kp,
                kd: config.kd,
                torque_limit: config.torque_limit,
                compensate_losses: true,
            },
        )?;
        Ok(Self {
            plan: JointPlan::with_capacity(config.plan_capacity(g)),
            config,
            model,
            law,
            planner: None,
            phase: Phase::Observing,
            started: false,
            reset_ns: 0,
            previous_ns: None,
            reference: PlanSample::at_rest(JointVector::zeros()),
            gripper: config.grip_closed,
            q_sum: JointVector::zeros(),
            q_count: 0,
            start: PoseAverage::default(),
            start_estimate: None,
            apex_estimate: None,
            last_frame_ns: None,
            diagnostics: ThrowCatchDiagnostics::default(),
        })
    }

    pub fn model(&self) -> &SerialChain {
        &self.model
    }
    pub fn diagnostics(&self) -> &ThrowCatchDiagnostics {
        &self.diagnostics
    }
    /// The joint reference of the last tick.
    pub fn reference(&self) -> &PlanSample {
        &self.reference
    }
    /// The plan (complete once the phase is past `Planning`).
    pub fn plan(&self) -> &JointPlan {
        &self.plan
    }
    /// The plan being run and its trajectories: from the start of the throw on (also in a
    /// fault after it started), `None` before planning ends.
    pub fn active_plan(&self) -> Option<(&ThrowCatchTrajectory, &JointPlan)> {
        let past_planning = matches!(self.phase, Phase::Throwing | Phase::Catching | Phase::Holding)
            || (self.phase == Phase::Fault && self.diagnostics.throw_start_ns >= 0);
        self.trajectory().filter(|_| past_planning).map(|t| (t, &self.plan))
    }
    /// The planned trajectories, once planning has started.
    pub fn trajectory(&self) -> Option<&ThrowCatchTrajectory> {
        self.planner.as_ref().map(Planner::trajectory)
    }
    /// `X^O(0)`: the camera's start pose (mean of the start frames).
    pub fn start_estimate(&self) -> Option<&Isometry3<f64>> {
        self.start_estimate.as_ref()
    }
    /// `X^O(t_apex)`: the frame exposed nearest the planned apex, once one came.
    pub fn apex_estimate(&self) -> Option<&PoseEstimate> {
        self.apex_estimate.as_ref()
    }

    /// `e_throw` of this throw, once the apex frame came.
    pub fn throw_error(&self) -> Option<ThrowError> {
        let (start, apex, trajectory) = (self.start_estimate?, self.apex_estimate?, self.trajectory()?);
        Some(ThrowError::new(
            &start,
            &apex.pose,
            &trajectory.desired_start(),
            &trajectory.desired_apex(),
            trajectory.frame(),
        ))
    }

    fn check(&self, m: &ThrowCatchMeasurements) -> Result<()> {
        const Q: [&str; 8] = ["q[0]", "q[1]", "q[2]", "q[3]", "q[4]", "q[5]", "q[6]", "q[7]"];
        const QD: [&str; 8] = ["qd[0]", "qd[1]", "qd[2]", "qd[3]", "qd[4]", "qd[5]", "qd[6]", "qd[7]"];
        for i in 0..self.model.dof() {
            measured(Q[i], m.q[i])?;
            measured(QD[i], m.qd[i])?;
        }
        // A faulted controller holds on its encoders alone: a camera that keeps sending
        // NaN must not keep it from commanding the hold.
        if self.phase == Phase::Fault {
            return Ok(());
        }
        if let Some(c) = &m.camera {
            for (name, value) in [
                ("camera.x", c.pose.translation.x),
                ("camera.y", c.pose.translation.y),
                ("camera.z", c.pose.translation.z),
                ("camera.qw", c.pose.rotation.w),
                ("camera.qx", c.pose.rotation.i),
                ("camera.qy", c.pose.rotation.j),
                ("camera.qz", c.pose.rotation.k),
            ] {
                measured(name, value)?;
            }
        }
        Ok(())
    }

    fn enter(&mut self, phase: Phase, t_ns: i64) {
        if self.phase != phase {
            self.phase = phase;
            self.diagnostics.phase_start_ns[phase as usize] = t_ns;
        }
    }

    fn step(&mut self, t_ns: i64, m: &ThrowCatchMeasurements) -> Result<()> {
        if let (Some(frame), false) = (m.camera, self.phase == Phase::Fault) {
            if self.last_frame_ns != Some(frame.t_ns) {
                self.last_frame_ns = Some(frame.t_ns);
                self.diagnostics.frames_seen += 1;
                self.take_frame(&frame);
            }
        }
        let settled = t_ns >= self.reset_ns + ns(self.config.observe_time);
        match self.phase {
            Phase::Observing => {
                if settled {
                    self.q_sum += m.q;
                    self.q_count += 1;
                }
                if self.start.count() >= self.config.start_frames && self.q_count > 0 {
                    self.start_planning(t_ns)?;
                }
            }
            Phase::Planning => {
                let planner = self.planner.as_mut().ok_or(ThrowCatchError::NoPlan { phase: "planning" })?;
                if planner.advance(&self.model, &mut self.plan, self.config.samples_per_tick)? {
                    let trajectory = *planner.trajectory();
                    let d = &mut self.diagnostics;
                    d.throw_start_ns = t_ns;
                    d.release_ns = t_ns + ns(trajectory.release_time());
                    d.apex_ns = t_ns + ns(trajectory.apex_time());
                    self.enter(Phase::Throwing, t_ns);
                }
            }
            Phase::Throwing | Phase::Catching | Phase::Holding | Phase::Fault => {}
        }
        if matches!(self.phase, Phase::Throwing | Phase::Catching | Phase::Holding) {
            self.follow_plan(t_ns);
        }
        if self.phase == Phase::Fault {
            self.reference = PlanSample::at_rest(self.reference.q);
        }
        Ok(())
    }

    fn take_frame(&mut self, frame: &PoseEstimate) {
        match self.phase {
            Phase::Observing => {
                if frame.t_ns >= self.reset_ns + ns(self.config.observe_time) {
                    self.start.push(&frame.pose);
                    self.diagnostics.start_frames_used = self.start.count() as u32;
                }
            }
            Phase::Throwing | Phase::Catching | Phase::Holding => {
                let d = &self.diagnostics;
                if frame.t_ns >= d.release_ns {
                    let better = match &self.apex_estimate {
                        None => true,
                        Some(best) => (frame.t_ns - d.apex_ns).abs() < (best.t_ns - d.apex_ns).abs(),
                    };
                    if better {
                        self.apex_estimate = Some(*frame);
                    }
                }
            }
            Phase::Planning | Phase::Fault => {}
        }
    }

    /// The trajectories this controller would plan for an object at `object_start` held
    /// by the arm at joints `q_start`.
    pub fn trajectory_for(&self, object_start: &Isometry3<f64>, q_start: &JointVector) -> Result<ThrowCatchTrajectory> {
        let (position, rotation) = self.model.forward_kinematics(q_start)?;
        let ee_start = Isometry3::from_parts(
            Translation3::from(position),
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation)),
        );
        let c = &self.config;
        ThrowCatchTrajectory::new(TrajectoryInput {
            object_start: *object_start,
            ee_start,
            release_position: c.release_position,
            vertical_speed: c.vertical_speed,
            throw_duration: c.throw_duration,
            grasp_change: c.grasp_change,
            residual: c.residual,
            gravity: self.model.gravity(),
        })
    }

    /// Plans a throw from `q_start` with the object at `object_start` outside the loop
    /// (allocates its own plan; the controller's state is untouched): a preview of what
    /// the controller would run.
    pub fn preview(
        &self,
        object_start: &Isometry3<f64>,
        q_start: &JointVector,
    ) -> Result<(ThrowCatchTrajectory, JointPlan)> {
        self.model.check_state("q_start", q_start)?;
        let trajectory = self.trajectory_for(object_start, q_start)?;
        let mut plan = JointPlan::with_capacity(self.plan.capacity());
        plan_all(trajectory, self.config.plan_options(), q_start, &self.model, &mut plan)?;
        Ok((trajectory, plan))
    }

    fn start_planning(&mut self, t_ns: i64) -> Result<()> {
        let object_start = self.start.mean().ok_or(ThrowCatchError::NoPlan { phase: "observing" })?;
        let q_start = self.q_sum / self.q_count as f64;
        let trajectory = self.trajectory_for(&object_start, &q_start)?;
        let c = &self.config;
        self.start_estimate = Some(object_start);
        self.planner = Some(Planner::new(trajectory, c.plan_options(), &q_start, &self.model, &mut self.plan)?);
        self.reference = PlanSample::at_rest(q_start);
        self.enter(Phase::Planning, t_ns);
        Ok(())
    }

    fn follow_plan(&mut self, t_ns: i64) {
        let d = self.diagnostics;
        let t = (t_ns - d.throw_start_ns) as f64 * 1e-9;
        self.reference = self.plan.sample_at(t);
        let lead = |s: f64| ns(s);
        if self.phase == Phase::Throwing {
            if t_ns >= d.release_ns - lead(self.config.open_lead) && self.gripper != self.config.grip_open {
                self.gripper = self.config.grip_open;
                self.diagnostics.open_command_ns = t_ns;
            }
            if t_ns >= d.release_ns {
                self.enter(Phase::Catching, t_ns);
            }
        }
        if self.phase == Phase::Catching {
            if t_ns >= d.apex_ns - lead(self.config.close_lead) && self.diagnostics.close_command_ns < 0 {
                self.gripper = self.config.grip_closed;
                self.diagnostics.close_command_ns = t_ns;
            }
            if t_ns >= d.apex_ns {
                self.gripper = self.config.grip_closed;
                self.enter(Phase::Holding, t_ns);
            }
        }
    }
}

impl Controller for ThrowCatchController {
    type Config = ThrowCatchConfig;
    type Measurements = ThrowCatchMeasurements;
    type Command = ThrowCatchCommand;
    type Phase = Phase;
    type Error = ThrowCatchError;

    fn config(&self) -> &ThrowCatchConfig {
        &self.config
    }
    /// Starts a regrasp at `t_ns` from the measured joints, the object in the closed
    /// gripper: hold still and observe.
    fn reset(&mut self, t_ns: i64, m: &ThrowCatchMeasurements) -> Result<()> {
        self.model.check_state("q", &m.q)?;
        self.started = true;
        self.phase = Phase::Observing;
        self.reset_ns = t_ns;
        self.previous_ns = None;
        self.reference = PlanSample::at_rest(m.q);
        self.gripper = self.config.grip_closed;
        self.q_sum = JointVector::zeros();
        self.q_count = 0;
        self.start.clear();
        self.start_estimate = None;
        self.apex_estimate = None;
        self.last_frame_ns = None;
        self.planner = None;
        self.diagnostics = ThrowCatchDiagnostics::default();
        self.diagnostics.phase_start_ns[Phase::Observing as usize] = t_ns;
        Ok(())
    }
    /// One control tick at `t_ns` with this tick's measurements. A bad measurement or a
    /// failed plan is returned as an error once and leaves the controller in `Fault`,
    /// holding its last reference; later ticks keep holding. The references follow the
    /// clock (plan time is `t_ns` minus the throw's start), so `period` is not needed.
    fn update(&mut self, t_ns: i64, _period: Period, m: &ThrowCatchMeasurements) -> Result<ThrowCatchCommand> {
        if let Some(previous) = self.previous_ns {
            if t_ns <= previous {
                return Err(ControlError::NonMonotonicTime { t_ns, previous_ns: previous }.into());
            }
        }
        if !self.started {
            self.reset(t_ns, m)?;
        }
        self.previous_ns = Some(t_ns);
        let stepped = self.check(m).and_then(|()| self.step(t_ns, m));
        if let Err(e) = stepped {
            self.enter(Phase::Fault, t_ns);
            self.reference = PlanSample::at_rest(self.reference.q);
            return Err(e);
        }
        let command = self.law.update(
            &JointState { q: m.q, qd: m.qd },
            &JointReference { q: self.reference.q, qd: self.reference.qd, qdd: self.reference.qdd },
        );
        let command = match command {
            Ok(c) => c,
            Err(e) => {
                self.enter(Phase::Fault, t_ns);
                return Err(e.into());
            }
        };
        if command.saturated != 0 {
            self.diagnostics.saturated_ticks += 1;
        }
        if matches!(self.phase, Phase::Throwing | Phase::Catching) {
            let e = &mut self.diagnostics.max_tracking_error;
            for i in 0..self.model.dof() {
                e[i] = e[i].max((self.reference.q[i] - m.q[i]).abs());
            }
        }
        Ok(ThrowCatchCommand {
            torque: command.torque,
            gripper: self.gripper,
            reference: self.reference,
            saturated: command.saturated,
            phase: self.phase,
        })
    }
    fn phase(&self) -> Phase {
        self.phase
    }
}
