//! What the joints add to the rigid bodies: armature, viscous damping and dry friction,
//! and the full torque a motor must give.
//!
//! MuJoCo's `frictionloss` is a soft constraint; the model here is Coulomb friction
//! `friction * tanh(qd / COULOMB_VELOCITY)`, smoothed so that the law does not chatter
//! at rest and so that it stays linear in the friction parameter (for identification).

use regrasp_kinematics::serial_chain::{JointVector, SerialChain};

use super::error::{DynamicsResult, checked_torque};
use super::rnea::rnea_unchecked;

/// Joint speed (rad/s or m/s) over which the Coulomb friction model ramps from 0 to
/// ~76 % of its magnitude (tanh(1)).
pub const COULOMB_VELOCITY: f64 = 0.05;

/// The smoothed sign of the Coulomb friction model.
#[inline]
pub fn coulomb_sign(qd: f64) -> f64 {
    (qd / COULOMB_VELOCITY).tanh()
}

/// `C(q, qd) qd + g(q)`: the rigid-body torques at zero acceleration (MuJoCo's
/// `qfrc_bias`).
pub fn bias_forces(chain: &SerialChain, q: &JointVector, qd: &JointVector) -> DynamicsResult<JointVector> {
    chain.check_state("q", q)?;
    chain.check_state("qd", qd)?;
    checked_torque("bias forces", chain, rnea_unchecked(chain, q, qd, &JointVector::zeros(), true))
}

/// `g(q)`: the torques that hold the chain still against gravity.
pub fn gravity_forces(chain: &SerialChain, q: &JointVector) -> DynamicsResult<JointVector> {
    chain.check_state("q", q)?;
    checked_torque(
        "gravity forces",
        chain,
        rnea_unchecked(chain, q, &JointVector::zeros(), &JointVector::zeros(), true),
    )
}

/// Damping and friction torques the motors must overcome at `qd`: `b qd + f_c sgn(qd)`
/// (the negative of what the joints exert).
pub fn joint_losses(chain: &SerialChain, qd: &JointVector) -> DynamicsResult<JointVector> {
    chain.check_state("qd", qd)?;
    checked_torque("joint losses", chain, joint_losses_unchecked(chain, qd))
}

#[inline]
pub(crate) fn joint_losses_unchecked(chain: &SerialChain, qd: &JointVector) -> JointVector {
    let mut out = JointVector::zeros();
    for (i, link) in chain.links().iter().enumerate() {
        out[i] = link.joint.damping * qd[i] + link.joint.friction * coulomb_sign(qd[i]);
    }
    out
}

/// The motor torques for `qdd` at `(q, qd)`: `H(q) qdd + C qd + g + b qd + f_c sgn(qd)`,
/// with H including armature. Equals MuJoCo's `mj_inverse` on a model without
/// contacts, limits or frictionloss constraints, when the friction is zero.
pub fn inverse_dynamics(
    chain: &SerialChain,
    q: &JointVector,
    qd: &JointVector,
    qdd: &JointVector,
) -> DynamicsResult<JointVector> {
    chain.check_state("q", q)?;
    chain.check_state("qd", qd)?;
    chain.check_state("qdd", qdd)?;
    checked_torque("inverse dynamics", chain, inverse_dynamics_unchecked(chain, q, qd, qdd))
}

#[inline]
pub(crate) fn inverse_dynamics_unchecked(
    chain: &SerialChain,
    q: &JointVector,
    qd: &JointVector,
    qdd: &JointVector,
) -> JointVector {
    let mut tau = rnea_unchecked(chain, q, qd, qdd, true) + joint_losses_unchecked(chain, qd);
    for (i, link) in chain.links().iter().enumerate() {
        tau[i] += link.joint.armature * qdd[i];
    }
    tau
}
