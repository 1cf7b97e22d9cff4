//! A control tick's geometry of a chain from one pass over its joints: each joint's
//! sine and cosine once, the tip pose and the Jacobian from the same frame poses, and the
//! links' local transforms kept for the dynamics (which would otherwise recompute them).

use nalgebra::{Matrix3, Vector3};

use super::chain::{Jacobian, JointVector, MAX_DOF, SerialChain};
use super::error::ChainResult;

/// Each link's joint frame in the previous one at the pass's `q`: `(rotations, origins)`
/// ([`link_transform`](super::forward::link_transform) of every link; entries past the chain's dof are identity / zero).
pub type LinkTransforms = ([Matrix3<f64>; MAX_DOF], [Vector3<f64>; MAX_DOF]);

/// What [`SerialChain::one_pass`] gives: the tip's position and orientation (world), its
/// Jacobian, and the links' local transforms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainPass {
    pub tip: Vector3<f64>,
    pub tip_rotation: Matrix3<f64>,
    pub jacobian: Jacobian,
    pub transforms: LinkTransforms,
}

impl SerialChain {
    /// [`forward_kinematics`](Self::forward_kinematics) and [`jacobian`](Self::jacobian)
    /// at `q` from one pass (the same figures, bit for bit), with the links' transforms.
    pub fn one_pass(&self, q: &JointVector) -> ChainResult<ChainPass> {
        let mut pass = ChainPass::IDLE;
        self.one_pass_into(q, &mut pass)?;
        Ok(pass)
    }

    /// [`one_pass`](Self::one_pass) written into `pass` (the same figures, bit for bit),
    /// for a tick that keeps its passes in place rather than moving them by value. The
    /// entries past the chain's dof are left as they were: start from
    /// [`ChainPass::IDLE`] (or a pass of a chain of the same dof). On an error `pass`
    /// may be partly written.
    pub fn one_pass_into(&self, q: &JointVector, pass: &mut ChainPass) -> ChainResult<()> {
        let mut frames = ([Matrix3::identity(); MAX_DOF], [Vector3::zeros(); MAX_DOF]);
        self.frames_and_links_into(q, &mut frames, &mut pass.transforms)?;
        let (rot, pos) = &frames;
        (pass.tip, pass.tip_rotation) = self.tip_pose(rot, pos)?;
        self.jacobian_into(rot, pos, &pass.tip, &mut pass.jacobian)
    }
}

impl ChainPass {
    /// A pass of no motion: identity rotations and transforms, zero tip and Jacobian;
    /// what [`SerialChain::one_pass_into`] starts from.
    pub const IDLE: Self = Self {
        tip: Vector3::new(0.0, 0.0, 0.0),
        tip_rotation: IDENTITY,
        jacobian: Jacobian::from_array_storage(nalgebra::ArrayStorage([[0.0; 6]; MAX_DOF])),
        transforms: ([IDENTITY; MAX_DOF], [Vector3::new(0.0, 0.0, 0.0); MAX_DOF]),
    };
}

const IDENTITY: Matrix3<f64> = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
