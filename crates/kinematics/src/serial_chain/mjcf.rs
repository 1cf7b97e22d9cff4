//! Building a [`SerialChain`] from an MJCF body tree, as a compiled MuJoCo model holds
//! it (`body_parentid`, `body_pos`, `body_quat`, `body_ipos`, `body_iquat`, `body_mass`,
//! `body_inertia`, `jnt_*`, `dof_*`, `site_*`).
//!
//! The chain runs from `base_body` (which must be fixed to the world) to `tip_site`.
//! Every hinge or slide joint of the bodies strictly below the base, down to the tip
//! site's body, becomes a link. Bodies on the path without a joint are welded into the
//! link above them. Subtrees hanging off the path (a gripper's fingers, say) are welded
//! too, rigidly, with their own hinge and slide joints held at [`MjcfJoint::hold`]: the
//! chain's dynamics then equal MuJoCo's whenever those joints rest there.

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

use super::chain::{JointKind, JointParameters, Link, LinkInertia, MAX_DOF, SerialChain};
use super::error::{ChainError, ChainResult};

/// MuJoCo's joint types (`mjtJoint`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(try_from = "i64"))]
pub enum MjcfJointType {
    Free,
    Ball,
    Slide,
    Hinge,
}

impl TryFrom<i64> for MjcfJointType {
    type Error = String;
    /// From MuJoCo's `jnt_type` code; an unknown code is an error naming it.
    fn try_from(code: i64) -> Result<Self, String> {
        Self::from_code(code)
            .ok_or_else(|| format!("unknown joint type code {code} (MuJoCo's: 0 free, 1 ball, 2 slide, 3 hinge)"))
    }
}

impl MjcfJointType {
    /// From MuJoCo's `jnt_type` code (0 free, 1 ball, 2 slide, 3 hinge).
    pub fn from_code(code: i64) -> Option<Self> {
        match code {
            0 => Some(Self::Free),
            1 => Some(Self::Ball),
            2 => Some(Self::Slide),
            3 => Some(Self::Hinge),
            _ => None,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Free => "free",
            Self::Ball => "ball",
            Self::Slide => "slide",
            Self::Hinge => "hinge",
        }
    }
}

/// One body of the tree; index 0 is the world.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(deny_unknown_fields))]
pub struct MjcfBody {
    pub name: String,
    pub parent: usize,
    /// Position and orientation (w, x, y, z) in the parent body's frame.
    pub pos: [f64; 3],
    pub quat: [f64; 4],
    /// Centre of mass and principal axes (w, x, y, z) in the body frame.
    pub ipos: [f64; 3],
    pub iquat: [f64; 4],
    pub mass: f64,
    /// Principal moments of inertia about the centre of mass.
    pub inertia: [f64; 3],
}

/// One joint with the parameters of its (single, for hinge and slide) degree of freedom.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(deny_unknown_fields))]
pub struct MjcfJoint {
    pub name: String,
    pub kind: MjcfJointType,
    pub body: usize,
    /// Anchor and axis in the body frame.
    pub pos: [f64; 3],
    pub axis: [f64; 3],
    /// Reference value (`qpos0`, the `ref` attribute): MuJoCo measures the joint from it.
    pub qpos0: f64,
    /// The value (`qpos`) at which the joint is held when it is off the path and its
    /// subtree is welded onto a link (a gripper's fingers); `qpos0` is MuJoCo's rest.
    pub hold: f64,
    /// `Some([lower, upper])` for a limited joint.
    pub range: Option<[f64; 2]>,
    pub armature: f64,
    pub damping: f64,
    pub frictionloss: f64,
}

/// A site: a frame fixed on a body.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(deny_unknown_fields))]
pub struct MjcfSite {
    pub name: String,
    pub body: usize,
    pub pos: [f64; 3],
    pub quat: [f64; 4],
}

/// The parts of a compiled MJCF model a serial chain is built from.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Deserialize), serde(deny_unknown_fields))]
pub struct MjcfTree {
    pub bodies: Vec<MjcfBody>,
    pub joints: Vec<MjcfJoint>,
    pub sites: Vec<MjcfSite>,
    /// `opt.gravity`, world frame (m/s^2).
    pub gravity: [f64; 3],
}

