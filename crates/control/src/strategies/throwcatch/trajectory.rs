//! `ee_traj` of Algorithm 1: the object's planned trajectory (the throw from rest to the
//! release state, then free flight) and the end effector's, for the throw and for the
//! catch with the desired grasp change.
//!
//! Plan time `t` counts from the start of the throw. With `T` the throw duration and
//! `t_a` the desired flight time to the apex:
//!
//! * `0 <= t <= T`, throwing: the object rides in the closed gripper from rest at its
//!   measured pose `X^O_s` to the release state (release position, the commanded release
//!   velocity and spin, the acceleration of free flight, so that nothing pulls on the
//!   object while the jaws open). Positions are one quintic per world axis, the
//!   orientation a quintic angle about the jaw axis. The end effector follows rigidly:
//!   `X^EE(t) = X^O(t) G0`, `G0` the measured grasp.
//! * `T <= t <= T + t_a`, catching: the jaws are open and the object flies freely; the
//!   end effector leaves the release state on quintics (position per axis, angle about
//!   the jaw axis) and arrives at rest at the catch pose `X^O_d(t_a) G0 Δ` at the apex.
//! * after `T + t_a`: the end effector holds the catch pose.
//!
//! The *desired* object trajectory after release is "Dynamic Regrasping with Asynchronous Vision
//! Feedback using a Minimalist Robotic System"'s `x_d^O(t)` (straight up at
//! the vertical speed, no spin); the *commanded* one is the flight the throw aims at,
//! which differs from it by the refinement's residual (see `refinement`).

use nalgebra::{Isometry3, Translation3, Vector3};

use super::ballistic::{BallisticFlight, BodyState};
use super::error::{ThrowCatchError, ThrowCatchResult};
use super::frame::ThrowFrame;
use super::grasp::GraspChange;
use super::joint_plan::JointPlan;
use super::quintic::{Kinematic, Quintic};
use super::refinement::ThrowResidual;
use crate::error::in_range;

/// How far (m) the object's start may be from the end effector holding it: a gripper's
/// jaws hold it within centimetres; a metre is generous.
pub const MAX_GRASP_OFFSET: f64 = 1.0;

/// What the trajectory is made from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectoryInput {
    /// The object's pose at rest in the gripper before the throw (world; from vision).
    pub object_start: Isometry3<f64>,
    /// The end effector's pose at that moment (world; forward kinematics of the encoders).
    pub ee_start: Isometry3<f64>,
    /// `x_d^O(0)`: the object's position at release (world, m).
    pub release_position: Vector3<f64>,
    /// `v_{O,d}(0)`: its speed straight up at release (m/s).
    pub vertical_speed: f64,
    /// From rest to release (s).
    pub throw_duration: f64,
    pub grasp_change: GraspChange,
    pub residual: ThrowResidual,
    /// World gravity (m/s^2).
    pub gravity: Vector3<f64>,
}

/// The planned object and end-effector trajectories of one throw and catch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrowCatchTrajectory {
    input: TrajectoryInput,
    frame: ThrowFrame,
    /// `G0`: the end effector's pose in the object frame before the throw.
    grasp: Isometry3<f64>,
    desired: BallisticFlight,
    commanded: BallisticFlight,
    apex_time: f64,
    throw_position: [Quintic; 3],
    throw_turn: Quintic,
    catch_position: [Quintic; 3],
    catch_turn: Quintic,
    ee_release: BodyState,
    catch_pose: Isometry3<f64>,
}

