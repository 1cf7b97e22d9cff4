//! The in-hand regrasp controller ("Dynamic In-Hand Regrasping Using a High-Speed Robot
//! Hand and High-Speed Vision"): a phase machine over a joint servo.
//!
//! `update(t, measurements)` runs once per control tick. It integrates references with
//! the *measured* period (`t` minus the previous update's `t`, clamped to half and twice
//! the nominal period; the nominal period on the first tick), so jitter does not bias the
//! velocity-controlled rotation.

use core::f64::consts::FRAC_PI_2;

use nalgebra::{Vector2, Vector4};
use regrasp_rtloop::Period;

use super::config::{CatchTrigger, InHandConfig};
use super::estimator::{AngleEstimator, FrameOutcome, Motion};
use super::estimator_config::Belief;
use super::measurements::{HandJoints, InHandMeasurements, ObjectEstimate};
use super::phase::Phase;
use super::rolling_rate::rolling_rate;
use crate::controller::Controller;
use crate::error::{ControlError, Result, measured};
use crate::joint_servo::JointServo;
use crate::rate_estimator::RateEstimator;

/// The command of one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InHandCommand {
    /// Joint torques (N m), in the order of [`HandJoints`].
    pub torque: HandJoints,
    /// Joint references the servo tracks (rad).
    pub reference: HandJoints,
    pub phase: Phase,
}

/// Counters a user reads after a trial.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct InHandDiagnostics {
    /// Ticks on which eq. 13 was singular for a finger (that finger's reference held).
    pub singular_ticks: u32,
    /// Ticks on which a catch target was out of reach (the previous target kept).
    pub unreachable_ticks: u32,
    /// Ticks spent in `Rotating` without any camera estimate yet.
    pub blind_ticks: u32,
    /// Ticks spent in `Rotating` holding because the newest frame was older than
    /// `max_camera_age_ns`.
    pub stale_ticks: u32,
    /// Time (ns) of the start of each phase, -1 where not reached, indexed by `Phase as usize`.
    #[cfg_attr(feature = "serde", serde(serialize_with = "Phase::serialize_by_name"))]
    pub phase_start_ns: [i64; 6],
    /// Object angle (rad, unwrapped) at the release decision.
    pub release_theta_obj: f64,
    /// Encoder readings replaced by their prediction: each implied a joint rate beyond
    /// `max_joint_rate` (one per joint and tick).
    pub implausible_readings: u32,
    /// Camera frames the estimator dropped: exposed before the oldest tick it holds.
    pub frames_out_of_history: u32,
    /// Ticks spent in `Rotating` holding because the estimator's angle was too uncertain
    /// (its standard deviation beyond `estimator.max_angle_std`).
    pub uncertain_ticks: u32,
}

/// The controller. Construct, `reset`, then `update` each tick.
#[derive(Debug, Clone)]
pub struct InHandController {
    config: InHandConfig,
    servo: JointServo<4>,
    phase: Phase,
    /// Whether `reset` has run (the first update resets when it has not).
    started: bool,
    started_ns: i64,
    previous_ns: Option<i64>,
    previous_q: HandJoints,
    /// Per joint: the last reading refused as implausible, if the previous tick refused one.
    refused_q: [Option<f64>; 4],
    velocity: HandJoints,
    grasp_from: HandJoints,
    grasp_to: HandJoints,
    // Object tracking from the camera.
    last_frame_ns: Option<i64>,
    theta_obj: f64,
    /// The object angle now: `theta_obj` of the newest frame, extrapolated over the
    /// frame's age at the camera's angular rate when `extrapolate_vision` is set.
    theta_now: f64,
    object_rate: RateEstimator<8>,
    object: Vector2<f64>,
    contact_offset_x: Option<f64>,
    catch_x: f64,
    targets: HandJoints,
    /// The cube's state estimate (updated with [`Belief::Estimator`] only).
    estimator: AngleEstimator,
    diagnostics: InHandDiagnostics,
}

impl InHandController {
    pub fn new(config: InHandConfig) -> Result<Self> {
        let config = config.validated()?;
        Ok(Self {
            servo: JointServo::new(config.servo)?,
            config,
            phase: Phase::Grasping,
            started: false,
            started_ns: 0,
            previous_ns: None,
            previous_q: HandJoints::zeros(),
            refused_q: [None; 4],
            velocity: HandJoints::zeros(),
            grasp_from: HandJoints::zeros(),
            grasp_to: HandJoints::zeros(),
            last_frame_ns: None,
            theta_obj: 0.0,
            theta_now: 0.0,
            object_rate: RateEstimator::default(),
            object: Vector2::zeros(),
            contact_offset_x: None,
            catch_x: 0.0,
            targets: HandJoints::zeros(),
            estimator: AngleEstimator::new(config.estimator, config.object_size),
            diagnostics: InHandDiagnostics::default(),
        })
    }

