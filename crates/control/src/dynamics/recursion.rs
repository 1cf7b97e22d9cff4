//! The steps of the Newton-Euler recursions shared by [`super::rnea`],
//! [`super::torques_from_rest`] and [`super::regressor`], on pairs of 3-vectors in a link's
//! joint frame (no 6 x 6 spatial matrices): a link's motion from its parent's, the force
//! the link needs for it, and a child's force carried back into its parent's frame.
//!
//! Motion is kept in the classical form, angular velocity `w`, angular acceleration `dw`
//! and the linear acceleration `a` of the frame's origin, so that the origin's linear
//! velocity is never needed. With `MOVING = false` the velocity terms are left out (the
//! chain at rest); each one is added last, so a moving step at zero velocity gives the
//! figures of a resting step, bit for bit (`x + 0 = x`).
//!
//! The joint axis is the frame's z axis: `S = (z, 0)` for a revolute joint, `(0, z)` for
//! a prismatic one, and `w x (qd z) = qd (w.y, -w.x, 0)` costs two products.

use nalgebra::{Matrix3, Vector3};
use regrasp_kinematics::serial_chain::{JointKind, JointVector, Link, LinkInertia};

/// A link frame's motion in that frame: angular velocity, angular acceleration, linear
/// acceleration of the origin (classical, not spatial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkMotion {
    pub w: Vector3<f64>,
    pub dw: Vector3<f64>,
    pub a: Vector3<f64>,
}

impl LinkMotion {
    /// The fixed base, accelerating by `a` (minus gravity, for gravity as a base acceleration).
    #[inline(always)]
    pub(crate) fn base(a: Vector3<f64>) -> Self {
        Self { w: Vector3::zeros(), dw: Vector3::zeros(), a }
    }
}

/// A spatial force in a link's frame: moment about the origin `n`, force `f`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkForce {
    pub n: Vector3<f64>,
    pub f: Vector3<f64>,
}

/// `w x (s z)` for the frame's z axis.
#[inline(always)]
fn cross_z(w: &Vector3<f64>, s: f64) -> Vector3<f64> {
    Vector3::new(w.y * s, -w.x * s, 0.0)
}

/// `v + s z`.
#[inline(always)]
fn plus_z(v: &Vector3<f64>, s: f64) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z + s)
}

/// The motion of a link whose frame sits at `(r, t)` in its parent's frame (moving with
/// `parent`), its joint of kind `kind` at speed `qd` and acceleration `qdd`.
#[inline(always)]
pub(crate) fn carry<const MOVING: bool>(
    kind: JointKind,
    r: &Matrix3<f64>,
    t: &Vector3<f64>,
    parent: &LinkMotion,
    qd: f64,
    qdd: f64,
) -> LinkMotion {
    let LinkMotion { w, dw, a } = parent;
    // The parent's acceleration at this frame's origin, then rotated into this frame.
    let mut at_origin = a + dw.cross(t);
    if MOVING {
        at_origin += w.cross(&w.cross(t));
    }
    let (w_c, dw_c, a_c) = (r.tr_mul(w), r.tr_mul(dw), r.tr_mul(&at_origin));
    joint_motion::<MOVING>(kind, w_c, dw_c, a_c, qd, qdd)
}

/// [`carry`] from the fixed base (`w = dw = 0`, accelerating by `a`): the same figures
/// without the products by zero.
#[inline(always)]
pub(crate) fn carry_from_base<const MOVING: bool>(
    kind: JointKind,
    r: &Matrix3<f64>,
    a: &Vector3<f64>,
    qd: f64,
    qdd: f64,
) -> LinkMotion {
    joint_motion::<MOVING>(kind, Vector3::zeros(), Vector3::zeros(), r.tr_mul(a), qd, qdd)
}

/// The parent's motion seen in the link frame, `(w_c, dw_c, a_c)`, plus the joint's.
#[inline(always)]
fn joint_motion<const MOVING: bool>(
    kind: JointKind,
    w_c: Vector3<f64>,
    dw_c: Vector3<f64>,
    a_c: Vector3<f64>,
    qd: f64,
    qdd: f64,
) -> LinkMotion {
    match kind {
        JointKind::Revolute if MOVING => {
            LinkMotion { w: plus_z(&w_c, qd), dw: plus_z(&dw_c, qdd) + cross_z(&w_c, qd), a: a_c }
        }
        JointKind::Revolute => LinkMotion { w: w_c, dw: plus_z(&dw_c, qdd), a: a_c },
        // Coriolis: 2 w x (qd z).
        JointKind::Prismatic if MOVING => {
            LinkMotion { w: w_c, dw: dw_c, a: plus_z(&a_c, qdd) + cross_z(&w_c, 2.0 * qd) }
        }
        JointKind::Prismatic => LinkMotion { w: w_c, dw: dw_c, a: plus_z(&a_c, qdd) },
    }
}