impl ThrowCatchTrajectory {
    pub fn new(input: TrajectoryInput) -> ThrowCatchResult<Self> {
        in_range("throw_duration", input.throw_duration, 0.05, 2.0, "within [0.05, 2] s")?;
        in_range("vertical_speed", input.vertical_speed, 1e-3, 10.0, "within (0, 10] m/s")?;
        let grasp_change = input.grasp_change.validated()?;
        let jaw_axis = input.ee_start.rotation * Vector3::y();
        let frame = ThrowFrame::new(&jaw_axis, &input.gravity)?;
        // The object rests in the gripper: a start far from the end effector is no grasp
        // (and, near 1e308 m, would overflow the quintics into NaN targets).
        let offset = (input.object_start.translation.vector - input.ee_start.translation.vector).norm();
        if offset.is_nan() || offset > MAX_GRASP_OFFSET {
            return Err(ThrowCatchError::ObjectNotInGripper { offset, limit: MAX_GRASP_OFFSET });
        }
        let grasp = input.object_start.inverse() * input.ee_start;

        let release = Isometry3::from_parts(Translation3::from(input.release_position), input.object_start.rotation);
        let desired = BallisticFlight::desired(release, input.vertical_speed, frame.y, input.gravity)?;
        let apex_time = desired.apex_time();
        let desired_apex = desired.state(apex_time).pose;
        let r = input.residual;
        let target = desired_apex.translation.vector + frame.to_world(r.x, 0.0, r.z);
        let commanded = BallisticFlight::reaching(release, &target, r.pitch, apex_time, frame.y, input.gravity)?;

        // The throw: the object from rest at its start to the commanded release state.
        let t_throw = input.throw_duration;
        let start = input.object_start.translation.vector;
        let v_release = commanded.velocity();
        let mut throw_position = [Quintic::new(Kinematic::default(), Kinematic::default(), t_throw)?; 3];
        for (i, q) in throw_position.iter_mut().enumerate() {
            *q = Quintic::new(
                Kinematic::new(start[i], 0.0, 0.0),
                Kinematic::new(input.release_position[i], v_release[i], input.gravity[i]),
                t_throw,
            )?;
        }
        let throw_turn = Quintic::new(Kinematic::default(), Kinematic::new(0.0, commanded.spin(), 0.0), t_throw)?;

        // The catch: the end effector from its release state to rest at the catch pose.
        let ee_release =
            object_on_throw(&throw_position, &throw_turn, &frame, &input.object_start, t_throw).carried(&grasp);
        let catch_pose = desired_apex * grasp * grasp_change.transform();
        let mut catch_position = throw_position;
        for (i, q) in catch_position.iter_mut().enumerate() {
            *q = Quintic::new(
                Kinematic::new(
                    ee_release.pose.translation.vector[i],
                    ee_release.linear_velocity[i],
                    ee_release.linear_acceleration[i],
                ),
                Kinematic::new(catch_pose.translation.vector[i], 0.0, 0.0),
                apex_time,
            )?;
        }
        // The catch orientation is the release orientation turned by the grasp change's
        // pitch about the jaw axis (the frame's y axis is the end effector's y axis).
        let catch_turn = Quintic::new(
            Kinematic::new(
                0.0,
                frame.y.dot(&ee_release.angular_velocity),
                frame.y.dot(&ee_release.angular_acceleration),
            ),
            Kinematic::new(grasp_change.pitch, 0.0, 0.0),
            apex_time,
        )?;
        Ok(Self {
            input: TrajectoryInput { grasp_change, ..input },
            frame,
            grasp,
            desired,
            commanded,
            apex_time,
            throw_position,
            throw_turn,
            catch_position,
            catch_turn,
            ee_release,
            catch_pose,
        })
    }

    pub fn input(&self) -> &TrajectoryInput {
        &self.input
    }
    pub fn frame(&self) -> &ThrowFrame {
        &self.frame
    }
    /// `G0`: the end effector's pose in the object frame before the throw.
    pub fn grasp(&self) -> &Isometry3<f64> {
        &self.grasp
    }
    /// `G1 = G0 Δ`: the grasp the catch aims at.
    pub fn desired_grasp(&self) -> Isometry3<f64> {
        self.grasp * self.input.grasp_change.transform()
    }
    /// The desired free flight `x_d^O` (time from release).
    pub fn desired_flight(&self) -> &BallisticFlight {
        &self.desired
    }
    /// The flight the throw aims at, residual included (time from release).
    pub fn commanded_flight(&self) -> &BallisticFlight {
        &self.commanded
    }
    /// Release instant (s of plan time).
    pub fn release_time(&self) -> f64 {
        self.input.throw_duration
    }
    /// Apex instant (s of plan time): release plus the desired flight time.
    pub fn apex_time(&self) -> f64 {
        self.input.throw_duration + self.apex_time
    }
    /// `X_d^O(0)`: the desired object pose at the start (the measured start pose).
    pub fn desired_start(&self) -> Isometry3<f64> {
        self.input.object_start
    }
    /// `X_d^O(t_apex)`: the desired object pose at the apex.
    pub fn desired_apex(&self) -> Isometry3<f64> {
        self.desired.state(self.apex_time).pose
    }
    /// The end effector's pose at the catch.
    pub fn catch_pose(&self) -> &Isometry3<f64> {
        &self.catch_pose
    }

