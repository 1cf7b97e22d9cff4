//! Serial chains of revolute and prismatic joints (a 6-DoF arm, or random chains of up
//! to [`MAX_DOF`] joints), built from an MJCF body tree: forward kinematics, the
//! geometric Jacobian, J̇q̇ and damped-least-squares inverse kinematics.
//!
//! The chain also holds each link's inertial parameters and each joint's armature,
//! damping and friction; the rigid-body dynamics over them (RNEA, CRBA) live in
//! `regrasp-control`. Everything a control tick calls works on fixed-size storage and
//! never allocates.

mod chain;
mod error;
mod forward;
mod ik;
mod mjcf;
mod one_pass;

pub use chain::{
    Jacobian, JointKind, JointMatrix, JointParameters, JointVector, Link, LinkInertia, MAX_DOF, SerialChain,
};
pub use error::{ChainError, ChainResult, finite_entries, no_overflow};
pub use forward::{FramePoses, link_transform};
pub use ik::{IkOptions, IkSolution, MAX_IK_ITERATIONS, rotation_vector};
pub use mjcf::{MjcfBody, MjcfJoint, MjcfJointType, MjcfSite, MjcfTree, NamedChain};
pub use one_pass::{ChainPass, LinkTransforms};
