//! The four-finger grasp and regrasp controller ("Regrasping Control by Multi-fingered
//! Robot Hand", Fig. 5 and section 5) at the paper's 2 ms.
//!
//! Each tick:
//! 1. the fingers' kinematics from the encoders; the object's motion from the contacts
//!    in the grasp (eq. 9, [`object_displacement`](super::pose_estimate::object_displacement));
//! 2. the pose PID (eqs. 17-18) gives the object acceleration u1; the object's model
//!    turns it into the resultant T it needs (the linearising compensator, eq. 16:
//!    `T = M_o u1 + h_o`, gravity included);
//! 3. each acting grasp (three fingers) takes its share of T as manipulating forces
//!    (eq. 15) and its grasping parameters u2 (eq. 19) as grasping forces (eq. 12);
//!    during the shift the two grasps' forces add on the shared fingers (Fig. 6);
//! 4. the joints get `J_fᵀ f + g(q)` per finger; the thumb's opposition joint and
//!    fingers out of the grasp hold their angles by a joint servo.
//!
//! The measured grasping parameters of a grasp come from the exact split
//! `F = B_g h_g + B_m h_m` of its fingers' measured forces. During the shift a shared
//! finger's composite force is first decomposed by eq. 22 (section 5.2): less the
//! manipulating forces the controller asked of both grasps, it is written along the unit
//! vectors from its contact to the finger only the initial grasp has (e_14 in the
//! paper's {1,2,4} -> {1,2,3}), to the finger only the final grasp has (e_13) and to the
//! other shared finger (e_12); the first component belongs to the initial grasp, the
//! second to the final one, and the shared pair's is split in the grasps' shares
//! (eqs. 20-21). The directions are independent because the contacts are not coplanar
//! (the reset refuses a hand whose contacts make them singular).
//!
//! In the smooth shift the joining finger approaches the pipe under a gentle force
//! before t0 (see [`FourFingerConfig::approach_time`]), and a finger counts in the
//! object's motion estimate only while its sensor reads a push: a finger moving toward
//! the pipe is not the pipe moving.
//!
//! Where the paper is silent: the compensator's finger side is `M_f(q) J_f⁻¹ a_tip` (the
//! tip moving with the object at u1; `J̇ q̇` left out at these speeds), the joints'
//! damping on the measured velocities and their dry friction fed forward along the
//! reference velocities; velocities come from finite differences through a first-order
//! low-pass.

use nalgebra::{Matrix3, Quaternion, SVector, UnitQuaternion, Vector3, Vector6};
use regrasp_kinematics::grasp::{
    ContactForces, DirectionBasis, PAIRS, ThreeContactGrasp, WeightedGrasp, decompose_along, friction_angle,
};
use regrasp_kinematics::serial_chain::{JointVector, rotation_vector};
use regrasp_rtloop::Period;

use super::config::FourFingerConfig;
use super::error::{FourFingerError, Result};
use super::hand::{FINGER_DOF, FINGERS, FIRST_JOINT, FingerState, FourFingerHand, JOINTS, THUMB_OPPOSITION_JOINT};
use super::measurements::FourFingerMeasurements;
use super::phase::FourFingerPhase;
use super::pose_estimate::object_displacement;
use super::schedule::{approach_end, approach_force, load_shares, minimum_jerk, shares};
use crate::controller::Controller;
use crate::dynamics::{coulomb_sign, torques_from_rest};
use crate::error::{ControlError, measured};

/// Weights of `B_m` (thumb first): each contact carries load in proportion to its
/// grasping force, the thumb opposing both fingers carries twice a finger's.
pub const MANIPULATING_WEIGHTS: [f64; 3] = [2.0, 1.0, 1.0];

/// The joint torques of one tick.
pub type JointTorques = SVector<f64, JOINTS>;

/// What one tick commands, and what it computed on the way (for plots and tests).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourFingerCommand {
    pub torque: JointTorques,
    pub phase: FourFingerPhase,
    /// The estimated object position (m, world) and rotation vector from the reset pose.
    pub object_position: Vector3<f64>,
    pub object_rotation: Vector3<f64>,
    /// Reference grasping parameters of the initial and final grasps (N, pairs in
    /// [`PAIRS`] order of each grasp's fingers).
    pub reference: [Vector3<f64>; 2],
    /// Measured grasping parameters of both grasps (N; zero while a grasp does not act).
    pub measured: [Vector3<f64>; 2],
    /// The force each fingertip is asked to apply to the object (N, world).
    pub tip_force: [Vector3<f64>; FINGERS],
    /// The push of each fingertip on the object as its F/T sensor measures it (N, world;
    /// the reading rotated by the tip's orientation, with the tip's weight added back).
    pub measured_push: [Vector3<f64>; FINGERS],
}