    /// The object's planned state at plan time `t`: the throw, then the commanded flight
    /// up to the apex, then held (at rest) where the commanded flight is at the apex.
    pub fn object_commanded(&self, t: f64) -> BodyState {
        self.object(t, &self.commanded)
    }

    /// The object's desired state: the throw, then `x_d^O`, held at the desired apex.
    pub fn object_desired(&self, t: f64) -> BodyState {
        self.object(t, &self.desired)
    }

    fn object(&self, t: f64, flight: &BallisticFlight) -> BodyState {
        let release = self.release_time();
        if t <= release {
            return object_on_throw(&self.throw_position, &self.throw_turn, &self.frame, &self.input.object_start, t);
        }
        let s = t - release;
        if s >= self.apex_time {
            return BodyState::at_rest(flight.state(self.apex_time).pose);
        }
        flight.state(s)
    }

    /// The end effector's planned state at plan time `t` (pose, twist and acceleration of
    /// the tip frame, world): `x_d^EE, v_d^EE, a_d^EE` of Algorithm 1.
    pub fn end_effector(&self, t: f64) -> BodyState {
        let release = self.release_time();
        if t <= release {
            return self.object_commanded(t).carried(&self.grasp);
        }
        let s = t - release;
        let (mut p, mut v, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        for (i, q) in self.catch_position.iter().enumerate() {
            let k = q.at(s);
            p[i] = k.p;
            v[i] = k.v;
            a[i] = k.a;
        }
        let turn = self.catch_turn.at(s);
        let rotation = self.frame.rotation_about_y(turn.p) * self.ee_release.pose.rotation;
        BodyState {
            pose: Isometry3::from_parts(Translation3::from(p), rotation),
            linear_velocity: v,
            angular_velocity: self.frame.y.into_inner() * turn.v,
            linear_acceleration: a,
            angular_acceleration: self.frame.y.into_inner() * turn.a,
        }
    }
}

/// The object on the throw segment at plan time `t`.
fn object_on_throw(
    position: &[Quintic; 3],
    turn: &Quintic,
    frame: &ThrowFrame,
    start: &Isometry3<f64>,
    t: f64,
) -> BodyState {
    let (mut p, mut v, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for (i, q) in position.iter().enumerate() {
        let k = q.at(t);
        p[i] = k.p;
        v[i] = k.v;
        a[i] = k.a;
    }
    let th = turn.at(t);
    BodyState {
        pose: Isometry3::from_parts(Translation3::from(p), frame.rotation_about_y(th.p) * start.rotation),
        linear_velocity: v,
        angular_velocity: frame.y.into_inner() * th.v,
        linear_acceleration: a,
        angular_acceleration: frame.y.into_inner() * th.a,
    }
}

/// The planned trajectories at one instant of plan time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySample {
    /// Plan time (s) from the start of the throw.
    pub t: f64,
    pub end_effector: BodyState,
    pub object_desired: BodyState,
    pub object_commanded: BodyState,
}

impl ThrowCatchTrajectory {
    /// The trajectories at the instants of `plan`'s samples, for plots and checks
    /// (allocates: not for a control tick).
    pub fn sampled_along(&self, plan: &JointPlan) -> Vec<TrajectorySample> {
        (0..plan.samples().len())
            .map(|k| {
                let t = k as f64 * plan.period();
                TrajectorySample {
                    t,
                    end_effector: self.end_effector(t),
                    object_desired: self.object_desired(t),
                    object_commanded: self.object_commanded(t),
                }
            })
            .collect()
    }
}
