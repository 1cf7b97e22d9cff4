//! The joint-space mass matrix by the composite-rigid-body algorithm (Featherstone 2008,
//! section 6.2), armature on the diagonal as in MuJoCo's `mj_fullM`. Inertias are kept
//! as 10 numbers (the rotational part's upper triangle), moved between frames by a
//! rotation and the parallel-axis terms written out; a chain of `N` links has its own
//! copy (`N` fixed), so the loops have a known length.

use nalgebra::{Matrix3, Vector3};
use regrasp_kinematics::serial_chain::{JointKind, JointMatrix, JointVector, Link, LinkInertia, SerialChain};

use super::error::DynamicsResult;
use super::recursion::{fixed_links, project, sin_cos, transform, with_dof};

/// `H(q)`: the rigid-body mass matrix plus the joints' armature on its diagonal; the
/// leading `dof x dof` block is used, the rest is zero.
pub fn mass_matrix(chain: &SerialChain, q: &JointVector) -> DynamicsResult<JointMatrix> {
    chain.check_state("q", q)?;
    // Filled where it is returned: a 512-byte matrix is not moved into the `Ok`.
    let mut out = Ok(JointMatrix::zeros());
    if let Ok(h) = &mut out {
        with_dof!(chain.dof(), mass_matrix_fixed(chain.links(), q, h));
        // One branch-free pass over the entries; the error names the first bad one.
        if !h.as_slice().iter().fold(true, |finite, x| finite & x.is_finite()) {
            regrasp_kinematics::serial_chain::no_overflow("mass matrix", h.as_slice(), h.len())?;
        }
    }
    out
}

/// A rigid body's inertia in a link frame: mass, first moment `h = m c`, and the
/// rotational inertia about the origin as `[xx, yy, zz, xy, xz, yz]`.
#[derive(Debug, Clone, Copy)]
struct Inertia {
    mass: f64,
    h: Vector3<f64>,
    rot: [f64; 6],
}

impl Inertia {
    #[inline(always)]
    fn of(link: &LinkInertia) -> Self {
        let r = &link.rotational;
        let rot = [r[(0, 0)], r[(1, 1)], r[(2, 2)], r[(0, 1)], r[(0, 2)], r[(1, 2)]];
        Self { mass: link.mass, h: link.first_moment, rot }
    }

    /// The same body seen from a parent frame in which this frame has orientation `r`
    /// and origin `t`: `R I Rᵀ` plus the parallel-axis terms
    /// `(m |t|² + 2 t·h') E - m t tᵀ - h' tᵀ - t h'ᵀ` with `h' = R h`.
    #[inline(always)]
    fn in_parent(&self, r: &Matrix3<f64>, t: &Vector3<f64>) -> Self {
        let [xx, yy, zz, xy, xz, yz] = self.rot;
        let ri = r * Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        let h = r * self.h;
        let k = t * self.mass + h;
        let s = t.dot(&(k + h));
        // Entry (a, b) of R I Rᵀ is row a of R I times row b of R.
        let entry = |a: usize, b: usize| ri[(a, 0)] * r[(b, 0)] + ri[(a, 1)] * r[(b, 1)] + ri[(a, 2)] * r[(b, 2)];
        let shift = |a: usize, b: usize| t[a] * k[b] + h[a] * t[b];
        let rot = [
            entry(0, 0) + s - shift(0, 0),
            entry(1, 1) + s - shift(1, 1),
            entry(2, 2) + s - shift(2, 2),
            entry(0, 1) - shift(0, 1),
            entry(0, 2) - shift(0, 2),
            entry(1, 2) - shift(1, 2),
        ];
        Self { mass: self.mass, h: k, rot }
    }

    #[inline(always)]
    fn plus(&self, other: &Self) -> Self {
        let (a, b) = (&self.rot, &other.rot);
        let rot = [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3], a[4] + b[4], a[5] + b[5]];
        Self { mass: self.mass + other.mass, h: self.h + other.h, rot }
    }

    /// `I S` for the joint axis `S` along z, as `(moment, force)`.
    #[inline(always)]
    fn times_axis(&self, kind: JointKind) -> (Vector3<f64>, Vector3<f64>) {
        let [_, _, zz, _, xz, yz] = self.rot;
        let h = &self.h;
        match kind {
            JointKind::Revolute => (Vector3::new(xz, yz, zz), Vector3::new(-h.y, h.x, 0.0)),
            JointKind::Prismatic => (Vector3::new(h.y, -h.x, 0.0), Vector3::new(0.0, 0.0, self.mass)),
        }
    }
}

#[inline(always)]
fn mass_matrix_fixed<const N: usize>(links: &[Link], q: &JointVector, h: &mut JointMatrix) {
    let Some(links) = fixed_links::<N>(links) else {
        return;
    };
    let sc = sin_cos::<N>(q);
    let frames: [(Matrix3<f64>, Vector3<f64>); N] = core::array::from_fn(|i| transform(&links[i], q[i], sc[i]));
    // Composite inertia of each link and everything beyond it, in its own frame.
    let mut composite = [Inertia::of(&links[N - 1].inertia); N];
    for i in (0..N - 1).rev() {
        composite[i] =
            Inertia::of(&links[i].inertia).plus(&composite[i + 1].in_parent(&frames[i + 1].0, &frames[i + 1].1));
    }
    for i in 0..N {
        // F = I_c S_i as a spatial force, carried down the chain and projected on each joint.
        let (mut moment, mut force) = composite[i].times_axis(links[i].kind);
        h[(i, i)] = project(links[i].kind, &moment, &force) + links[i].joint.armature;
        for j in (0..i).rev() {
            let (r, t) = (&frames[j + 1].0, &frames[j + 1].1);
            force = r * force;
            moment = r * moment + t.cross(&force);
            let hij = project(links[j].kind, &moment, &force);
            h[(i, j)] = hij;
            h[(j, i)] = hij;
        }
    }
}