/// The controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourFingerController {
    config: FourFingerConfig,
    hand: FourFingerHand,
    phase: FourFingerPhase,
    started: bool,
    t_start_ns: i64,
    t_prev_ns: i64,
    /// The finger kinematics of the last two ticks, in place (a tick writes its pass over
    /// the older one instead of moving kilobytes by value): `kinematics[current]` is the
    /// latest tick's (the object's motion is integrated from
    /// the change).
    kinematics: [[FingerState; FINGERS]; 2],
    current: usize,
    initial_position: Vector3<f64>,
    initial_rotation: Matrix3<f64>,
    position: Vector3<f64>,
    rotation: Matrix3<f64>,
    velocity: Vector6<f64>,
    q_prev: [f64; JOINTS],
    qd: [f64; JOINTS],
    integral: Vector6<f64>,
    h_integral: [Vector3<f64>; 2],
    hold: [f64; JOINTS],
    last: Option<FourFingerCommand>,
}

fn quat_matrix(q: &[f64; 4]) -> Matrix3<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])).to_rotation_matrix().into_inner()
}

impl FourFingerController {
    /// A controller for the validated `config` on `hand`.
    pub fn new(config: FourFingerConfig, hand: FourFingerHand) -> Result<Self> {
        let config = config.validated()?;
        let r0 = quat_matrix(&config.object_quat);
        Ok(Self {
            config,
            hand,
            phase: FourFingerPhase::Initial,
            started: false,
            t_start_ns: 0,
            t_prev_ns: 0,
            kinematics: [[FingerState::IDLE; FINGERS]; 2],
            current: 0,
            initial_position: Vector3::from(config.object_position),
            initial_rotation: r0,
            position: Vector3::from(config.object_position),
            rotation: r0,
            velocity: Vector6::zeros(),
            q_prev: [0.0; JOINTS],
            qd: [0.0; JOINTS],
            integral: Vector6::zeros(),
            h_integral: [Vector3::zeros(); 2],
            hold: [0.0; JOINTS],
            last: None,
        })
    }

    #[inline]
    pub fn hand(&self) -> &FourFingerHand {
        &self.hand
    }

    /// The last tick's command, if one ran since the reset.
    #[inline]
    pub fn last(&self) -> Option<&FourFingerCommand> {
        self.last.as_ref()
    }

    /// The reference pattern of a grasp of `fingers` at share `s`: `s h_g` on each
    /// thumb-finger pair, none on the finger-finger pair.
    fn reference(&self, fingers: &[usize; 3], s: f64) -> Vector3<f64> {
        let mut h = Vector3::zeros();
        for (k, &(i, j)) in PAIRS.iter().enumerate() {
            if fingers[i] == 0 || fingers[j] == 0 {
                h[k] = s * self.config.grasp_force;
            }
        }
        h
    }

    /// The contact point (from the object origin, world) of a fingertip centred at `tip`:
    /// its centre moved by the tip radius toward the cylinder's axis.
    fn contact(&self, tip: &Vector3<f64>) -> Vector3<f64> {
        self.contact_about(&self.axis(), tip)
    }

    /// The object's axis (world) at the estimated rotation.
    #[inline]
    fn axis(&self) -> Vector3<f64> {
        self.rotation * Vector3::from(self.config.object_axis)
    }

    /// [`contact`](Self::contact) with the object's axis given (computed once a tick).
    #[inline]
    fn contact_about(&self, axis: &Vector3<f64>, tip: &Vector3<f64>) -> Vector3<f64> {
        let rel = tip - self.position;
        let radial = rel - axis * rel.dot(axis);
        let n = radial.norm();
        if n > 0.0 { rel - radial * (self.config.tip_radius / n) } else { rel }
    }

    /// The push of a fingertip on the object (N, world) from its F/T reading
    /// ([`FourFingerMeasurements`]): the reading rotated into the world by the tip's
    /// orientation from the kinematics, plus the tip's weight.
    fn push_on_object(&self, state: &FingerState, reading: &[f64; 3]) -> Vector3<f64> {
        state.rotation() * Vector3::from(*reading) + Vector3::from(self.config.gravity) * self.config.tip_mass
    }

    /// Inward normal at the contact of a fingertip centred at `tip`.
    fn inward_normal(&self, tip: &Vector3<f64>) -> Vector3<f64> {
        self.inward_normal_about(&self.axis(), tip)
    }

    /// [`inward_normal`](Self::inward_normal) with the object's axis given (computed once
    /// for the four fingers).
    #[inline]
    fn inward_normal_about(&self, axis: &Vector3<f64>, tip: &Vector3<f64>) -> Vector3<f64> {
        let rel = tip - self.position;
        -(rel - axis * rel.dot(axis)).normalize()
    }