/// A chain together with the names it was built from.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedChain {
    pub chain: SerialChain,
    /// The chain's joints, base to tip.
    pub joint_names: Vec<String>,
    pub base_body: String,
    pub tip_site: String,
}

/// `SerialChain(base_body="..", tip_site="..", joints=[..])`.
impl core::fmt::Display for NamedChain {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let (base, tip, joints) = (&self.base_body, &self.tip_site, &self.joint_names);
        write!(f, "SerialChain(base_body={base:?}, tip_site={tip:?}, joints={joints:?})")
    }
}

/// A rigid transform: orientation and origin of a frame in another one.
#[derive(Debug, Clone, Copy)]
struct Pose {
    rot: Matrix3<f64>,
    pos: Vector3<f64>,
}

impl Pose {
    const IDENTITY: Self =
        Self { rot: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0), pos: Vector3::new(0.0, 0.0, 0.0) };

    fn new(pos: &[f64; 3], quat: &[f64; 4]) -> Self {
        Self { rot: rotation(quat), pos: Vector3::from(*pos) }
    }

    fn then(&self, other: &Pose) -> Pose {
        Pose { rot: self.rot * other.rot, pos: self.pos + self.rot * other.pos }
    }

    fn inverse(&self) -> Pose {
        let rt = self.rot.transpose();
        Pose { rot: rt, pos: -(rt * self.pos) }
    }
}

fn rotation(quat: &[f64; 4]) -> Matrix3<f64> {
    let q = UnitQuaternion::from_quaternion(Quaternion::new(quat[0], quat[1], quat[2], quat[3]));
    q.to_rotation_matrix().into_inner()
}

/// A rotation taking z onto the unit vector `axis`.
fn z_onto(axis: &Vector3<f64>) -> Matrix3<f64> {
    Rotation3::rotation_between(&Vector3::z(), axis)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI))
        .into_inner()
}

impl MjcfTree {
    fn check(&self) -> ChainResult<()> {
        let nb = self.bodies.len();
        if nb == 0 {
            return Err(ChainError::MalformedModel { what: "the model has no bodies (body 0 is the world)", value: 0 });
        }
        for (i, b) in self.bodies.iter().enumerate().skip(1) {
            if b.parent >= i {
                return Err(ChainError::MalformedModel { what: "a body's parent must come before it", value: i });
            }
        }
        for (i, j) in self.joints.iter().enumerate() {
            if j.body >= nb {
                return Err(ChainError::MalformedModel {
                    what: "joint refers to a body that does not exist",
                    value: i,
                });
            }
        }
        for (i, s) in self.sites.iter().enumerate() {
            if s.body >= nb {
                return Err(ChainError::MalformedModel { what: "site refers to a body that does not exist", value: i });
            }
        }
        Ok(())
    }

    fn body_joints(&self, body: usize) -> impl Iterator<Item = &MjcfJoint> {
        self.joints.iter().filter(move |j| j.body == body)
    }