/// The net force a link of inertia `inertia` (about its frame's origin) needs for
/// `motion`: `f = m a + dw x h + w x (w x h)`, `n = I dw + h x a + w x (I w)`, with `h`
/// the first moment of mass.
#[inline(always)]
pub(crate) fn link_force<const MOVING: bool>(inertia: &LinkInertia, motion: &LinkMotion) -> LinkForce {
    let LinkMotion { w, dw, a } = motion;
    let (h, i) = (&inertia.first_moment, &inertia.rotational);
    let mut f = a * inertia.mass + dw.cross(h);
    let mut n = i * dw + h.cross(a);
    if MOVING {
        f += w.cross(&w.cross(h));
        n += w.cross(&(i * w));
    }
    LinkForce { n, f }
}

/// `own` plus a child's force `child` carried from the child's frame, placed at `(r, t)`
/// in this one.
#[inline(always)]
pub(crate) fn add_child(own: &LinkForce, child: &LinkForce, r: &Matrix3<f64>, t: &Vector3<f64>) -> LinkForce {
    let f = r * child.f;
    LinkForce { n: own.n + r * child.n + t.cross(&f), f: own.f + f }
}

/// The joint's share of a spatial force: `S^T (n, f)`.
#[inline(always)]
pub(crate) fn project(kind: JointKind, n: &Vector3<f64>, f: &Vector3<f64>) -> f64 {
    match kind {
        JointKind::Revolute => n.z,
        JointKind::Prismatic => f.z,
    }
}

/// `q.sin_cos()` of the first `N` joints, all before any of the recursion's algebra (a
/// call into libm spills every live vector register).
#[inline(always)]
pub(crate) fn sin_cos<const N: usize>(q: &JointVector) -> [(f64, f64); N] {
    core::array::from_fn(|i| q[i].sin_cos())
}

/// [`link_transform`](regrasp_kinematics::serial_chain::link_transform) at `q` from `(sin q, cos q)`, the same arithmetic (bit for bit,
/// see the test below).
#[inline(always)]
pub(crate) fn transform(link: &Link, q: f64, (s, c): (f64, f64)) -> (Matrix3<f64>, Vector3<f64>) {
    match link.kind {
        JointKind::Revolute => {
            let e = &link.rotation;
            let c0 = e.column(0) * c + e.column(1) * s;
            let c1 = e.column(1) * c - e.column(0) * s;
            (Matrix3::from_columns(&[c0, c1, e.column(2).into_owned()]), link.translation)
        }
        JointKind::Prismatic => (link.rotation, link.translation + link.rotation.column(2) * q),
    }
}

/// Calls `$f::<N>` with `N` the chain's dof (1 to `MAX_DOF`) and `$args`: each dof
/// gets its own code, with fixed-size arrays and loops of known length.
macro_rules! with_dof {
    ($dof:expr, $f:ident($($arg:expr),* $(,)?)) => {
        match $dof {
            1 => $f::<1>($($arg),*),
            2 => $f::<2>($($arg),*),
            3 => $f::<3>($($arg),*),
            4 => $f::<4>($($arg),*),
            5 => $f::<5>($($arg),*),
            6 => $f::<6>($($arg),*),
            7 => $f::<7>($($arg),*),
            _ => $f::<{ regrasp_kinematics::serial_chain::MAX_DOF }>($($arg),*),
        }
    };
}
pub(crate) use with_dof;

/// The chain's first `N` links as an array (`N` is the chain's dof under [`with_dof`],
/// so this is never `None`; a kernel given `None` returns zeros rather than panic).
#[inline(always)]
pub(crate) fn fixed_links<const N: usize>(links: &[Link]) -> Option<&[Link; N]> {
    links.first_chunk::<N>()
}

#[cfg(test)]
mod tests {
    use nalgebra::{Rotation3, Vector3};
    use regrasp_kinematics::serial_chain::{JointKind, JointParameters, Link, LinkInertia, link_transform};

    /// The dynamics' transforms are the kinematics' (`one_pass`), bit for bit.
    #[test]
    fn transform_is_link_transform_bit_for_bit() {
        for (k, kind) in [JointKind::Revolute, JointKind::Prismatic].into_iter().enumerate() {
            for step in 0..2000 {
                let x = step as f64 * 0.37 + k as f64;
                let link = Link {
                    kind,
                    rotation: Rotation3::from_euler_angles(x.sin(), 0.7 * x, -x.cos()).into_inner(),
                    translation: Vector3::new(x.sin(), x.cos(), 0.1 * x),
                    inertia: LinkInertia::ZERO,
                    joint: JointParameters::ZERO,
                    range: [f64::NEG_INFINITY, f64::INFINITY],
                };
                let q = (x * 7.1).sin() * 10.0_f64.powi(step % 5 - 2);
                assert_eq!(super::transform(&link, q, q.sin_cos()), link_transform(&link, q), "q = {q}");
            }
        }
    }
}