    fn grasp_of(&self, fingers: &[usize; 3], states: &[FingerState; FINGERS]) -> Result<ThreeContactGrasp> {
        let p = fingers.map(|f| self.contact(states[f].tip()));
        Ok(ThreeContactGrasp::new(p)?)
    }

    /// Every finger's kinematics (and its link transforms for the dynamics) at `q`, written
    /// over the older of the two ticks' kept: returns the index of the buffer written, which
    /// becomes [`current`](Self::current) once the tick uses it as the latest.
    fn pass(&mut self, q: &[f64; JOINTS]) -> Result<usize> {
        let now = 1 - self.current;
        for (f, state) in self.kinematics[now].iter_mut().enumerate() {
            self.hand.finger_state_into(f, q, state)?;
        }
        Ok(now)
    }

    /// Every finger's tip centre (m, world) in kinematics buffer `now`.
    fn tips(&self, now: usize) -> [Vector3<f64>; FINGERS] {
        self.kinematics[now].map(|s| *s.tip())
    }

    /// The object's weight-support resultant at rest with the commanded grasp of
    /// `fingers`: every contact's force must lie in its friction cone (eq. 10).
    fn check_friction_cone(&self, fingers: &[usize; 3], states: &[FingerState; FINGERS]) -> Result<()> {
        let g = self.grasp_of(fingers, states)?;
        let t = Vector6::new(
            -self.config.object_mass * self.config.gravity[0],
            -self.config.object_mass * self.config.gravity[1],
            -self.config.object_mass * self.config.gravity[2],
            0.0,
            0.0,
            0.0,
        );
        let f = g.grasping_forces(&self.reference(fingers, 1.0)) + g.manipulating_forces(&MANIPULATING_WEIGHTS, &t)?;
        let limit = self.config.friction.atan();
        for (k, &finger) in fingers.iter().enumerate() {
            let fk = f.fixed_rows::<3>(3 * k).into_owned();
            let angle = friction_angle(&fk, &self.inward_normal(states[finger].tip()))?;
            if angle.is_nan() || angle > limit {
                return Err(FourFingerError::OutsideFrictionCone { finger: finger + 1, angle, limit });
            }
        }
        Ok(())
    }

    fn check_measurements(m: &FourFingerMeasurements) -> Result<()> {
        for &q in &m.joints {
            measured("joints", q)?;
        }
        for f in &m.tip_forces {
            for &v in f {
                measured("tip_forces", v)?;
            }
        }
        Ok(())
    }

    /// The fingers the initial grasp alone has, the final grasp alone has, and the two
    /// both have (a regrasp hands over one finger).
    fn roles(c: &FourFingerConfig) -> (usize, usize, [usize; 2]) {
        let (a, b) = (c.initial_fingers, c.final_fingers);
        let only_a = a.iter().copied().find(|f| !b.contains(f)).unwrap_or(a[2]);
        let only_b = b.iter().copied().find(|f| !a.contains(f)).unwrap_or(b[2]);
        let mut shared = [0; 2];
        let mut n = 0;
        for &f in &a {
            if b.contains(&f) && n < 2 {
                shared[n] = f;
                n += 1;
            }
        }
        (only_a, only_b, shared)
    }

    /// Eq. 22 for the shared finger `f`: the unit vectors from its contact to the
    /// initial-only finger's, the final-only finger's and the other shared finger's.
    fn eq22_directions(contacts: &[Vector3<f64>; FINGERS], c: &FourFingerConfig, f: usize) -> [Vector3<f64>; 3] {
        let (only_a, only_b, shared) = Self::roles(c);
        let partner = if shared[0] == f { shared[1] } else { shared[0] };
        [only_a, only_b, partner].map(|g| contacts[g] - contacts[f])
    }
}

/// Which grasps act on a tick, and the joining finger's approach push.
#[derive(Debug, Clone, Copy)]
struct Acting {
    /// The shares `s_a`, `s_b` of the initial and final grasps (eqs. 20-21).
    share: [f64; 2],
    /// The fingers of the initial and final grasps.
    sets: [[usize; 3]; 2],
    /// Whether each grasp acts (its share is positive).
    acting: [bool; 2],
    /// The fingers of the acting grasps.
    in_grasp: [bool; FINGERS],
    /// The finger that joins the grasp, its approach push (N) and that push's force on the
    /// object (N, world; zero while it does not push).
    joining: usize,
    push: f64,
    push_force: Vector3<f64>,
}

/// What the pose control asks of the grasps (eqs. 16-18).
#[derive(Debug, Clone, Copy)]
struct PoseDemand {
    /// The object acceleration u1 (linear, angular).
    u1: Vector6<f64>,
    /// The lift's reference velocity (m/s, world).
    vel_d: Vector3<f64>,
    /// The resultant the acting grasps apply to the object (eq. 16, less the push).
    resultant: Vector6<f64>,
    /// The estimated rotation from the reset pose, as a rotation vector (the command's).
    rotation: Vector3<f64>,
}

