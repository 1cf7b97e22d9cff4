//! The grasping and manipulating forces of one grasp with its `B_m` weights, solved once
//! for every use in a tick: the same figures as [`ThreeContactGrasp`]'s
//! `manipulating_forces` and `decompose` (to rounding), from closed forms instead of
//! general 6 x 6 and 9 x 9 LU factorisations.
//!
//! With `B_m = W J_o` and `J_oᵀ B_g = 0`, the split `F = B_g h_g + B_m h_m` gives
//! `J_oᵀ F = A h_m` with `A = J_oᵀ W J_o` (symmetric positive definite for a
//! non-degenerate grasp; a Cholesky factorisation ([`Cholesky6`], nalgebra's figures), shared with eq. 15's
//! `F_m = B_m A⁻¹ T`), then `h_g = G⁻¹ B_gᵀ (F - B_m h_m)` with `G = B_gᵀ B_g` (3 x 3).

use nalgebra::{Matrix3, Matrix6, SVector, Vector3};

use super::error::{GraspError, GraspResult, finite_all, no_overflow};
use super::three_contact::{ContactForces, PAIRS, ThreeContactGrasp, Wrench, check_weights};
use crate::cholesky6::Cholesky6;

/// Smallest |det G| of `G = B_gᵀ B_g` accepted (the pair directions independent).
pub const MIN_PAIR_GRAM_DET: f64 = 1e-12;

/// A grasp with its `B_m` weights, factorised (see the module docs).
#[derive(Debug, Clone, Copy)]
pub struct WeightedGrasp {
    points: [Vector3<f64>; 3],
    weights: [f64; 3],
    /// The unit vectors of [`PAIRS`] (from the pair's first contact to its second).
    directions: [Vector3<f64>; 3],
    normal: Cholesky6,
    pair_gram_inverse: Matrix3<f64>,
}

impl WeightedGrasp {
    /// Factorises `grasp` with the weights of `B_m` (finite, in (0, 1e6]).
    pub fn new(grasp: &ThreeContactGrasp, weights: &[f64; 3]) -> GraspResult<Self> {
        check_weights(weights)?;
        let points = *grasp.points();
        // A = sum_i w_i [[I, -[p]x], [[p]x, |p|² I - p pᵀ]].
        let mut a = Matrix6::zeros();
        let (mut total, mut moment, mut rotational) = (0.0, Vector3::zeros(), Matrix3::zeros());
        for (p, &w) in points.iter().zip(weights) {
            total += w;
            moment += p * w;
            rotational += (Matrix3::identity() * p.norm_squared() - p * p.transpose()) * w;
        }
        let c = moment.cross_matrix();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * total));
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-c));
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&c);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&rotational);
        // The determinant (an LU) only on the error's path.
        let normal = Cholesky6::new(&a).ok_or_else(|| GraspError::Singular {
            name: "J_oᵀ W J_o",
            det: a.determinant(),
            tolerance: 0.0,
        })?;
        let directions = PAIRS.map(|(i, j)| grasp.direction(i, j));
        // G_kl = (column k of B_g) · (column l): 2 on the diagonal; pairs sharing a
        // contact meet there with a sign by which end of each pair it is.
        let mut g = Matrix3::identity() * 2.0;
        for k in 0..3 {
            for l in 0..k {
                let (a, b) = (PAIRS[k], PAIRS[l]);
                let sign_k = |contact: usize| if contact == a.0 { 1.0 } else { -1.0 };
                let sign_l = |contact: usize| if contact == b.0 { 1.0 } else { -1.0 };
                let shared = if a.0 == b.0 || a.0 == b.1 { a.0 } else { a.1 };
                let v = sign_k(shared) * sign_l(shared) * directions[k].dot(&directions[l]);
                g[(k, l)] = v;
                g[(l, k)] = v;
            }
        }
        let det = g.determinant();
        let pair_gram_inverse = match g.try_inverse() {
            Some(inv) if det.abs() >= MIN_PAIR_GRAM_DET => inv,
            _ => return Err(GraspError::Singular { name: "B_gᵀ B_g", det, tolerance: MIN_PAIR_GRAM_DET }),
        };
        Ok(Self { points, weights: *weights, directions, normal, pair_gram_inverse })
    }

    /// `J_oᵀ F = [sum f_i; sum p_i x f_i]`.
    #[inline]
    fn resultant(&self, forces: &ContactForces) -> Wrench {
        let mut t = Wrench::zeros();
        for (i, p) in self.points.iter().enumerate() {
            let f = forces.fixed_rows::<3>(3 * i);
            let m = p.cross(&f);
            t[0] += f[0];
            t[1] += f[1];
            t[2] += f[2];
            t[3] += m[0];
            t[4] += m[1];
            t[5] += m[2];
        }
        t
    }

    /// `B_m h = W J_o h`: contact i gets `w_i (v + w x p_i)` for `h = [v; w]`.
    #[inline]
    fn manipulating(&self, h: &SVector<f64, 6>) -> ContactForces {
        let (v, w) = (h.fixed_rows::<3>(0), h.fixed_rows::<3>(3));
        let mut out = ContactForces::zeros();
        for (i, p) in self.points.iter().enumerate() {
            out.fixed_rows_mut::<3>(3 * i).copy_from(&((v + w.cross(p)) * self.weights[i]));
        }
        out
    }

    /// `F_g = B_g h_g`.
    #[inline]
    pub fn grasping_forces(&self, h_g: &Vector3<f64>) -> ContactForces {
        let mut out = ContactForces::zeros();
        for (k, &(i, j)) in PAIRS.iter().enumerate() {
            let e = self.directions[k] * h_g[k];
            let mut fi = out.fixed_rows_mut::<3>(3 * i);
            fi += e;
            let mut fj = out.fixed_rows_mut::<3>(3 * j);
            fj -= e;
        }
        out
    }

    /// `F_m = B_m (J_oᵀ B_m)⁻¹ T` (eq. 15).
    pub fn manipulating_forces(&self, t: &Wrench) -> GraspResult<ContactForces> {
        finite_all("resultant T", t.as_slice())?;
        let f = self.manipulating(&self.normal.solve(t));
        no_overflow("manipulating forces", f.as_slice())?;
        Ok(f)
    }

    /// The exact split `F = B_g h_g + B_m h_m`: `(h_g, h_m)`.
    pub fn decompose(&self, forces: &ContactForces) -> GraspResult<(Vector3<f64>, SVector<f64, 6>)> {
        finite_all("contact forces", forces.as_slice())?;
        let h_m = self.normal.solve(&self.resultant(forces));
        let rest = forces - self.manipulating(&h_m);
        let mut bt_rest = Vector3::zeros();
        for (k, &(i, j)) in PAIRS.iter().enumerate() {
            bt_rest[k] = self.directions[k].dot(&(rest.fixed_rows::<3>(3 * i) - rest.fixed_rows::<3>(3 * j)));
        }
        let h_g = self.pair_gram_inverse * bt_rest;
        no_overflow("grasping and manipulating parameters", h_g.as_slice())?;
        no_overflow("grasping and manipulating parameters", h_m.as_slice())?;
        Ok((h_g, h_m))
    }
}
