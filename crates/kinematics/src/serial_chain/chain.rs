//! The serial chain: joints, the fixed transforms between them, and each link's
//! inertial and joint parameters, in fixed-size storage for up to [`MAX_DOF`] joints.
//!
//! # Frames
//!
//! Frame 0 is the world frame of the model the chain was built from (the base is fixed
//! in it). Link `i` (0-based) carries joint frame `i`: its origin is on the joint axis
//! (the hinge anchor), its z axis is the joint axis. With `q` the joint coordinate,
//!
//! ```text
//! frame_i = frame_{i-1} * (rotation_i, translation_i) * Z(q_i)
//! ```
//!
//! where `Z(q)` is a rotation by `q` about z (revolute) or a translation by `q` along z
//! (prismatic). Putting every joint on z keeps the per-tick work small; the tip frame
//! is a fixed transform of the last joint frame.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::error::{ChainError, ChainResult, finite_entries};

/// The largest number of joints a chain holds.
pub const MAX_DOF: usize = 8;
/// Joint-space vector; entries past the chain's `dof` are ignored on input and zero on output.
pub type JointVector = SVector<f64, MAX_DOF>;
/// Joint-space matrix; only the leading `dof x dof` block is used.
pub type JointMatrix = SMatrix<f64, MAX_DOF, MAX_DOF>;
/// Geometric Jacobian of the tip in the world frame: rows 0-2 the linear velocity of the
/// tip point, rows 3-5 the angular velocity; columns past `dof` are zero.
pub type Jacobian = SMatrix<f64, 6, MAX_DOF>;

/// What a joint does along its z axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the axis (MuJoCo hinge), q in radians.
    Revolute,
    /// Translation along the axis (MuJoCo slide), q in metres.
    Prismatic,
}

/// The ten standard inertial parameters of a rigid link in its joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertia {
    /// Mass (kg).
    pub mass: f64,
    /// First moment of mass `m c` (kg m), `c` the centre of mass in the joint frame.
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the joint frame's origin (kg m^2), symmetric.
    pub rotational: Matrix3<f64>,
}

impl LinkInertia {
    /// A massless link.
    pub const ZERO: Self = Self {
        mass: 0.0,
        first_moment: Vector3::new(0.0, 0.0, 0.0),
        rotational: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// A body of mass `mass` with its centre at `com` and inertia `inertia_com` about it.
    pub fn from_com(mass: f64, com: &Vector3<f64>, inertia_com: &Matrix3<f64>) -> Self {
        let c = com.cross_matrix();
        Self {
            mass,
            first_moment: com * mass,
            // Parallel axis: I_o = I_c + m [c]^T [c].
            rotational: symmetric(inertia_com - c * c * mass),
        }
    }

    /// The same inertia expressed in a parent frame in which this frame has orientation
    /// `rotation` and origin `translation`.
    pub fn transformed(&self, rotation: &Matrix3<f64>, translation: &Vector3<f64>) -> Self {
        let h = rotation * self.first_moment;
        let r = translation.cross_matrix();
        let hx = h.cross_matrix();
        Self {
            mass: self.mass,
            first_moment: h + translation * self.mass,
            rotational: symmetric(
                rotation * self.rotational * rotation.transpose() - r * r * self.mass - r * hx - hx * r,
            ),
        }
    }

    /// The sum of two inertias given in the same frame.
    pub fn plus(&self, other: &Self) -> Self {
        Self {
            mass: self.mass + other.mass,
            first_moment: self.first_moment + other.first_moment,
            rotational: self.rotational + other.rotational,
        }
    }

    /// Centre of mass in the joint frame, `None` for a massless link.
    pub fn com(&self) -> Option<Vector3<f64>> {
        (self.mass > 0.0).then(|| self.first_moment / self.mass)
    }
}

/// `(m + m^T) / 2`: rounding must not make an inertia asymmetric.
#[inline]
fn symmetric(m: Matrix3<f64>) -> Matrix3<f64> {
    (m + m.transpose()) * 0.5
}

/// Joint-side parameters of a link: what a motor sees besides the rigid bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointParameters {
    /// Reflected rotor inertia added to the mass-matrix diagonal (kg m^2 or kg).
    pub armature: f64,
    /// Viscous damping b: the joint feels -b qd (N m s/rad or N s/m).
    pub damping: f64,
    /// Dry friction magnitude (N m or N); MuJoCo's frictionloss, modelled as Coulomb friction.
    pub friction: f64,
}

impl JointParameters {
    /// No armature, damping or friction.
    pub const ZERO: Self = Self { armature: 0.0, damping: 0.0, friction: 0.0 };
}