/// The acting grasps' commanded forces (eqs. 12, 15, 19).
#[derive(Debug, Clone, Copy)]
struct GraspForces {
    /// Each finger's contact in the grasp (from the object origin, world), once for both
    /// grasps during the shift.
    contacts: [Vector3<f64>; FINGERS],
    /// The reference grasping parameters of both grasps at their shares.
    reference: [Vector3<f64>; 2],
    /// The commanded contact forces and their manipulating part (zero for a grasp that
    /// does not act).
    commanded: [ContactForces; 2],
    manipulating: [ContactForces; 2],
    grasps: [Option<WeightedGrasp>; 2],
}

/// The phase the acting grasps make.
fn phase_of(acting: [bool; 2]) -> FourFingerPhase {
    match (acting[0], acting[1]) {
        (true, true) => FourFingerPhase::Shifting,
        (false, true) => FourFingerPhase::Final,
        _ => FourFingerPhase::Initial,
    }
}

/// Eq. 22's directions (e_14, e_13, e_12) of a shared finger, factorised, and their unit
/// vectors: the same for both grasps on a tick, so made once a tick per finger.
#[derive(Debug, Clone, Copy)]
struct Eq22Basis {
    basis: DirectionBasis,
    unit: [Vector3<f64>; 3],
}

impl Eq22Basis {
    fn new(e: &[Vector3<f64>; 3]) -> Result<Self> {
        Ok(Self { basis: DirectionBasis::new(e)?, unit: e.map(|d| d.normalize()) })
    }
}

/// Eq. 22 (section 5.2): grasp `k`'s (0 the initial, 1 the final) part of the grasping
/// force `grasping` of a finger both grasps share, written along its directions `e`
/// (e_14, e_13, e_12): the component along its own direction and its `share` of the
/// shared pair's.
fn eq22_part(k: usize, grasping: &Vector3<f64>, e: &Eq22Basis, share: f64) -> Result<Vector3<f64>> {
    let abc = e.basis.components(grasping)?;
    let unit = &e.unit;
    let alone = if k == 0 { unit[0] * abc[0] } else { unit[1] * abc[1] };
    Ok(alone + unit[2] * (abc[2] * share))
}

/// The stages of a tick, in their order.
impl FourFingerController {
    /// The joint velocities: finite differences through a first-order low-pass of time
    /// constant `velocity_time_constant`. Returns the filter's gain this tick, which the
    /// object's velocity estimate shares.
    fn filter_velocities(&mut self, joints: &[f64; JOINTS], dt: f64) -> f64 {
        let alpha = if dt > 0.0 { dt / (self.config.velocity_time_constant + dt) } else { 0.0 };
        for (j, &q) in joints.iter().enumerate() {
            if dt > 0.0 {
                let raw = (q - self.q_prev[j]) / dt;
                self.qd[j] += alpha * (raw - self.qd[j]);
            }
        }
        self.q_prev = *joints;
        alpha
    }

    /// Which grasps act at `t` (their shares, eqs. 20-21) and the phase they make, and the
    /// joining finger's approach push, fading as the final grasp's share grows.
    fn acting_grasps(&mut self, t: f64, tips: &[Vector3<f64>; FINGERS], joints: &[f64; JOINTS]) -> Acting {
        let (sa, sb) = shares(&self.config, t);
        let sets = [self.config.initial_fingers, self.config.final_fingers];
        let acting = [sa > 0.0, sb > 0.0];
        self.enter(phase_of(acting), joints);
        let c = &self.config;
        let mut in_grasp = [false; FINGERS];
        for (s, set) in sets.iter().enumerate() {
            if acting[s] {
                for &f in set {
                    in_grasp[f] = true;
                }
            }
        }
        let (_, joining, _) = Self::roles(c);
        let push = match approach_end(c) {
            Some(start) => approach_force(c, start, t) * (1.0 - sb),
            None => 0.0,
        };
        let push_force = if push > 0.0 { self.inward_normal(&tips[joining]) * push } else { Vector3::zeros() };
        Acting { share: [sa, sb], sets, acting, in_grasp, joining, push, push_force }
    }

    /// Moves the phase machine to `phase`; entering the final grasp, a finger leaving the
    /// grasp is held where it is.
    fn enter(&mut self, phase: FourFingerPhase, joints: &[f64; JOINTS]) {
        if phase == self.phase {
            return;
        }
        if phase == FourFingerPhase::Final {
            let c = &self.config;
            for &f in &c.initial_fingers {
                if !c.final_fingers.contains(&f) {
                    for k in 0..FINGER_DOF[f] {
                        self.hold[FIRST_JOINT[f] + k] = joints[FIRST_JOINT[f] + k];
                    }
                }
            }
        }
        self.phase = phase;
    }