    pub fn diagnostics(&self) -> &InHandDiagnostics {
        &self.diagnostics
    }
    /// The joint references the servo tracks (rad).
    pub fn reference(&self) -> HandJoints {
        *self.servo.reference()
    }
    /// The unwrapped object angle the controller believes now (rad).
    #[allow(clippy::misnamed_getters, reason = "theta_now is the belief about theta_obj, extrapolated")]
    pub fn theta_obj(&self) -> f64 {
        self.theta_now
    }

    /// The state estimator (its belief is the controller's with [`Belief::Estimator`]).
    pub fn estimator(&self) -> &AngleEstimator {
        &self.estimator
    }

    fn check(&self, m: &InHandMeasurements) -> Result<()> {
        for (i, name) in JOINT_NAMES.iter().enumerate() {
            measured(name, m.joints[i])?;
        }
        // A faulted controller holds on its encoders alone: a camera that keeps sending
        // NaN must not keep it from commanding the hold.
        if self.phase == Phase::Fault {
            return Ok(());
        }
        if let Some(c) = m.camera {
            measured("camera.x", c.x)?;
            measured("camera.y", c.y)?;
            measured("camera.theta", c.theta)?;
        }
        Ok(())
    }

    fn enter(&mut self, phase: Phase, t_ns: i64) {
        if self.phase != phase {
            self.phase = phase;
            self.diagnostics.phase_start_ns[phase as usize] = t_ns;
        }
    }

    /// The readings with each implausible one (a joint rate beyond `max_joint_rate` from
    /// the previous tick's angle) replaced by its prediction. A reading within the bound of
    /// the one refused the tick before is a real step (a stuck count caught up): taken, with
    /// `previous_q` moved so that the velocity estimate does not see the jump.
    fn plausible_joints(&mut self, q: &HandJoints, dt: f64) -> HandJoints {
        let mut joints = *q;
        if self.previous_ns.is_none() {
            return joints;
        }
        let max_step = self.config.max_joint_rate * dt;
        for i in 0..4 {
            let refused = self.refused_q[i].take();
            if (q[i] - self.previous_q[i]).abs() <= max_step {
                continue;
            }
            if refused.is_some_and(|r| (q[i] - r).abs() <= max_step) {
                self.previous_q[i] = q[i] - self.velocity[i] * dt;
                continue;
            }
            self.refused_q[i] = Some(q[i]);
            joints[i] = self.previous_q[i] + self.velocity[i] * dt;
            self.diagnostics.implausible_readings = self.diagnostics.implausible_readings.saturating_add(1);
        }
        joints
    }

    fn estimate_velocity(&mut self, q: &HandJoints, dt: f64) {
        let raw = (q - self.previous_q) / dt;
        let tau = 1.0 / (2.0 * core::f64::consts::PI * self.config.velocity_filter_hz);
        let alpha = dt / (dt + tau);
        if self.previous_ns.is_none() {
            self.velocity = HandJoints::zeros();
        } else {
            self.velocity += (raw - self.velocity) * alpha;
        }
        self.previous_q = *q;
    }

    /// Takes a new camera frame: unwraps the angle (known modulo 90 deg) to the branch
    /// nearest the previous estimate.
    fn track(&mut self, frame: &ObjectEstimate) -> bool {
        if self.last_frame_ns == Some(frame.t_ns) {
            return false;
        }
        let quarter = FRAC_PI_2;
        let turns = ((self.theta_obj - frame.theta) / quarter).round();
        self.theta_obj = frame.theta + turns * quarter;
        self.object_rate.push(frame.t_ns as f64 * 1e-9, self.theta_obj);
        self.object = Vector2::new(frame.x, frame.y);
        self.last_frame_ns = Some(frame.t_ns);
        true
    }

