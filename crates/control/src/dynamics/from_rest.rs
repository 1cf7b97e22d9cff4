//! `g(q)` and `H(q) qdd` (armature included) at zero joint velocity, from the links'
//! transforms of a [`SerialChain::one_pass`]: what a tick asks of a quasi-static chain,
//! from one Newton-Euler pass without velocity terms (gravity and the acceleration carried
//! side by side) instead of a gravity pass, a CRBA mass matrix and its product, each
//! recomputing the links' transforms.

use nalgebra::{Matrix3, Vector3};
use regrasp_kinematics::serial_chain::{JointKind, JointVector, LinkInertia, LinkTransforms, MAX_DOF, SerialChain};

use super::error::DynamicsResult;
use super::error::checked_torque;

/// A spatial acceleration or force as `(angular, linear)` (frame origin), in a link's frame.
type Pair = (Vector3<f64>, Vector3<f64>);

/// Carries the parent frame's acceleration `(dw, dv)` into a frame placed at
/// `(r, t)` in it, and adds the joint's acceleration `qdd` along z.
#[inline]
fn carry(kind: JointKind, r: &Matrix3<f64>, t: &Vector3<f64>, (dw, dv): &Pair, qdd: f64) -> Pair {
    let rt = r.transpose();
    let (dw_c, dv_c) = (rt * dw, rt * (dv + dw.cross(t)));
    match kind {
        JointKind::Revolute => (dw_c + Vector3::z() * qdd, dv_c),
        JointKind::Prismatic => (dw_c, dv_c + Vector3::z() * qdd),
    }
}

/// The force a link at rest needs for the acceleration `(dw, dv)`, plus its child's
/// force `child` carried from the child's frame `(r, t)`.
#[inline]
fn force(inertia: &LinkInertia, (dw, dv): &Pair, child: Option<(&Pair, &Matrix3<f64>, &Vector3<f64>)>) -> Pair {
    let h = &inertia.first_moment;
    let mut n = inertia.rotational * dw + h.cross(dv);
    let mut f = dv * inertia.mass - h.cross(dw);
    if let Some(((n_child, f_child), r, t)) = child {
        let fc = r * f_child;
        n += r * n_child + t.cross(&fc);
        f += fc;
    }
    (n, f)
}

/// `(g(q), H(q) qdd)` with `H` including the armature, at the `q` of `transforms` (the
/// chain's [`one_pass`](SerialChain::one_pass)); `qdd` beyond the dof is ignored. `g` is
/// [`gravity_forces`](super::gravity_forces)'s figure, bit for bit.
pub fn torques_from_rest(
    chain: &SerialChain,
    transforms: &LinkTransforms,
    qdd: &JointVector,
) -> DynamicsResult<(JointVector, JointVector)> {
    chain.check_state("qdd", qdd)?;
    let links = chain.links();
    let zero = (Vector3::zeros(), Vector3::zeros());
    // Gravity as an upward base acceleration; the joints' accelerations from rest.
    let (mut gravity, mut inertial) = ((Vector3::zeros(), -chain.gravity()), zero);
    let mut acc = [(zero, zero); MAX_DOF];
    for (i, link) in links.iter().enumerate() {
        let (r, t) = (&transforms.0[i], &transforms.1[i]);
        gravity = carry(link.kind, r, t, &gravity, 0.0);
        inertial = carry(link.kind, r, t, &inertial, qdd[i]);
        acc[i] = (gravity, inertial);
    }
    let (mut g, mut h) = (JointVector::zeros(), JointVector::zeros());
    let (mut g_child, mut h_child) = (zero, zero);
    for i in (0..links.len()).rev() {
        let next = (i + 1 < links.len()).then(|| (&transforms.0[i + 1], &transforms.1[i + 1]));
        let (gi, hi) = (
            force(&links[i].inertia, &acc[i].0, next.map(|(r, t)| (&g_child, r, t))),
            force(&links[i].inertia, &acc[i].1, next.map(|(r, t)| (&h_child, r, t))),
        );
        let axis = |(n, f): &Pair| match links[i].kind {
            JointKind::Revolute => n.z,
            JointKind::Prismatic => f.z,
        };
        g[i] = axis(&gi);
        h[i] = axis(&hi) + links[i].joint.armature * qdd[i];
        (g_child, h_child) = (gi, hi);
    }
    Ok((checked_torque("gravity forces", chain, g)?, checked_torque("inertial torques", chain, h)?))
}