    /// Each fingertip's push on the object as its sensor measures it, and whether it
    /// presses on the pipe (at least `contact_force_threshold` along the inward normal):
    /// the contacts the motion estimate may use.
    fn pushes(
        &self,
        states: &[FingerState; FINGERS],
        m: &FourFingerMeasurements,
    ) -> ([Vector3<f64>; FINGERS], [bool; FINGERS]) {
        let mut pressing = [false; FINGERS];
        let mut measured_push = [Vector3::zeros(); FINGERS];
        let axis = self.axis();
        for f in 0..FINGERS {
            measured_push[f] = self.push_on_object(&states[f], &m.tip_forces[f]);
            let normal = self.inward_normal_about(&axis, states[f].tip());
            pressing[f] = measured_push[f].dot(&normal) >= self.config.contact_force_threshold;
        }
        (measured_push, pressing)
    }

    /// Eq. 9: the object's displacement from the motion since the previous tick of the
    /// contacts in the grasp that press on it, integrated into the pose estimate; its
    /// velocity through the joints' low-pass (gain `alpha`). The tick's kinematics are in
    /// buffer `now`, the previous tick's in `current`; `now` becomes the current.
    fn estimate_motion(&mut self, now: usize, acting: &Acting, pressing: &[bool; FINGERS], dt: f64, alpha: f64) {
        {
            // The reset wrote the first previous tick's kinematics.
            let (states, prev) = (&self.kinematics[now], &self.kinematics[self.current]);
            let (mut contacts, mut moves, mut n) = ([Vector3::zeros(); 4], [Vector3::zeros(); 4], 0);
            let axis = self.axis();
            for f in 0..FINGERS {
                if acting.in_grasp[f] && pressing[f] {
                    let contact = self.contact_about(&axis, prev[f].tip());
                    let offset = contact - (prev[f].tip() - self.position);
                    let dq = states[f].q - prev[f].q;
                    let j = prev[f].jacobian();
                    let dp = j.fixed_rows::<3>(0) * dq;
                    let dw = j.fixed_rows::<3>(3) * dq;
                    contacts[n] = contact;
                    moves[n] = dp + dw.cross(&offset);
                    n += 1;
                }
            }
            if let Some(d) = object_displacement(&contacts, &moves, n) {
                let dp = d.fixed_rows::<3>(0).into_owned();
                let dth = d.fixed_rows::<3>(3).into_owned();
                self.position += dp;
                self.rotation = nalgebra::Rotation3::new(dth).into_inner() * self.rotation;
                if dt > 0.0 {
                    self.velocity += (d / dt - self.velocity) * alpha;
                }
            }
        }
        self.current = now;
    }

    /// Eqs. 16-18: the pose PID (eqs. 17-18) about the lift's minimum-jerk reference gives
    /// the object acceleration u1; the object's model turns it into the resultant the
    /// grasps apply (the linearising compensator, eq. 16: `T = M_o u1 + h_o`, gravity
    /// included), less the joining finger's push, which they balance as well.
    fn pose_control(&mut self, t: f64, dt: f64, tips: &[Vector3<f64>; FINGERS], acting: &Acting) -> PoseDemand {
        let c = &self.config;
        let dir = Vector3::from(c.lift_direction);
        let (s, ds, dds) = minimum_jerk(t, c.lift_start, c.lift_duration);
        let pos_d = self.initial_position + dir * (c.lift_height * s);
        let vel_d = dir * (c.lift_height * ds);
        let acc_d = dir * (c.lift_height * dds);
        let ep = pos_d - self.position;
        let turn = self.initial_rotation * self.rotation.transpose();
        let er = rotation_vector(&turn);
        // The rotation from the reset pose is the inverse turn: the same figures negated
        // (rotation_vector's arithmetic is antisymmetric) but near a half turn, where its
        // other branch computes it afresh.
        let rotation = if (turn.trace() - 1.0) * 0.5 >= -0.99 && er.iter().all(|v| v.is_finite()) {
            -er
        } else {
            rotation_vector(&turn.transpose())
        };
        let e = Vector6::new(ep.x, ep.y, ep.z, er.x, er.y, er.z);
        let ed = Vector6::new(vel_d.x, vel_d.y, vel_d.z, 0.0, 0.0, 0.0) - self.velocity;
        self.integral += e * dt;
        let u1 = Vector6::new(acc_d.x, acc_d.y, acc_d.z, 0.0, 0.0, 0.0) + e * c.kp + self.integral * c.ki + ed * c.kd;
        let g = Vector3::from(c.gravity);
        let force = (u1.fixed_rows::<3>(0) - g) * c.object_mass;
        let inertia_body = Matrix3::from_diagonal(&Vector3::from(c.object_inertia));
        let inertia = self.rotation * inertia_body * self.rotation.transpose();
        let w = self.velocity.fixed_rows::<3>(3).into_owned();
        let moment = inertia * u1.fixed_rows::<3>(3) + w.cross(&(inertia * w));
        let mut resultant = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
        let push = acting.push_force;
        let push_moment = self.contact(&tips[acting.joining]).cross(&push);
        resultant -= Vector6::new(push.x, push.y, push.z, push_moment.x, push_moment.y, push_moment.z);
        PoseDemand { u1, vel_d, resultant, rotation }
    }

