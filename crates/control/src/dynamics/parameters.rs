//! The dynamic parameters of a chain as one vector, the unknowns of identification.
//!
//! Per link, 13 numbers, in the link's joint frame:
//! `[m, m cx, m cy, m cz, Ixx, Iyy, Izz, Ixy, Ixz, Iyz, armature, damping, friction]`,
//! the rotational inertia taken about the joint frame's origin. The torques are linear
//! in this vector (see [`super::regressor`]).

use nalgebra::{Matrix3, SVector, Vector3};
use regrasp_kinematics::serial_chain::{JointParameters, LinkInertia, MAX_DOF, SerialChain};

use super::error::{DynamicsError, DynamicsResult};

/// Parameters per link.
pub const PARAMS_PER_LINK: usize = 13;
/// Length of a [`ParameterVector`]; a chain of `dof` joints uses the first `13 dof`.
pub const MAX_PARAMS: usize = PARAMS_PER_LINK * MAX_DOF;
/// The names of one link's parameters, in order.
pub const PARAMETER_NAMES: [&str; PARAMS_PER_LINK] =
    ["mass", "mx", "my", "mz", "ixx", "iyy", "izz", "ixy", "ixz", "iyz", "armature", "damping", "friction"];

/// All of a chain's dynamic parameters.
pub type ParameterVector = SVector<f64, MAX_PARAMS>;

/// The chain's parameters as a vector (zero past `13 dof`).
pub fn parameter_vector(chain: &SerialChain) -> ParameterVector {
    let mut p = ParameterVector::zeros();
    for (i, link) in chain.links().iter().enumerate() {
        let b = PARAMS_PER_LINK * i;
        let (inertia, joint) = (&link.inertia, &link.joint);
        let r = &inertia.rotational;
        let values = [
            inertia.mass,
            inertia.first_moment.x,
            inertia.first_moment.y,
            inertia.first_moment.z,
            r[(0, 0)],
            r[(1, 1)],
            r[(2, 2)],
            r[(0, 1)],
            r[(0, 2)],
            r[(1, 2)],
            joint.armature,
            joint.damping,
            joint.friction,
        ];
        p.fixed_rows_mut::<PARAMS_PER_LINK>(b).copy_from_slice(&values);
    }
    p
}

/// `chain` with its parameters replaced by the first `13 dof` entries of `p`: same
/// geometry, other masses, inertias and joint losses (an identified model, say). Any
/// finite values are accepted; identified parameters need not be physically consistent.
pub fn with_parameter_vector(chain: &SerialChain, p: &[f64]) -> DynamicsResult<SerialChain> {
    let expected = PARAMS_PER_LINK * chain.dof();
    if p.len() != expected {
        return Err(DynamicsError::WrongLength { name: "parameters", expected, got: p.len() });
    }
    if let Some((index, &value)) = p.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(regrasp_kinematics::serial_chain::ChainError::NonFinite { name: "parameters", index, value }.into());
    }
    let mut out = *chain;
    for i in 0..chain.dof() {
        let v = &p[PARAMS_PER_LINK * i..PARAMS_PER_LINK * (i + 1)];
        let inertia = LinkInertia {
            mass: v[0],
            first_moment: Vector3::new(v[1], v[2], v[3]),
            rotational: Matrix3::new(v[4], v[7], v[8], v[7], v[5], v[9], v[8], v[9], v[6]),
        };
        let joint = JointParameters { armature: v[10], damping: v[11], friction: v[12] };
        out = out.with_link_parameters(i, inertia, joint)?;
    }
    Ok(out)
}