    /// The estimator's tick: the motion of the phase (rolling while the fingers hold the
    /// cube, free after the release), then the new frame, if any, at its exposure.
    fn estimate(&mut self, t_ns: i64, dt: f64, joints: &HandJoints, frame: Option<&ObjectEstimate>) {
        let motion = match self.phase {
            Phase::Grasping | Phase::Rotating => Motion::Rolling {
                // Before the first frame the cube's centre, which the kinematics need, is
                // unknown; but the fingers then only press it (grasping) or hold (blind): at rest.
                rate: match self.last_frame_ns {
                    None => Some(0.0),
                    Some(_) => {
                        let fingers = [&self.config.left, &self.config.right];
                        rolling_rate(fingers, joints, &self.velocity, self.estimator.angle(), &self.object)
                    }
                },
            },
            Phase::Holding => Motion::Rolling { rate: Some(0.0) },
            // The release was decided at the previous tick: this one lets the cube go.
            Phase::Releasing
                if self.previous_ns == Some(self.diagnostics.phase_start_ns[Phase::Releasing as usize]) =>
            {
                Motion::Release
            }
            Phase::Releasing | Phase::Catching | Phase::Fault => Motion::Free,
        };
        self.estimator.tick(t_ns, dt, motion);
        if let Some(f) = frame {
            if self.estimator.fuse_frame(f.t_ns, f.theta) == FrameOutcome::OutOfHistory {
                self.diagnostics.frames_out_of_history += 1;
            }
        }
        self.theta_now = self.estimator.angle();
    }

    fn grasp(&mut self, t_ns: i64, dt: f64) {
        let duration = self.config.grasp_duration_ns.max(1) as f64;
        let s = ((t_ns - self.started_ns) as f64 / duration).clamp(0.0, 1.0);
        let target = self.grasp_from + (self.grasp_to - self.grasp_from) * s;
        self.servo.advance_toward(&target, self.config.servo.speed_limit, dt);
        if t_ns - self.started_ns >= self.config.grasp_duration_ns {
            self.enter(Phase::Rotating, t_ns);
        }
    }

    fn rotate(&mut self, t_ns: i64, q: &HandJoints, dt: f64) {
        if self.last_frame_ns.is_none() {
            self.diagnostics.blind_ticks += 1;
            self.servo.hold();
            return;
        }
        if self.config.belief == Belief::Estimator {
            if self.estimator.angle_std() > self.config.estimator.max_angle_std {
                self.diagnostics.uncertain_ticks += 1;
                self.servo.hold();
                return;
            }
        } else if self.last_frame_ns.is_some_and(|f| t_ns - f > self.config.max_camera_age_ns) {
            // Rolling by a stale angle would turn the cube blind: hold until a fresh frame.
            self.diagnostics.stale_ticks += 1;
            self.servo.hold();
            return;
        }
        if self.contact_offset_x.is_none() {
            let tip_x = 0.5
                * (self.config.left.tip_center(&Vector2::new(q[0], q[1]))[0]
                    + self.config.right.tip_center(&Vector2::new(q[2], q[3]))[0]);
            self.contact_offset_x = Some(tip_x - self.object[0]);
        }
        let mut rate = HandJoints::zeros();
        let mut theta_f_max = f64::NEG_INFINITY;
        for (finger, offset) in [(&self.config.left, 0), (&self.config.right, 2)] {
            let qf = Vector2::new(q[offset], q[offset + 1]);
            theta_f_max = theta_f_max.max(finger.theta_f(&qf, self.theta_now));
            match finger.rotate_in_place(&qf, self.theta_now, &self.object, self.config.omega) {
                Ok(x) => {
                    rate[offset] = x[0];
                    rate[offset + 1] = x[1];
                }
                // Near a singularity eq. 13 asks for unbounded rates: hold this finger.
                Err(_) => self.diagnostics.singular_ticks += 1,
            }
        }
        self.servo.advance_by_rate(&rate, self.config.rotate_speed, dt);
        if theta_f_max > self.config.release_theta_f {
            self.diagnostics.release_theta_obj = self.theta_now;
            let c = &self.config;
            self.targets = Vector4::new(c.release_left[0], c.release_left[1], c.release_right_theta1, q[3]);
            self.enter(Phase::Releasing, t_ns);
        }
    }

    fn release(&mut self, t_ns: i64, dt: f64) {
        self.servo.advance_lag(&self.targets, self.config.release_time_constant, dt);
        if self.catch_now() {
            self.enter(Phase::Catching, t_ns);
            // x_init is fixed when the catch starts; only Oy is tracked from then on, so
            // that a cube pushed along x is not chased toward the palm.
            self.catch_x = self.catch_x_now();
            self.aim_catch(self.config.catch_squeeze);
        }
    }

