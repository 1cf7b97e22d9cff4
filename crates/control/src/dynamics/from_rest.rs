//! `g(q)` and `H(q) qdd` (armature included) at zero joint velocity, from the links'
//! transforms of a [`SerialChain::one_pass`]: what a tick asks of a quasi-static chain,
//! from one Newton-Euler pass without velocity terms (gravity and the acceleration carried
//! side by side) instead of a gravity pass, a CRBA mass matrix and its product, each
//! recomputing the links' transforms.

use nalgebra::{Matrix3, Vector3};
use regrasp_kinematics::serial_chain::{JointVector, Link, LinkTransforms, SerialChain};

use super::error::DynamicsResult;
use super::error::checked_torque;
use super::recursion::{
    LinkForce, LinkMotion, add_child, carry, carry_from_base, fixed_links, link_force, project, with_dof,
};

/// `(g(q), H(q) qdd)` with `H` including the armature, at the `q` of `transforms` (the
/// chain's [`one_pass`](SerialChain::one_pass)); `qdd` beyond the dof is ignored. `g` is
/// [`gravity_forces`](super::gravity_forces)'s figure, bit for bit (the resting steps
/// of [`super::recursion`] are the moving ones without their zero velocity terms).
pub fn torques_from_rest(
    chain: &SerialChain,
    transforms: &LinkTransforms,
    qdd: &JointVector,
) -> DynamicsResult<(JointVector, JointVector)> {
    chain.check_state("qdd", qdd)?;
    let (g, h) = with_dof!(chain.dof(), from_rest_fixed(chain.links(), transforms, qdd, -chain.gravity()));
    Ok((checked_torque("gravity forces", chain, g)?, checked_torque("inertial torques", chain, h)?))
}

#[inline(always)]
fn from_rest_fixed<const N: usize>(
    links: &[Link],
    (rot, trans): &LinkTransforms,
    qdd: &JointVector,
    minus_gravity: Vector3<f64>,
) -> (JointVector, JointVector) {
    let Some(links) = fixed_links::<N>(links) else {
        return (JointVector::zeros(), JointVector::zeros());
    };
    let frame = |i: usize| (&rot[i], &trans[i]);
    let zero = LinkForce { n: Vector3::zeros(), f: Vector3::zeros() };
    // Gravity as an upward base acceleration; the joints' accelerations from rest.
    let (mut gravity, mut inertial) = (LinkMotion::base(minus_gravity), LinkMotion::base(Vector3::zeros()));
    let mut own = [(zero, zero); N];
    for i in 0..N {
        let (kind, (r, t)) = (links[i].kind, frame(i));
        if i == 0 {
            gravity = carry_from_base::<false>(kind, r, &minus_gravity, 0.0, 0.0);
            inertial = carry_from_base::<false>(kind, r, &Vector3::zeros(), 0.0, qdd[0]);
        } else {
            gravity = carry::<false>(kind, r, t, &gravity, 0.0, 0.0);
            inertial = carry::<false>(kind, r, t, &inertial, 0.0, qdd[i]);
        }
        own[i] = (link_force::<false>(&links[i].inertia, &gravity), link_force::<false>(&links[i].inertia, &inertial));
    }
    let (mut g, mut h) = (JointVector::zeros(), JointVector::zeros());
    let (mut g_total, mut h_total) = own[N - 1];
    for i in (0..N).rev() {
        if i + 1 < N {
            let (r, t): (&Matrix3<f64>, &Vector3<f64>) = frame(i + 1);
            g_total = add_child(&own[i].0, &g_total, r, t);
            h_total = add_child(&own[i].1, &h_total, r, t);
        }
        let kind = links[i].kind;
        g[i] = project(kind, &g_total.n, &g_total.f);
        h[i] = project(kind, &h_total.n, &h_total.f) + links[i].joint.armature * qdd[i];
    }
    (g, h)
}
