//! Recursive Newton-Euler inverse dynamics (Featherstone, Rigid Body Dynamics Algorithms,
//! 2008, section 5.3) in the chain's joint frames, with gravity as a base acceleration.
//!
//! Spatial vectors are kept as pairs of 3-vectors: motion `(angular, linear at the frame
//! origin)` and force `(moment about the origin, force)`.

use nalgebra::{Matrix3, Vector3};
use regrasp_kinematics::serial_chain::{JointKind, JointVector, LinkInertia, MAX_DOF, SerialChain, link_transform};

use super::error::{DynamicsResult, checked_torque};

/// Velocity and acceleration of every joint frame, in that frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Motion {
    pub rot: [Matrix3<f64>; MAX_DOF],
    pub trans: [Vector3<f64>; MAX_DOF],
    pub w: [Vector3<f64>; MAX_DOF],
    pub v: [Vector3<f64>; MAX_DOF],
    pub dw: [Vector3<f64>; MAX_DOF],
    pub dv: [Vector3<f64>; MAX_DOF],
}

/// Forward pass: link velocities and (spatial) accelerations given the base acceleration
/// `base_linear_acc` (minus gravity, for the gravity trick).
#[inline]
pub(crate) fn forward_pass(
    chain: &SerialChain,
    q: &JointVector,
    qd: &JointVector,
    qdd: &JointVector,
    base_linear_acc: Vector3<f64>,
) -> Motion {
    let z = Vector3::z();
    let mut m = Motion {
        rot: [Matrix3::identity(); MAX_DOF],
        trans: [Vector3::zeros(); MAX_DOF],
        w: [Vector3::zeros(); MAX_DOF],
        v: [Vector3::zeros(); MAX_DOF],
        dw: [Vector3::zeros(); MAX_DOF],
        dv: [Vector3::zeros(); MAX_DOF],
    };
    let (mut w, mut v, mut dw, mut dv) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros(), base_linear_acc);
    for (i, link) in chain.links().iter().enumerate() {
        let (r, t) = link_transform(link, q[i]);
        let rt = r.transpose();
        // Motion of the parent, moved to this frame's origin and rotated into it.
        let w_c = rt * w;
        let v_c = rt * (v + w.cross(&t));
        let dw_c = rt * dw;
        let dv_c = rt * (dv + dw.cross(&t));
        let (wi, vi, dwi, dvi) = match link.kind {
            JointKind::Revolute => {
                let wi = w_c + z * qd[i];
                // v x S qd for S = (z, 0): (w x z qd, v x z qd).
                (wi, v_c, dw_c + z * qdd[i] + wi.cross(&z) * qd[i], dv_c + v_c.cross(&z) * qd[i])
            }
            JointKind::Prismatic => {
                let vi = v_c + z * qd[i];
                // v x S qd for S = (0, z): (0, w x z qd).
                (w_c, vi, dw_c, dv_c + z * qdd[i] + w_c.cross(&z) * qd[i])
            }
        };
        m.rot[i] = r;
        m.trans[i] = t;
        m.w[i] = wi;
        m.v[i] = vi;
        m.dw[i] = dwi;
        m.dv[i] = dvi;
        (w, v, dw, dv) = (wi, vi, dwi, dvi);
    }
    m
}

/// Net spatial force `(moment about the origin, force)` a link with inertia `inertia`
/// needs for velocity `(w, v)` and acceleration `(dw, dv)`.
#[inline]
pub(crate) fn link_force(
    inertia: &LinkInertia,
    w: &Vector3<f64>,
    v: &Vector3<f64>,
    dw: &Vector3<f64>,
    dv: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let h = &inertia.first_moment;
    let m = inertia.mass;
    // Momentum: (I w + h x v, m v - h x w).
    let ang = inertia.rotational * w + h.cross(v);
    let lin = v * m - h.cross(w);
    // I a + v x* (I v).
    let n = inertia.rotational * dw + h.cross(dv) + w.cross(&ang) + v.cross(&lin);
    let f = dv * m - h.cross(dw) + w.cross(&lin);
    (n, f)
}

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
    let m = forward_pass(chain, q, qd, qdd, base);
    let links = chain.links();
    let mut tau = JointVector::zeros();
    let (mut n_child, mut f_child) = (Vector3::zeros(), Vector3::zeros());
    for i in (0..links.len()).rev() {
        let (mut n, mut f) = link_force(&links[i].inertia, &m.w[i], &m.v[i], &m.dw[i], &m.dv[i]);
        if i + 1 < links.len() {
            // The child's force, brought into this frame.
            let r = &m.rot[i + 1];
            let fc = r * f_child;
            n += r * n_child + m.trans[i + 1].cross(&fc);
            f += fc;
        }
        tau[i] = match links[i].kind {
            JointKind::Revolute => n.z,
            JointKind::Prismatic => f.z,
        };
        n_child = n;
        f_child = f;
    }
    tau
}