    fn catch_x_now(&self) -> f64 {
        self.object[0] + self.contact_offset_x.unwrap_or(0.0)
    }

    fn catch_now(&self) -> bool {
        match self.config.catch_trigger {
            CatchTrigger::Angle => self.theta_now > self.config.catch_theta_obj,
            CatchTrigger::Predicted => {
                let rate = match self.config.belief {
                    Belief::Camera => self.object_rate.rate().unwrap_or(0.0),
                    Belief::Estimator => self.estimator.rate(),
                }
                .max(0.0);
                let theta_now = self.theta_now;
                if theta_now <= self.config.catch_earliest_theta {
                    return false;
                }
                let mut targets = self.targets;
                self.catch_targets(self.catch_x_now(), self.config.catch_squeeze, &mut targets);
                let travel = self.servo.travel_time(&targets, self.config.catch_speed) + self.config.catch_lead_time;
                // A cube that has nearly stopped short of the target is caught as it is:
                // the tips then push it on to the target (see `catch_squeeze`).
                let turned = match self.config.belief {
                    // The free spin slows by friction over the travel.
                    Belief::Estimator if self.config.estimator.catch_with_friction => {
                        self.estimator.free_spin().angle_after(rate, travel)
                    }
                    Belief::Camera | Belief::Estimator => rate * travel,
                };
                let stalled = turned < STALL_ANGLE;
                stalled || theta_now + turned >= self.config.catch_arrival_theta
            }
        }
    }

    /// Catch targets: tip centres at (x_init, Oy +- (D/2 + r - squeeze)), x_init keeping
    /// the initial contact point relative to the CoG (section 3.3).
    fn aim_catch(&mut self, squeeze: f64) {
        let mut targets = self.targets;
        if !self.catch_targets(self.catch_x, squeeze, &mut targets) {
            self.diagnostics.unreachable_ticks += 1;
        }
        self.targets = targets;
    }

    /// Writes the joint targets of the catch into `targets`, keeping a finger's old ones
    /// where its target is out of reach; false if one was.
    fn catch_targets(&self, x: f64, squeeze: f64, targets: &mut HandJoints) -> bool {
        let half = 0.5 * self.config.object_size - squeeze;
        let mut reachable = true;
        for (finger, index) in [(&self.config.left, 0), (&self.config.right, 2)] {
            let y = self.object[1] + finger.side().sign() * (half + finger.tip_radius());
            match finger.tip_center_ik(&Vector2::new(x, y), finger.side().grasping_elbow()) {
                Ok(qf) => {
                    targets[index] = qf[0];
                    targets[index + 1] = qf[1];
                }
                Err(_) => reachable = false,
            }
        }
        reachable
    }

    fn catch(&mut self, t_ns: i64, dt: f64) {
        self.aim_catch(self.config.catch_squeeze);
        self.servo.advance_toward(&self.targets, self.config.catch_speed, dt);
        if (self.servo.reference() - self.targets).amax() < 1e-9 {
            // From here the object estimate is frozen: press into the hold where it is.
            self.aim_catch(self.config.squeeze);
            self.enter(Phase::Holding, t_ns);
        }
    }
}

/// Angle (rad) the cube would still turn during the catch move below which it counts as
/// stalled for the predicted trigger (1 deg).
const STALL_ANGLE: f64 = 0.017_453_292_519_943_295;

const JOINT_NAMES: [&str; 4] = ["left.theta1", "left.theta2", "right.theta1", "right.theta2"];

impl Controller for InHandController {
    type Config = InHandConfig;
    type Measurements = InHandMeasurements;
    type Command = InHandCommand;
    type Phase = Phase;
    /// The in-hand strategy fails only by the shared checks and the fingers' kinematics.
    type Error = ControlError;

