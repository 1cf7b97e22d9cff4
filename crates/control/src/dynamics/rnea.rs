//! Recursive Newton-Euler inverse dynamics (Featherstone, Rigid Body Dynamics Algorithms,
//! 2008, section 5.3; Luh, Walker and Paul 1980 for the classical form) in the chain's
//! joint frames, with gravity as a base acceleration. The steps are in
//! [`super::recursion`]; here they run over a chain of `N` links, `N` fixed per
//! monomorphised copy, so the loops have a known length.

use nalgebra::{Matrix3, Vector3};
use regrasp_kinematics::serial_chain::{JointVector, Link, SerialChain};

use super::error::{DynamicsResult, checked_torque};
use super::recursion::{
    LinkForce, LinkMotion, add_child, carry, carry_from_base, fixed_links, link_force, project, sin_cos, transform,
    with_dof,
};

/// Rigid-body inverse dynamics `M_rb(q) qdd + C(q, qd) qd + g(q)`, as MuJoCo's `mj_rne`
/// computes it: without armature, damping or friction (see
/// [`super::inverse_dynamics`] for the torque a motor has to give).
pub fn rnea(chain: &SerialChain, q: &JointVector, qd: &JointVector, qdd: &JointVector) -> DynamicsResult<JointVector> {
    chain.check_state("q", q)?;
    chain.check_state("qd", qd)?;
    chain.check_state("qdd", qdd)?;
    checked_torque("rnea", chain, rnea_unchecked(chain, q, qd, qdd, true))
}

/// [`rnea`] on inputs already checked, with or without gravity.
#[inline]
pub(crate) fn rnea_unchecked(
    chain: &SerialChain,
    q: &JointVector,
    qd: &JointVector,
    qdd: &JointVector,
    gravity: bool,
) -> JointVector {
    let base = if gravity { -chain.gravity() } else { Vector3::zeros() };
    with_dof!(chain.dof(), rnea_fixed(chain.links(), q, qd, qdd, base))
}

/// One link of the forward pass: its transform in its parent and the force it needs.
#[derive(Debug, Clone, Copy)]
struct Step {
    r: Matrix3<f64>,
    t: Vector3<f64>,
    own: LinkForce,
}

/// The RNEA of the chain's first `N` links, the base accelerating by `base`.
#[inline(always)]
fn rnea_fixed<const N: usize>(
    links: &[Link],
    q: &JointVector,
    qd: &JointVector,
    qdd: &JointVector,
    base: Vector3<f64>,
) -> JointVector {
    let mut tau = JointVector::zeros();
    let Some(links) = fixed_links::<N>(links) else {
        return tau;
    };
    let sc = sin_cos::<N>(q);
    // Forward: each link's motion, and at once the force it needs for it.
    let mut motion = LinkMotion::base(base);
    let steps: [Step; N] = core::array::from_fn(|i| {
        let (r, t) = transform(&links[i], q[i], sc[i]);
        motion = if i == 0 {
            carry_from_base::<true>(links[0].kind, &r, &base, qd[0], qdd[0])
        } else {
            carry::<true>(links[i].kind, &r, &t, &motion, qd[i], qdd[i])
        };
        Step { r, t, own: link_force::<true>(&links[i].inertia, &motion) }
    });
    // Backward: each link's force plus everything beyond it, projected on its joint.
    let mut total = steps[N - 1].own;
    tau[N - 1] = project(links[N - 1].kind, &total.n, &total.f);
    for i in (0..N - 1).rev() {
        total = add_child(&steps[i].own, &total, &steps[i + 1].r, &steps[i + 1].t);
        tau[i] = project(links[i].kind, &total.n, &total.f);
    }
    tau
}