    /// Eqs. 12, 15, 19: each acting grasp's commanded contact forces, the grasping forces
    /// (eq. 12) of its grasping parameters u2 (eq. 19: the reference pattern at the grasp's
    /// share, with the integral's correction) plus its load share of the resultant as
    /// manipulating forces (eq. 15).
    fn grasp_forces(
        &self,
        states: &[FingerState; FINGERS],
        acting: &Acting,
        resultant: &Vector6<f64>,
    ) -> Result<GraspForces> {
        let c = &self.config;
        let (la, lb) = load_shares(acting.share[0], acting.share[1]);
        let load = [la, lb];
        let mut forces = GraspForces {
            contacts: [Vector3::zeros(); FINGERS],
            reference: [Vector3::zeros(); 2],
            commanded: [ContactForces::zeros(); 2],
            manipulating: [ContactForces::zeros(); 2],
            grasps: [None, None],
        };
        let axis = self.axis();
        for (f, state) in states.iter().enumerate() {
            if acting.in_grasp[f] {
                forces.contacts[f] = self.contact_about(&axis, state.tip());
            }
        }
        for (k, load) in load.into_iter().enumerate() {
            forces.reference[k] = self.reference(&acting.sets[k], acting.share[k]);
            if !acting.acting[k] {
                continue;
            }
            let grasp = ThreeContactGrasp::new(acting.sets[k].map(|f| forces.contacts[f]))?;
            let grasp = WeightedGrasp::new(&grasp, &MANIPULATING_WEIGHTS)?;
            // The integral's correction scales with the grasp's share, so that it comes
            // and goes with the grasp instead of stepping at t0 and t_f.
            let u2 = (forces.reference[k] + self.h_integral[k] * (c.kf * acting.share[k])).map(|v| v.max(0.0));
            let fm = grasp.manipulating_forces(&(*resultant * load))?;
            forces.commanded[k] = grasp.grasping_forces(&u2) + fm;
            forces.manipulating[k] = fm;
            forces.grasps[k] = Some(grasp);
        }
        Ok(forces)
    }

    /// The measured grasping parameters of each acting grasp (the split `B_g h_g + B_m h_m`
    /// of its fingers' measured forces), and the integral of their error that eq. 19's
    /// correction uses (kept within one `h_g`; cleared while the grasp does not act).
    fn measured_grasping(
        &mut self,
        acting: &Acting,
        forces: &GraspForces,
        pushes: &[Vector3<f64>; FINGERS],
        dt: f64,
    ) -> Result<[Vector3<f64>; 2]> {
        let (grasp_force, kf) = (self.config.grasp_force, self.config.kf);
        let mut measured_h = [Vector3::zeros(); 2];
        let mut eq22 = [None; FINGERS];
        for (k, measured) in measured_h.iter_mut().enumerate() {
            let Some(grasp) = &forces.grasps[k] else {
                self.h_integral[k] = Vector3::zeros();
                continue;
            };
            let fk = Self::measured_forces(k, acting, forces, pushes, &self.config, &mut eq22)?;
            let (h, _) = grasp.decompose(&fk)?;
            *measured = h;
            for p in 0..3 {
                if forces.reference[k][p] > 0.0 && kf > 0.0 {
                    let bound = grasp_force / kf;
                    self.h_integral[k][p] =
                        (self.h_integral[k][p] + (forces.reference[k][p] - h[p]) * dt).clamp(-bound, bound);
                }
            }
        }
        Ok(measured_h)
    }