    fn config(&self) -> &InHandConfig {
        &self.config
    }
    /// Starts a regrasp at `t_ns` from the measured joints of a hand that holds the
    /// cube: the grasp references press each tip `squeeze` further toward the centre line.
    fn reset(&mut self, t_ns: i64, m: &InHandMeasurements) -> Result<()> {
        let q = &m.joints;
        for (i, name) in JOINT_NAMES.iter().enumerate() {
            measured(name, q[i])?;
        }
        self.servo.reset(q);
        self.phase = Phase::Grasping;
        self.started = true;
        self.started_ns = t_ns;
        self.previous_ns = None;
        self.previous_q = *q;
        self.refused_q = [None; 4];
        self.velocity = HandJoints::zeros();
        self.last_frame_ns = None;
        self.theta_obj = 0.0;
        self.theta_now = 0.0;
        self.object_rate.clear();
        self.contact_offset_x = None;
        self.estimator.reset(t_ns);
        self.diagnostics = InHandDiagnostics { phase_start_ns: [-1; 6], ..Default::default() };
        self.diagnostics.phase_start_ns[Phase::Grasping as usize] = t_ns;
        self.grasp_from = *q;
        let squeeze = self.config.squeeze;
        let mut to = *q;
        for (finger, offset) in [(&self.config.left, 0), (&self.config.right, 2)] {
            let qf = Vector2::new(q[offset], q[offset + 1]);
            let tip = finger.tip_center(&qf) - Vector2::new(0.0, finger.side().sign() * squeeze);
            let pressed = finger.tip_center_ik(&tip, finger.side().grasping_elbow())?;
            to[offset] = pressed[0];
            to[offset + 1] = pressed[1];
        }
        self.grasp_to = to;
        self.targets = to;
        Ok(())
    }
    /// One control tick at `t_ns` (the loop's clock) with this tick's measurements. The
    /// first update after construction resets at its own instant when `reset` has not run.
    /// Integrates over the measured `dt` (see the module), which is `period.elapsed_ns` in
    /// a loop.
    fn update(&mut self, t_ns: i64, _period: Period, m: &InHandMeasurements) -> Result<InHandCommand> {
        if let Some(previous) = self.previous_ns {
            if t_ns <= previous {
                return Err(ControlError::NonMonotonicTime { t_ns, previous_ns: previous });
            }
        }
        if !self.started {
            self.reset(t_ns, m)?;
        }
        if let Err(e) = self.check(m) {
            self.enter(Phase::Fault, t_ns);
            self.servo.hold();
            self.previous_ns = Some(t_ns);
            return Err(e);
        }
        let nominal = self.config.period_ns as f64 * 1e-9;
        let dt = match self.previous_ns {
            Some(p) => ((t_ns - p) as f64 * 1e-9).clamp(0.5 * nominal, 2.0 * nominal),
            None => nominal,
        };
        let joints = self.plausible_joints(&m.joints, dt);
        self.estimate_velocity(&joints, dt);
        let mut new_frame = None;
        if let (Some(frame), false) = (m.camera, self.phase == Phase::Fault) {
            if self.track(&frame) {
                new_frame = Some(frame);
            }
        }
        if self.config.belief == Belief::Estimator {
            self.estimate(t_ns, dt, &joints, new_frame.as_ref());
            return self.act(t_ns, dt, &joints);
        }
        self.theta_now = self.theta_obj;
        if let (true, Some(frame_ns), Some(rate)) =
            (self.config.extrapolate_vision, self.last_frame_ns, self.object_rate.rate())
        {
            // At the rate the last frames show (not the commanded omega: a heavy cube that
            // lags its fingers would then be released before it turned).
            self.theta_now += rate * (t_ns - frame_ns) as f64 * 1e-9;
        }
        self.act(t_ns, dt, &joints)
    }
    fn phase(&self) -> Phase {
        self.phase
    }
}

impl InHandController {
    /// The phase's step and the servo's torque, from the belief of this tick.
    fn act(&mut self, t_ns: i64, dt: f64, joints: &HandJoints) -> Result<InHandCommand> {
        // The joints as they will be when this command acts (the known loop delay ahead).
        let q = joints + self.velocity * (self.config.delay_compensation_ns as f64 * 1e-9);
        match self.phase {
            Phase::Grasping => self.grasp(t_ns, dt),
            Phase::Rotating => self.rotate(t_ns, &q, dt),
            Phase::Releasing => self.release(t_ns, dt),
            Phase::Catching => self.catch(t_ns, dt),
            Phase::Holding => self.servo.advance_toward(&self.targets, self.config.hold_speed, dt),
            Phase::Fault => self.servo.hold(),
        }
        self.previous_ns = Some(t_ns);
        let torque = self.servo.torque(&q, &self.velocity);
        if let Some(index) = torque.iter().position(|t| !t.is_finite()) {
            // NaN survives the servo's clamp: a safe stop, never a NaN command.
            self.enter(Phase::Fault, t_ns);
            self.servo.hold();
            return Err(ControlError::NonFiniteCommand { name: "torque", index, value: torque[index] });
        }
        Ok(InHandCommand { torque, reference: *self.servo.reference(), phase: self.phase })
    }
}
