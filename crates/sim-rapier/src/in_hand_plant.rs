//! The in-hand regrasping scene of "Dynamic In-Hand Regrasping Using a High-Speed Robot
//! Hand and High-Speed Vision" in rapier3d (f64, enhanced determinism): two planar 2-DoF
//! fingers with hemispherical tips and a cube on a low-friction table.
//!
//! The same scene as the MuJoCo plant (`python/regrasp/plants/two_finger_hand.py`), in
//! its frame: world z up, x away from the palm, the table at z = 0, the finger bases at
//! (0, +-base_offset, finger_height). Each joint turns about -z, so a positive angle
//! turns a link clockwise as in the paper's eq. 5.
//!
//! * Each finger is a rapier multibody (reduced coordinates, like MuJoCo's joints) rooted
//!   at a fixed base: two revolute joints, motors off, each with the MuJoCo plant's
//!   armature and damping on its DoF. A joint torque is applied as equal and opposite
//!   body torques about -z on the two bodies it joins, held for the whole command period.
//! * Links are capsules, tips spheres (their upper and lower halves never touch: the
//!   cube is taller than the fingers' plane is high); only finger parts and the cube
//!   collide, and the cube and the table (no palm, no finger-finger contact).
//! * Friction is Coulomb per contact point (rapier's `FrictionModel::Coulomb`: its default
//!   model adds a torsional "twist" constraint per manifold, which MuJoCo's `condim = 3`
//!   contacts do not have), combined by the maximum as MuJoCo does.

use nalgebra::{SVector, Vector2, Vector4};
use rapier3d_f64::prelude::*;
use regrasp_kinematics::{PlanarFinger, Side};

use crate::error::{Result, SimError, finite};
use crate::parameters::{ContactParameters, Cube, HandParameters};

/// The longest span one [`InHandPlant::advance`] call may step (10 s of simulated time).
pub const MAX_ADVANCE_NS: i64 = 10_000_000_000;

/// How far from the hand's base (m) [`InHandPlant::place`] accepts the cube.
const PLACE_RANGE_M: f64 = 1.0;

/// Joint order: left theta1, left theta2, right theta1, right theta2 (the controller's).
pub type HandJoints = Vector4<f64>;

/// The cube's pose on the table: centre (m) and yaw (rad, in (-pi, pi]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubePose {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub yaw: f64,
}

/// One finger's bodies: the fixed base, link 1, link 2 (with the tip), and the colliders
/// that may touch the cube.
#[derive(Debug, Clone, Copy)]
struct FingerBodies {
    link1: RigidBodyHandle,
    link2: RigidBodyHandle,
    joint2: MultibodyJointHandle,
    colliders: [ColliderHandle; 3],
    tip: ColliderHandle,
}

/// The simulated hand and cube. Time is integer nanoseconds.
///
/// Ground truth ([`joint_positions`](Self::joint_positions), [`cube_pose`](Self::cube_pose),
/// [`finger_forces`](Self::finger_forces), ...) is for sensors and the judge; a controller
/// gets measurements through a sensor model.
pub struct InHandPlant {
    world: PhysicsWorld,
    hand: HandParameters,
    contact: ContactParameters,
    cube_spec: Cube,
    fingers: [FingerBodies; 2],
    cube: RigidBodyHandle,
    cube_collider: ColliderHandle,
    kinematics: [PlanarFinger; 2],
    torque: HandJoints,
    t_ns: i64,
}

const TABLE: Group = Group::GROUP_1;
const CUBE: Group = Group::GROUP_2;
const FINGER: Group = Group::GROUP_3;
/// Each finger joint turns about -z (eq. 5's clockwise positive angles).
const JOINT_AXIS: Vector = Vector::new(0.0, 0.0, -1.0);