    /// The forces grasp `k`'s fingers apply to the object, from their sensors: the joining
    /// finger's approach push taken out, and of a finger both acting grasps share only
    /// this grasp's part (eq. 22, [`eq22_part`]) beside its own manipulating force. `eq22`
    /// keeps each shared finger's directions once made, for the other grasp.
    fn measured_forces(
        k: usize,
        acting: &Acting,
        forces: &GraspForces,
        pushes: &[Vector3<f64>; FINGERS],
        c: &FourFingerConfig,
        eq22: &mut [Option<Eq22Basis>; FINGERS],
    ) -> Result<ContactForces> {
        let other = 1 - k;
        let mut fk = ContactForces::zeros();
        for (slot, &f) in acting.sets[k].iter().enumerate() {
            let mut mine = pushes[f];
            if f == acting.joining {
                mine -= acting.push_force;
            }
            if acting.acting[other] {
                if let Some(o) = acting.sets[other].iter().position(|&x| x == f) {
                    // Eq. 22: the shared finger's grasping part along e_14, e_13, e_12.
                    let own = forces.manipulating[k].fixed_rows::<3>(3 * slot).into_owned();
                    let grasping = mine - own - forces.manipulating[other].fixed_rows::<3>(3 * o);
                    let e = match eq22[f] {
                        Some(e) => e,
                        None => *eq22[f].insert(Eq22Basis::new(&Self::eq22_directions(&forces.contacts, c, f))?),
                    };
                    mine = eq22_part(k, &grasping, &e, acting.share[k])? + own;
                }
            }
            fk.fixed_rows_mut::<3>(3 * slot).copy_from(&mine);
        }
        Ok(fk)
    }

    /// The force each fingertip is asked to apply: the acting grasps' commanded forces,
    /// added on the fingers both share during the shift (Fig. 6), and the joining finger's
    /// approach push.
    fn tip_forces(acting: &Acting, commanded: &[ContactForces; 2]) -> [Vector3<f64>; FINGERS] {
        let mut tip_force = [Vector3::zeros(); FINGERS];
        tip_force[acting.joining] += acting.push_force;
        for (k, commanded) in commanded.iter().enumerate() {
            if acting.acting[k] {
                for (slot, &f) in acting.sets[k].iter().enumerate() {
                    tip_force[f] += commanded.fixed_rows::<3>(3 * slot);
                }
            }
        }
        tip_force
    }

    /// The joint torques, clamped to the torque limit: a finger in the grasp gets
    /// `J_fᵀ f + g(q)` with the compensator, friction and damping
    /// ([`grasp_torques`](Self::grasp_torques)); the approaching finger is pushed toward
    /// the pipe, damped; fingers out of the grasp and the thumb's opposition joint hold
    /// their angles by a joint servo.
    fn joint_torques(
        &self,
        states: &[FingerState; FINGERS],
        joints: &[f64; JOINTS],
        acting: &Acting,
        demand: &PoseDemand,
        tip_force: &[Vector3<f64>; FINGERS],
    ) -> Result<JointTorques> {
        let c = &self.config;
        let mut torque = JointTorques::zeros();
        for f in 0..FINGERS {
            let in_grasp = acting.in_grasp[f];
            let (gravity, jt) = self.grasp_torques(f, &states[f], in_grasp, demand, &tip_force[f])?;
            // The approaching finger is pushed toward the pipe, damped, not held.
            let approaching = f == acting.joining && !in_grasp && acting.push > 0.0;
            for k in 0..FINGER_DOF[f] {
                let j = FIRST_JOINT[f] + k;
                let servo = if approaching {
                    jt[k] - c.approach_damping * self.qd[j]
                } else {
                    c.joint_kp * (self.hold[j] - joints[j]) - c.joint_kd * self.qd[j]
                };
                let held = !in_grasp || (f == 0 && k == THUMB_OPPOSITION_JOINT);
                let tau = gravity[k] + if held { servo } else { jt[k] };
                if !tau.is_finite() {
                    return Err(ControlError::NonFiniteCommand { name: "torque", index: j, value: tau }.into());
                }
                torque[j] = tau.clamp(-c.torque_limit, c.torque_limit);
            }
        }
        Ok(torque)
    }

    /// Finger `f`'s gravity torques `g(q)`, and `J_fᵀ f` for its tip force `tip_force`
    /// with, in the grasp, the finger side of the compensator (eq. 1 in eq. 16: `M_f qdd`
    /// for the joint accelerations that move the tip with the object at u1), the joints'
    /// dry friction fed forward along the reference motion and their damping.
    fn grasp_torques(
        &self,
        f: usize,
        state: &FingerState,
        in_grasp: bool,
        demand: &PoseDemand,
        tip_force: &Vector3<f64>,
    ) -> Result<(JointVector, JointVector)> {
        let chain = self.hand.chain(f);
        let mut jt = state.jacobian().fixed_rows::<3>(0).transpose() * tip_force;
        // The joint accelerations that move the tip with the object at u1 (zero out of the grasp).
        let mut qdd = JointVector::zeros();
        let first = if f == 0 { 1 } else { 0 };
        let jf_inverse =
            if in_grasp { state.jacobian().fixed_view::<3, 3>(0, first).into_owned().try_inverse() } else { None };
        if let Some(inverse) = &jf_inverse {
            let (u1_lin, u1_ang) =
                (demand.u1.fixed_rows::<3>(0).into_owned(), demand.u1.fixed_rows::<3>(3).into_owned());
            let a_tip = u1_lin + u1_ang.cross(&(state.tip() - self.position));
            let qdd3 = inverse * a_tip;
            for k in 0..3 {
                qdd[first + k] = qdd3[k];
            }
        }
        // g(q) and M_f qdd from one pass over the finger's links.
        let (gravity, inertial) = torques_from_rest(chain, state.transforms(), &qdd).map_err(ControlError::from)?;
        if in_grasp {
            jt += inertial;
            // Dry friction fed forward along the reference motion's joint velocities
            // (feedback on the measured velocities would chatter at rest).
            if let Some(inverse) = &jf_inverse {
                let qd3 = inverse * demand.vel_d;
                for k in 0..3 {
                    jt[first + k] += chain.links()[first + k].joint.friction * coulomb_sign(qd3[k]);
                }
            }
            for (k, link) in chain.links().iter().enumerate() {
                jt[k] += link.joint.damping * self.qd[FIRST_JOINT[f] + k];
            }
        }
        Ok((gravity, jt))
    }
}