/// One link: its joint, where the joint sits on the previous link, and its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// What the joint does.
    pub kind: JointKind,
    /// Orientation of this joint frame (at q = 0) in the previous one (or the world).
    pub rotation: Matrix3<f64>,
    /// Origin of this joint frame in the previous one (or the world).
    pub translation: Vector3<f64>,
    /// Inertial parameters, in this joint frame.
    pub inertia: LinkInertia,
    /// Armature, damping and friction of the joint.
    pub joint: JointParameters,
    /// Joint range `[lower, upper]`; infinite for an unlimited joint.
    pub range: [f64; 2],
}

impl Link {
    const PLACEHOLDER: Self = Self {
        kind: JointKind::Revolute,
        rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vector3::new(0.0, 0.0, 0.0),
        inertia: LinkInertia::ZERO,
        joint: JointParameters::ZERO,
        range: [f64::NEG_INFINITY, f64::INFINITY],
    };
}

/// A serial chain of up to [`MAX_DOF`] revolute and prismatic joints with its inertial
/// parameters and gravity. Plain data: copying it does not allocate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SerialChain {
    links: [Link; MAX_DOF],
    dof: usize,
    tip_rotation: Matrix3<f64>,
    tip_translation: Vector3<f64>,
    gravity: Vector3<f64>,
}

impl SerialChain {
    /// A chain of `links` (base to tip), a tip frame fixed on the last link and the
    /// gravity vector in the world frame (m/s^2).
    pub fn new(
        links: &[Link],
        tip_rotation: Matrix3<f64>,
        tip_translation: Vector3<f64>,
        gravity: Vector3<f64>,
    ) -> ChainResult<Self> {
        if links.is_empty() || links.len() > MAX_DOF {
            return Err(ChainError::MalformedModel {
                what: "a chain needs between 1 and MAX_DOF = 8 links",
                value: links.len(),
            });
        }
        finite_entries("gravity", gravity.as_slice(), 3)?;
        finite_entries("tip_translation", tip_translation.as_slice(), 3)?;
        finite_entries("tip_rotation", tip_rotation.as_slice(), 9)?;
        let mut stored = [Link::PLACEHOLDER; MAX_DOF];
        for (slot, link) in stored.iter_mut().zip(links) {
            validate_link(link)?;
            *slot = *link;
        }
        Ok(Self { links: stored, dof: links.len(), tip_rotation, tip_translation, gravity })
    }

    /// Number of joints.
    #[inline]
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The links, base to tip.
    #[inline]
    pub fn links(&self) -> &[Link] {
        &self.links[..self.dof]
    }

    /// Gravity in the world frame (m/s^2).
    #[inline]
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The tip frame in the last joint frame: (orientation, origin).
    #[inline]
    pub fn tip_offset(&self) -> (Matrix3<f64>, Vector3<f64>) {
        (self.tip_rotation, self.tip_translation)
    }

    /// This chain with link `index`'s inertial and joint parameters replaced (an
    /// identified model shares the geometry of the true one).
    pub fn with_link_parameters(
        &self,
        index: usize,
        inertia: LinkInertia,
        joint: JointParameters,
    ) -> ChainResult<Self> {
        if index >= self.dof {
            return Err(ChainError::MalformedModel { what: "link index beyond the chain's dof", value: index });
        }
        let mut out = *self;
        out.links[index].inertia = inertia;
        out.links[index].joint = joint;
        validate_link(&out.links[index])?;
        Ok(out)
    }

    /// This chain with another gravity vector (world frame, m/s^2).
    pub fn with_gravity(&self, gravity: Vector3<f64>) -> ChainResult<Self> {
        finite_entries("gravity", gravity.as_slice(), 3)?;
        Ok(Self { gravity, ..*self })
    }

    /// `Ok` if the first `dof` entries of `v` are finite; names `name` otherwise.
    #[inline]
    pub fn check_state(&self, name: &'static str, v: &JointVector) -> ChainResult<()> {
        finite_entries(name, v.as_slice(), self.dof)
    }
}

fn validate_link(link: &Link) -> ChainResult<()> {
    finite_entries("link rotation", link.rotation.as_slice(), 9)?;
    finite_entries("link translation", link.translation.as_slice(), 3)?;
    finite_entries("link inertia (mass)", &[link.inertia.mass], 1)?;
    finite_entries("link inertia (first moment)", link.inertia.first_moment.as_slice(), 3)?;
    finite_entries("link inertia (rotational)", link.inertia.rotational.as_slice(), 9)?;
    let j = link.joint;
    finite_entries("joint parameters", &[j.armature, j.damping, j.friction], 3)?;
    let orthonormal = (link.rotation.transpose() * link.rotation - Matrix3::identity()).abs().max();
    if orthonormal > 1e-9 {
        return Err(ChainError::InvalidParameter {
            name: "link rotation (deviation from orthonormal)",
            value: orthonormal,
            requirement: "below 1e-9",
        });
    }
    if link.range[0].is_nan() || link.range[1].is_nan() || link.range[0] > link.range[1] {
        return Err(ChainError::InvalidParameter {
            name: "joint range lower bound",
            value: link.range[0],
            requirement: "at most the upper bound",
        });
    }
    Ok(())
}