    /// The joint's motion in its body frame when `q - qpos0 = dq` (MuJoCo: a hinge
    /// turns about the axis through the anchor, a slide moves along the axis).
    fn joint_motion(joint: &MjcfJoint, dq: f64) -> Pose {
        let axis = Vector3::from(joint.axis).normalize();
        match joint.kind {
            MjcfJointType::Hinge => {
                let rot = Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(axis), dq).into_inner();
                let anchor = Vector3::from(joint.pos);
                Pose { rot, pos: anchor - rot * anchor }
            }
            _ => Pose { rot: Matrix3::identity(), pos: axis * dq },
        }
    }

    fn body_inertia(body: &MjcfBody) -> LinkInertia {
        let r = rotation(&body.iquat);
        let i = r * Matrix3::from_diagonal(&Vector3::from(body.inertia)) * r.transpose();
        LinkInertia::from_com(body.mass, &Vector3::from(body.ipos), &i)
    }

    /// Inertia of the subtree rooted at `body` (off the path), in the frame `pose` places
    /// that body in; its joints are held at their `hold` values.
    fn subtree_inertia(&self, body: usize, pose: Pose) -> ChainResult<LinkInertia> {
        let mut pose = pose;
        for j in self.body_joints(body) {
            if !matches!(j.kind, MjcfJointType::Hinge | MjcfJointType::Slide) {
                return Err(ChainError::UnsupportedJoint {
                    joint: j.name.clone(),
                    body: self.bodies[body].name.clone(),
                    kind: j.kind.name(),
                });
            }
            pose = pose.then(&Self::joint_motion(j, j.hold - j.qpos0));
        }
        let mut total = Self::body_inertia(&self.bodies[body]).transformed(&pose.rot, &pose.pos);
        for (child, b) in self.bodies.iter().enumerate().skip(body + 1) {
            if b.parent == body {
                let child_pose = pose.then(&Pose::new(&b.pos, &b.quat));
                total = total.plus(&self.subtree_inertia(child, child_pose)?);
            }
        }
        Ok(total)
    }

    /// The serial chain from `base_body` to `tip_site`.
    pub fn serial_chain(&self, base_body: &str, tip_site: &str) -> ChainResult<NamedChain> {
        self.check()?;
        let base = self
            .bodies
            .iter()
            .position(|b| b.name == base_body)
            .ok_or_else(|| ChainError::UnknownBody { name: base_body.to_owned() })?;
        let site = self
            .sites
            .iter()
            .find(|s| s.name == tip_site)
            .ok_or_else(|| ChainError::UnknownSite { name: tip_site.to_owned() })?;
        let base_pose = self.welded_pose(base, base_body)?;
        let path = self.path(base, site.body, base_body, tip_site)?;
        let count = self.joint_count(&path, base_body, tip_site)?;

        let mut links: Vec<Link> = Vec::with_capacity(count);
        let mut names = Vec::with_capacity(count);
        // Pose of the current body frame in the last joint frame (the world before any joint).
        let mut acc = base_pose;
        for (k, &b) in path.iter().enumerate() {
            let body = &self.bodies[b];
            acc = acc.then(&Pose::new(&body.pos, &body.quat));
            for j in self.body_joints(b) {
                let (link, to_joint) = Self::joint_link(j, &acc)?;
                links.push(link);
                names.push(j.name.clone());
                acc = to_joint.inverse();
            }
            // This body and what hangs off it ride on the last link (none: still the world).
            if let Some(link) = links.last_mut() {
                let total = self.riding_inertia(b, path.get(k + 1).copied(), &acc)?;
                link.inertia = link.inertia.plus(&total);
            }
        }
        let tip = acc.then(&Pose::new(&site.pos, &site.quat));
        let gravity = Vector3::from(self.gravity);
        let chain = SerialChain::new(&links, tip.rot, tip.pos, gravity)?;
        Ok(NamedChain { chain, joint_names: names, base_body: base_body.to_owned(), tip_site: tip_site.to_owned() })
    }

    /// The world pose of the body `base`, which must be welded to the world with every
    /// body above it (no joint on the way up).
    fn welded_pose(&self, base: usize, base_body: &str) -> ChainResult<Pose> {
        let mut base_pose = Pose::IDENTITY;
        let mut above = Vec::new();
        let mut b = base;
        while b != 0 {
            if let Some(j) = self.body_joints(b).next() {
                return Err(ChainError::BaseNotFixed {
                    base_body: base_body.to_owned(),
                    body: self.bodies[b].name.clone(),
                    joint: j.name.clone(),
                });
            }
            above.push(b);
            b = self.bodies[b].parent;
        }
        for &b in above.iter().rev() {
            base_pose = base_pose.then(&Pose::new(&self.bodies[b].pos, &self.bodies[b].quat));
        }
        Ok(base_pose)
    }

    /// The bodies from just below `base` down to `tip` (the tip site's body), in order.
    fn path(&self, base: usize, tip: usize, base_body: &str, tip_site: &str) -> ChainResult<Vec<usize>> {
        let mut path = Vec::new();
        let mut b = tip;
        while b != base {
            if b == 0 {
                return Err(ChainError::NotOnPath {
                    base_body: base_body.to_owned(),
                    tip_site: tip_site.to_owned(),
                    tip_body: self.bodies[tip].name.clone(),
                });
            }
            path.push(b);
            b = self.bodies[b].parent;
        }
        path.reverse();
        Ok(path)
    }

    /// The number of joints on `path`: hinges and slides only, at least one, at most
    /// [`MAX_DOF`].
    fn joint_count(&self, path: &[usize], base_body: &str, tip_site: &str) -> ChainResult<usize> {
        let mut count = 0;
        for &b in path {
            for j in self.body_joints(b) {
                if !matches!(j.kind, MjcfJointType::Hinge | MjcfJointType::Slide) {
                    return Err(ChainError::UnsupportedJoint {
                        joint: j.name.clone(),
                        body: self.bodies[b].name.clone(),
                        kind: j.kind.name(),
                    });
                }
                count += 1;
            }
        }
        if count == 0 {
            return Err(ChainError::NoJoints { base_body: base_body.to_owned(), tip_site: tip_site.to_owned() });
        }
        if count > MAX_DOF {
            return Err(ChainError::TooManyJoints {
                base_body: base_body.to_owned(),
                tip_site: tip_site.to_owned(),
                count,
                max: MAX_DOF,
            });
        }
        Ok(count)
    }

    /// The link of joint `j` on a body at pose `acc` in the previous joint's frame, and the
    /// pose of the joint's frame in the body's (its axis on z, at its anchor).
    fn joint_link(j: &MjcfJoint, acc: &Pose) -> ChainResult<(Link, Pose)> {
        let axis = Vector3::from(j.axis);
        let norm = axis.norm();
        if !(norm.is_finite() && norm > 1e-12) {
            return Err(ChainError::InvalidParameter {
                name: "joint axis norm",
                value: norm,
                requirement: "finite and > 0",
            });
        }
        let axis = axis / norm;
        let anchor = match j.kind {
            MjcfJointType::Hinge => Vector3::from(j.pos),
            _ => Vector3::zeros(),
        };
        let to_joint = Pose { rot: z_onto(&axis), pos: anchor };
        // MuJoCo measures a joint from its reference qpos0 (the `ref` attribute):
        // Z(q - qpos0) = Z(-qpos0) Z(q), so the offset folds into the fixed part.
        let reference = match j.kind {
            MjcfJointType::Hinge => Pose {
                rot: Rotation3::from_axis_angle(&Vector3::z_axis(), -j.qpos0).into_inner(),
                pos: Vector3::zeros(),
            },
            _ => Pose { rot: Matrix3::identity(), pos: Vector3::new(0.0, 0.0, -j.qpos0) },
        };
        let fixed = acc.then(&to_joint).then(&reference);
        let link = Link {
            kind: match j.kind {
                MjcfJointType::Hinge => JointKind::Revolute,
                _ => JointKind::Prismatic,
            },
            rotation: fixed.rot,
            translation: fixed.pos,
            inertia: LinkInertia::ZERO,
            joint: JointParameters { armature: j.armature, damping: j.damping, friction: j.frictionloss },
            range: j.range.unwrap_or([f64::NEG_INFINITY, f64::INFINITY]),
        };
        Ok((link, to_joint))
    }

    /// The inertia, in the last joint's frame (`acc` the body's pose in it), of body `b`
    /// and of every subtree hanging off it but the one of `next`, the chain's next body.
    fn riding_inertia(&self, b: usize, next: Option<usize>, acc: &Pose) -> ChainResult<LinkInertia> {
        let mut total = Self::body_inertia(&self.bodies[b]).transformed(&acc.rot, &acc.pos);
        for (child, c) in self.bodies.iter().enumerate().skip(b + 1) {
            if c.parent == b && Some(child) != next {
                let pose = acc.then(&Pose::new(&c.pos, &c.quat));
                total = total.plus(&self.subtree_inertia(child, pose)?);
            }
        }
        Ok(total)
    }
}