impl InHandPlant {
    /// The scene with a cube of `cube.size` and `cube.mass`, the fingers straight (q = 0)
    /// and the cube at rest at (0.1, 0) until [`place`](Self::place) puts them in a grasp.
    pub fn new(hand: HandParameters, contact: ContactParameters, cube: Cube) -> Result<Self> {
        let hand = hand.validated()?;
        let contact = contact.validated()?;
        let cube_spec = cube.validated()?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::new(0.0, 0.0, -9.81);
        let p = &mut world.integration_parameters;
        p.dt = contact.substep_ns as f64 * 1e-9;
        p.length_unit = contact.length_unit;
        p.num_solver_iterations = contact.solver_iterations;
        p.contact_softness = SpringCoefficients::new(contact.tip_contact_hz, contact.damping_ratio);
        p.static_contact_softness = SpringCoefficients::new(contact.table_contact_hz, contact.damping_ratio);
        p.friction_model = FrictionModel::Coulomb;
        // Contacts recomputed every substep: recycled ones keep stale points and forces.
        p.contact_recycling = false;

        let table_body = world.bodies.insert(RigidBodyBuilder::fixed());
        let table = ColliderBuilder::cuboid(0.2, 0.2, 0.01)
            .translation(Vector::new(0.09, 0.0, -0.01))
            .friction(contact.table_friction)
            .friction_combine_rule(CoefficientCombineRule::Max)
            .restitution(contact.restitution)
            .collision_groups(InteractionGroups::new(TABLE, CUBE, InteractionTestMode::And));
        world.colliders.insert_with_parent(table, table_body, &mut world.bodies);

        let half = 0.5 * cube_spec.size;
        let cube_body =
            world.bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(0.1, 0.0, half)).can_sleep(false));
        let cube_collider = world.colliders.insert_with_parent(
            ColliderBuilder::cuboid(half, half, half)
                .mass(cube_spec.mass)
                .friction(contact.table_friction)
                .friction_combine_rule(CoefficientCombineRule::Max)
                .restitution(contact.restitution)
                .collision_groups(InteractionGroups::new(CUBE, TABLE | FINGER, InteractionTestMode::And)),
            cube_body,
            &mut world.bodies,
        );

        let mut fingers = Vec::with_capacity(2);
        for sign in [1.0, -1.0] {
            fingers.push(Self::build_finger(&mut world, &hand, &contact, sign));
        }
        let kinematics = [
            PlanarFinger::new(hand.l1, hand.l2, hand.tip_radius, hand.base_offset, Side::Left)?,
            PlanarFinger::new(hand.l1, hand.l2, hand.tip_radius, hand.base_offset, Side::Right)?,
        ];
        Ok(Self {
            world,
            hand,
            contact,
            cube_spec,
            fingers: [fingers[0], fingers[1]],
            cube: cube_body,
            cube_collider,
            kinematics,
            torque: HandJoints::zeros(),
            t_ns: 0,
        })
    }

    fn build_finger(world: &mut PhysicsWorld, h: &HandParameters, c: &ContactParameters, sign: f64) -> FingerBodies {
        let base_at = Vector::new(0.0, sign * h.base_offset, h.finger_height);
        let part = |shape: ColliderBuilder, mass: f64| {
            shape
                .mass(mass)
                .friction(c.tip_friction)
                .friction_combine_rule(CoefficientCombineRule::Max)
                .restitution(c.restitution)
                .collision_groups(InteractionGroups::new(FINGER, CUBE, InteractionTestMode::And))
        };
        let base = world.bodies.insert(RigidBodyBuilder::fixed().translation(base_at));
        let link1 = world.bodies.insert(RigidBodyBuilder::dynamic().translation(base_at).can_sleep(false));
        let c1 = world.colliders.insert_with_parent(
            part(
                ColliderBuilder::capsule_from_endpoints(Vector::ZERO, Vector::new(h.l1, 0.0, 0.0), h.link_radius),
                h.link1_mass,
            ),
            link1,
            &mut world.bodies,
        );
        let link2 = world
            .bodies
            .insert(RigidBodyBuilder::dynamic().translation(base_at + Vector::new(h.l1, 0.0, 0.0)).can_sleep(false));
        let c2 = world.colliders.insert_with_parent(
            part(
                ColliderBuilder::capsule_from_endpoints(Vector::ZERO, Vector::new(h.l2, 0.0, 0.0), h.link_radius),
                0.6 * h.link2_mass,
            ),
            link2,
            &mut world.bodies,
        );
        let tip = world.colliders.insert_with_parent(
            part(ColliderBuilder::ball(h.tip_radius).translation(Vector::new(h.l2, 0.0, 0.0)), 0.4 * h.link2_mass),
            link2,
            &mut world.bodies,
        );
        let joint1 = RevoluteJointBuilder::new(JOINT_AXIS).contacts_enabled(false);
        let joint2 =
            RevoluteJointBuilder::new(JOINT_AXIS).local_anchor1(Vector::new(h.l1, 0.0, 0.0)).contacts_enabled(false);
        // Two links on a fixed root: always accepted (a new chain, no loop).
        let _ = world.multibody_joints.insert(base, link1, joint1, true);
        let joint2 = world.multibody_joints.insert(link1, link2, joint2, true).unwrap_or(MultibodyJointHandle(link2.0));
        if let Some((mb, _)) = world.multibody_joints.get_mut(joint2) {
            mb.armature_mut().fill(h.armature);
            mb.damping_mut().fill(h.damping);
        }
        FingerBodies { link1, link2, joint2, colliders: [c1, c2, tip], tip }
    }

    pub fn hand(&self) -> &HandParameters {
        &self.hand
    }
    pub fn contact(&self) -> &ContactParameters {
        &self.contact
    }
    pub fn cube(&self) -> &Cube {
        &self.cube_spec
    }
    /// The planar kinematics of the left and right fingers of this hand.
    pub fn fingers(&self) -> &[PlanarFinger; 2] {
        &self.kinematics
    }
    /// The plant's time (ns).
    pub fn t_ns(&self) -> i64 {
        self.t_ns
    }

    /// Puts the cube at `cube_xy` (m) turned by `cube_theta` (rad) and both fingertips on
    /// its side faces at the contact abscissa `grasp_x` (m), all at rest, the clock at
    /// `t_ns`; returns the joint angles (as the MuJoCo plant's `place`).
    pub fn place(&mut self, cube_xy: Vector2<f64>, cube_theta: f64, grasp_x: f64, t_ns: i64) -> Result<HandJoints> {
        // Within a metre of the hand (its fingers reach 0.1 m): the tip targets derived
        // from a wilder position would overflow before the reach check could name it.
        for (name, value) in [("cube_xy.x", cube_xy[0]), ("cube_xy.y", cube_xy[1]), ("grasp_x", grasp_x)] {
            if finite(name, value)?.abs() > PLACE_RANGE_M {
                return Err(SimError::InvalidParameter { name, value, requirement: "within 1 m of the hand's base" });
            }
        }
        finite("cube_theta", cube_theta)?;
        let half = 0.5 * self.cube_spec.size;
        let (s, c) = cube_theta.sin_cos();
        let along = grasp_x - cube_xy[0];
        let mut q = HandJoints::zeros();
        for (i, finger) in self.kinematics.iter().enumerate() {
            let normal = Vector2::new(-s, c) * finger.side().sign();
            let point = cube_xy + Vector2::new(c, s) * along + normal * half;
            let qf = finger.tip_center_ik(&(point + normal * self.hand.tip_radius), finger.side().grasping_elbow())?;
            q[2 * i] = qf[0];
            q[2 * i + 1] = qf[1];
        }
        for (i, f) in self.fingers.iter().enumerate() {
            if let Some((mb, _)) = self.world.multibody_joints.get_mut(f.joint2) {
                // First fixes the root (a fixed body: no DoF), then moves the joints.
                mb.forward_kinematics(&self.world.bodies, true);
                let now = finger_coords(mb);
                let dofs = finger_dofs(mb);
                let mut disp = [0.0; 8];
                disp[dofs[0]] = q[2 * i] - now[0];
                disp[dofs[1]] = q[2 * i + 1] - now[1];
                mb.apply_displacements(&disp[..mb.ndofs().min(8)]);
                mb.generalized_velocity_mut().fill(0.0);
                mb.forward_kinematics(&self.world.bodies, true);
                mb.update_rigid_bodies(&mut self.world.bodies, true);
            }
            for body in [f.link1, f.link2] {
                if let Some(rb) = self.world.bodies.get_mut(body) {
                    rb.set_linvel(Vector::ZERO, true);
                    rb.set_angvel(Vector::ZERO, true);
                }
            }
        }
        if let Some(rb) = self.world.bodies.get_mut(self.cube) {
            rb.set_position(
                Pose::from_parts(Vector::new(cube_xy[0], cube_xy[1], half), Rotation::from_rotation_z(cube_theta)),
                true,
            );
            rb.set_linvel(Vector::ZERO, true);
            rb.set_angvel(Vector::ZERO, true);
        }
        self.set_torque(&HandJoints::zeros())?;
        self.t_ns = t_ns;
        Ok(q)
    }

    /// Holds `torque` (N m, the joint order of [`HandJoints`]) on the motors from now on,
    /// each saturated at +-`torque_limit` (MuJoCo's `ctrlrange`).
    pub fn set_torque(&mut self, torque: &HandJoints) -> Result<()> {
        const NAMES: [&str; 4] = ["torque.left1", "torque.left2", "torque.right1", "torque.right2"];
        for (i, name) in NAMES.iter().enumerate() {
            finite(name, torque[i])?;
        }
        let limit = self.hand.torque_limit;
        self.torque = torque.map(|t| t.clamp(-limit, limit));
        for (i, f) in self.fingers.iter().enumerate() {
            let (tau1, tau2) = (self.torque[2 * i], self.torque[2 * i + 1]);
            // Joint 1 acts between the fixed base and link 1; joint 2 between link 1
            // and link 2 (its reaction on link 1).
            for (body, tau) in [(f.link1, tau1 - tau2), (f.link2, tau2)] {
                if let Some(rb) = self.world.bodies.get_mut(body) {
                    rb.reset_torques(true);
                    rb.add_torque(JOINT_AXIS * tau, true);
                }
            }
        }
        Ok(())
    }

    /// The torques held on the motors (after saturation).
    pub fn torque(&self) -> &HandJoints {
        &self.torque
    }

    /// Steps the physics by as many whole substeps as fit before `t_ns`.
    pub fn advance(&mut self, t_ns: i64) -> Result<()> {
        if t_ns < self.t_ns {
            return Err(SimError::TimeBackwards { t_ns, now_ns: self.t_ns });
        }
        // A bounded span per call, so that a wild time is an error, not a hang.
        let span = t_ns.checked_sub(self.t_ns).filter(|s| *s <= MAX_ADVANCE_NS);
        let Some(span) = span else {
            return Err(SimError::SpanTooLong { t_ns, now_ns: self.t_ns, max_ns: MAX_ADVANCE_NS });
        };
        let steps = span / self.contact.substep_ns;
        for _ in 0..steps {
            self.world.step();
            self.t_ns += self.contact.substep_ns;
        }
        if steps > 0 {
            let pose = self.cube_pose();
            for (name, value) in [("cube.x", pose.x), ("cube.y", pose.y), ("cube.z", pose.z), ("cube.yaw", pose.yaw)] {
                if !value.is_finite() {
                    return Err(SimError::Diverged { name, value, t_ns: self.t_ns });
                }
            }
        }
        Ok(())
    }

    /// Joint angles (rad), the encoders' ground truth.
    pub fn joint_positions(&self) -> HandJoints {
        let mut q = HandJoints::zeros();
        for (i, f) in self.fingers.iter().enumerate() {
            if let Some((mb, _)) = self.world.multibody_joints.get(f.joint2) {
                let c = finger_coords(mb);
                q[2 * i] = c[0];
                q[2 * i + 1] = c[1];
            }
        }
        q
    }

    /// Joint rates (rad/s).
    pub fn joint_velocities(&self) -> HandJoints {
        let mut qd = HandJoints::zeros();
        for (i, f) in self.fingers.iter().enumerate() {
            if let Some((mb, _)) = self.world.multibody_joints.get(f.joint2) {
                let (v, dofs) = (mb.generalized_velocity(), finger_dofs(mb));
                qd[2 * i] = v[dofs[0]];
                qd[2 * i + 1] = v[dofs[1]];
            }
        }
        qd
    }

    /// Sets the cube's twist (vx, vy, vz, wx, wy, wz), world frame: for tests of the
    /// cube's own contact with the table.
    pub fn set_cube_velocity(&mut self, twist: &SVector<f64, 6>) -> Result<()> {
        const NAMES: [&str; 6] = ["twist.vx", "twist.vy", "twist.vz", "twist.wx", "twist.wy", "twist.wz"];
        for (i, name) in NAMES.iter().enumerate() {
            finite(name, twist[i])?;
        }
        if let Some(rb) = self.world.bodies.get_mut(self.cube) {
            rb.set_linvel(Vector::new(twist[0], twist[1], twist[2]), true);
            rb.set_angvel(Vector::new(twist[3], twist[4], twist[5]), true);
        }
        Ok(())
    }

    /// Kinetic energy (J) of the fingers: their links' rigid-body energy plus the rotors'
    /// (armature) energy, `armature * qd^2 / 2` per joint.
    pub fn finger_kinetic_energy(&self) -> f64 {
        let bodies: f64 = self
            .fingers
            .iter()
            .flat_map(|f| [f.link1, f.link2])
            .filter_map(|h| self.world.bodies.get(h))
            .map(|rb| rb.kinetic_energy())
            .sum();
        bodies + 0.5 * self.hand.armature * self.joint_velocities().norm_squared()
    }

    /// The cube's centre and yaw (as the MuJoCo plant's `cube_pose`).
    pub fn cube_pose(&self) -> CubePose {
        let Some(rb) = self.world.bodies.get(self.cube) else {
            return CubePose { x: f64::NAN, y: f64::NAN, z: f64::NAN, yaw: f64::NAN };
        };
        let t = rb.translation();
        let r = rb.rotation();
        let (w, qx, qy, qz) = (r.w, r.x, r.y, r.z);
        let yaw = (2.0 * (w * qz + qx * qy)).atan2(1.0 - 2.0 * (qy * qy + qz * qz));
        CubePose { x: t.x, y: t.y, z: t.z, yaw }
    }

    /// The cube's twist in the world frame: (vx, vy, vz, wx, wy, wz).
    pub fn cube_velocity(&self) -> SVector<f64, 6> {
        match self.world.bodies.get(self.cube) {
            Some(rb) => {
                let (v, w) = (rb.linvel(), rb.angvel());
                SVector::<f64, 6>::new(v.x, v.y, v.z, w.x, w.y, w.z)
            }
            None => SVector::<f64, 6>::repeat(f64::NAN),
        }
    }

    /// Where each fingertip (left, right) touches the cube now (world x, y): the
    /// normal-impulse-weighted mean of its contact points, or the mean of its touching
    /// points before the solver has loaded them; None when it does not touch.
    pub fn tip_contact_points(&self) -> [Option<Vector2<f64>>; 2] {
        let mut out = [None, None];
        for (side, f) in self.fingers.iter().enumerate() {
            let Some(pair) = self.world.narrow_phase.contact_pair(f.tip, self.cube_collider) else {
                continue;
            };
            let (Some(c1), Some(c2)) =
                (self.world.colliders.get(pair.collider1), self.world.colliders.get(pair.collider2))
            else {
                continue;
            };
            let (mut weighted, mut weight, mut touching, mut count) = (Vector::ZERO, 0.0, Vector::ZERO, 0.0);
            for m in pair.manifolds() {
                for p in &m.points {
                    let mid = 0.5 * (c1.position() * p.local_p1 + c2.position() * p.local_p2);
                    if p.data.impulse > 0.0 {
                        weighted += mid * p.data.impulse;
                        weight += p.data.impulse;
                    }
                    if p.dist <= 0.0 {
                        touching += mid;
                        count += 1.0;
                    }
                }
            }
            out[side] = if weight > 0.0 {
                let m = weighted / weight;
                Some(Vector2::new(m.x, m.y))
            } else if count > 0.0 {
                let m = touching / count;
                Some(Vector2::new(m.x, m.y))
            } else {
                None
            };
        }
        out
    }

    /// Total normal force (N) each finger (left, right) exerts on the cube: the normal
    /// impulses of the last substep over its length.
    pub fn finger_forces(&self) -> [f64; 2] {
        let dt = self.world.integration_parameters.dt;
        let mut out = [0.0; 2];
        for (side, f) in self.fingers.iter().enumerate() {
            for collider in f.colliders {
                if let Some(pair) = self.world.narrow_phase.contact_pair(collider, self.cube_collider) {
                    out[side] += pair.total_impulse_magnitude() / dt;
                }
            }
        }
        out
    }
}

/// (theta1, theta2) of a finger's multibody: each revolute joint's angle about its axis.
fn finger_coords(mb: &Multibody) -> [f64; 2] {
    let mut q = [0.0; 2];
    for link in mb.links() {
        if let Some(slot) = link.link_id().checked_sub(1).filter(|i| *i < 2) {
            // A revolute joint's free axis is its frame's x (the joint axis): angular
            // coordinate 0, stored after the three linear ones.
            q[slot] = link.joint().coords()[3];
        }
    }
    q
}

/// The generalized-coordinate indices of a finger's joints 1 and 2.
fn finger_dofs(mb: &Multibody) -> [usize; 2] {
    let mut dofs = [0, 1];
    for link in mb.links() {
        if let Some(slot) = link.link_id().checked_sub(1).filter(|i| *i < 2) {
            dofs[slot] = link.assembly_id();
        }
    }
    dofs
}