impl Controller for FourFingerController {
    type Config = FourFingerConfig;
    type Measurements = FourFingerMeasurements;
    type Command = FourFingerCommand;
    type Phase = FourFingerPhase;
    type Error = FourFingerError;

    fn config(&self) -> &FourFingerConfig {
        &self.config
    }
    /// Starts at `t_ns` with the object at the config's pose, held by the initial
    /// fingers; errors when a grasp would start outside its friction cone.
    fn reset(&mut self, t_ns: i64, m: &FourFingerMeasurements) -> Result<()> {
        Self::check_measurements(m)?;
        self.current = self.pass(&m.joints)?;
        self.position = self.initial_position;
        self.rotation = self.initial_rotation;
        let states = &self.kinematics[self.current];
        self.check_friction_cone(&self.config.initial_fingers, states)?;
        if self.config.mode != super::config::RegraspMode::Hold {
            self.check_friction_cone(&self.config.final_fingers, states)?;
            // Eq. 22 must be solvable for both shared fingers at the planned contacts.
            let contacts = [0, 1, 2, 3].map(|f| self.contact(states[f].tip()));
            for f in Self::roles(&self.config).2 {
                let e = Self::eq22_directions(&contacts, &self.config, f);
                decompose_along(&Vector3::zeros(), &e)?;
            }
        }
        self.phase = FourFingerPhase::Initial;
        self.started = true;
        self.t_start_ns = t_ns;
        self.t_prev_ns = t_ns;
        self.velocity = Vector6::zeros();
        self.q_prev = m.joints;
        self.qd = [0.0; JOINTS];
        self.integral = Vector6::zeros();
        self.h_integral = [Vector3::zeros(); 2];
        self.hold = m.joints;
        self.last = None;
        Ok(())
    }
    /// One tick (see the module): the first after construction resets there.
    fn update(&mut self, t_ns: i64, _period: Period, m: &FourFingerMeasurements) -> Result<FourFingerCommand> {
        if !self.started {
            self.reset(t_ns, m)?;
        } else if t_ns < self.t_prev_ns || (t_ns == self.t_prev_ns && self.last.is_some()) {
            // The first tick after a reset may come at the reset's instant.
            return Err(ControlError::NonMonotonicTime { t_ns, previous_ns: self.t_prev_ns }.into());
        }
        Self::check_measurements(m)?;
        let dt = if t_ns > self.t_prev_ns { (t_ns - self.t_prev_ns) as f64 * 1e-9 } else { 0.0 };
        let t = (t_ns - self.t_start_ns) as f64 * 1e-9;
        let now = self.pass(&m.joints)?;
        let tips = self.tips(now);
        let alpha = self.filter_velocities(&m.joints, dt);
        let acting = self.acting_grasps(t, &tips, &m.joints);
        let (measured_push, pressing) = self.pushes(&self.kinematics[now], m);
        self.estimate_motion(now, &acting, &pressing, dt, alpha);
        let demand = self.pose_control(t, dt, &tips, &acting);
        let forces = self.grasp_forces(&self.kinematics[now], &acting, &demand.resultant)?;
        let measured = self.measured_grasping(&acting, &forces, &measured_push, dt)?;
        let tip_force = Self::tip_forces(&acting, &forces.commanded);
        let torque = self.joint_torques(&self.kinematics[now], &m.joints, &acting, &demand, &tip_force)?;
        self.t_prev_ns = t_ns;
        let command = FourFingerCommand {
            torque,
            phase: self.phase,
            object_position: self.position,
            object_rotation: demand.rotation,
            reference: forces.reference,
            measured,
            tip_force,
            measured_push,
        };
        self.last = Some(command);
        Ok(command)
    }
    fn phase(&self) -> FourFingerPhase {
        self.phase
    }
}
