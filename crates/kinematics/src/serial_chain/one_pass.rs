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
        let ((rot, pos), local) = self.frames_and_links(q)?;
        let (tip, tip_rotation) = self.tip_pose(&rot, &pos)?;
        let jacobian = self.jacobian_at(&rot, &pos, &tip)?;
        Ok(ChainPass { tip, tip_rotation, jacobian, transforms: local })
    }
}
