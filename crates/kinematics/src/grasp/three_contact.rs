//! Three point contacts on a rigid object: the grasp map and the grasping and
//! manipulating forces (eqs. 4-15).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector6};

use super::error::{GraspError, GraspResult, MAX_COORDINATE, finite, finite_all, no_overflow};

/// `J_o` (9 x 6): the contacts' velocities from the object's twist `[v; w]` (eq. 9),
/// and `T = J_oᵀ F` (eq. 4).
pub type GraspMap = SMatrix<f64, 9, 6>;
/// `B_g` (9 x 3): one internal (squeezing) force per pair of contacts.
pub type GraspingBasis = SMatrix<f64, 9, 3>;
/// `B_m` (9 x 6).
pub type ManipulatingBasis = SMatrix<f64, 9, 6>;
/// The three contact forces stacked, `[f_1; f_2; f_3]` (N).
pub type ContactForces = SVector<f64, 9>;
/// A resultant `[f; N]` on the object (N, N m).
pub type Wrench = Vector6<f64>;

/// The pairs of contacts, in the order of the columns of `B_g` and of `h_g`.
pub const PAIRS: [(usize, usize); 3] = [(0, 1), (0, 2), (1, 2)];

/// Smallest triangle area (m²) of three contacts accepted as a grasp.
pub const MIN_TRIANGLE_AREA: f64 = 1e-8;

/// Smallest |det| of the 9 x 9 matrix `[B_g B_m]` accepted by [`ThreeContactGrasp::decompose`].
pub const MIN_SPLIT_DET: f64 = 1e-14;

/// Three point contacts, positions from the object's origin in the base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThreeContactGrasp {
    points: [Vector3<f64>; 3],
}

fn skew(p: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -p.z, p.y, p.z, 0.0, -p.x, -p.y, p.x, 0.0)
}

impl ThreeContactGrasp {
    /// The grasp of contacts at `points` (m, from the object's origin). Errors on a
    /// non-finite point and on coincident or collinear contacts.
    pub fn new(points: [Vector3<f64>; 3]) -> GraspResult<Self> {
        for p in &points {
            finite_all("contact position", p.as_slice())?;
            for &v in p.iter() {
                if v.abs() > MAX_COORDINATE {
                    return Err(GraspError::InvalidParameter {
                        name: "contact position",
                        value: v,
                        requirement: "within +-1e6 m",
                    });
                }
            }
        }
        let area = 0.5 * (points[1] - points[0]).cross(&(points[2] - points[0])).norm();
        if area.is_nan() || area < MIN_TRIANGLE_AREA {
            return Err(GraspError::Degenerate { area, tolerance: MIN_TRIANGLE_AREA });
        }
        Ok(Self { points })
    }

    /// The contact positions (m, from the object's origin).
    #[inline]
    pub fn points(&self) -> &[Vector3<f64>; 3] {
        &self.points
    }

    /// The unit vector from contact `i` to contact `j`.
    #[inline]
    pub fn direction(&self, i: usize, j: usize) -> Vector3<f64> {
        (self.points[j] - self.points[i]).normalize()
    }

    /// `J_o`: rows `3i..3i+3` are `[I, -[p_i]x]`, so `J_o [v; w]` are the contact
    /// velocities `v + w x p_i` and `J_oᵀ F = [sum f_i; sum p_i x f_i]` (eqs. 5-6).
    pub fn grasp_map(&self) -> GraspMap {
        let mut j = GraspMap::zeros();
        for (i, p) in self.points.iter().enumerate() {
            j.fixed_view_mut::<3, 3>(3 * i, 0).copy_from(&Matrix3::identity());
            j.fixed_view_mut::<3, 3>(3 * i, 3).copy_from(&(-skew(p)));
        }
        j
    }

    /// `T = J_oᵀ F`.
    #[inline]
    pub fn resultant(&self, forces: &ContactForces) -> Wrench {
        self.grasp_map().transpose() * forces
    }

    /// `B_g`: column k, for the pair `PAIRS[k] = (i, j)`, has `e_ij` at contact i and
    /// `e_ji` at contact j (zero elsewhere): equal and opposite forces along the line
    /// through both contacts, which give no resultant.
    pub fn grasping_basis(&self) -> GraspingBasis {
        let mut b = GraspingBasis::zeros();
        for (k, &(i, j)) in PAIRS.iter().enumerate() {
            let e = self.direction(i, j);
            b.fixed_view_mut::<3, 1>(3 * i, k).copy_from(&e);
            b.fixed_view_mut::<3, 1>(3 * j, k).copy_from(&(-e));
        }
        b
    }

    /// `B_m = W J_o` with `W = diag(w_0 I, w_1 I, w_2 I)`: `weights` finite and > 0.
    pub fn manipulating_basis(&self, weights: &[f64; 3]) -> GraspResult<ManipulatingBasis> {
        check_weights(weights)?;
        let mut b = self.grasp_map();
        for (i, &w) in weights.iter().enumerate() {
            b.fixed_rows_mut::<3>(3 * i).scale_mut(w);
        }
        Ok(b)
    }

    /// `F_m = B_m (J_oᵀ B_m)⁻¹ T` (eq. 15): contact forces whose resultant is `T`.
    pub fn manipulating_forces(&self, weights: &[f64; 3], t: &Wrench) -> GraspResult<ContactForces> {
        finite_all("resultant T", t.as_slice())?;
        let bm = self.manipulating_basis(weights)?;
        let a = self.grasp_map().transpose() * bm;
        let det = a.determinant();
        let h = a.lu().solve(t).ok_or(GraspError::Singular { name: "J_oᵀ B_m", det, tolerance: 0.0 })?;
        let f = bm * h;
        no_overflow("manipulating forces", f.as_slice())?;
        Ok(f)
    }

    /// `F_g = B_g h_g`.
    #[inline]
    pub fn grasping_forces(&self, h_g: &Vector3<f64>) -> ContactForces {
        self.grasping_basis() * h_g
    }

    /// The exact split of contact forces `F = B_g h_g + B_m h_m`: `(h_g, h_m)`, from the
    /// 9 x 9 system `[B_g B_m] [h_g; h_m] = F` (invertible for a non-degenerate grasp).
    pub fn decompose(
        &self,
        weights: &[f64; 3],
        forces: &ContactForces,
    ) -> GraspResult<(Vector3<f64>, SVector<f64, 6>)> {
        finite_all("contact forces", forces.as_slice())?;
        let mut m = SMatrix::<f64, 9, 9>::zeros();
        m.fixed_columns_mut::<3>(0).copy_from(&self.grasping_basis());
        m.fixed_columns_mut::<6>(3).copy_from(&self.manipulating_basis(weights)?);
        let lu = m.lu();
        let det = lu.determinant();
        if det.is_nan() || det.abs() < MIN_SPLIT_DET {
            return Err(GraspError::Singular { name: "[B_g B_m]", det, tolerance: MIN_SPLIT_DET });
        }
        let h = lu.solve(forces).ok_or(GraspError::Singular { name: "[B_g B_m]", det, tolerance: MIN_SPLIT_DET })?;
        no_overflow("grasping and manipulating parameters", h.as_slice())?;
        Ok((h.fixed_rows::<3>(0).into_owned(), h.fixed_rows::<6>(3).into_owned()))
    }
}

/// The weights of `B_m = W J_o` (one per contact): finite, in (0, 1e6].
pub(crate) fn check_weights(weights: &[f64; 3]) -> GraspResult<()> {
    for &w in weights {
        finite("manipulating weight", w)?;
        if w <= 0.0 || w > 1e6 {
            return Err(GraspError::InvalidParameter {
                name: "manipulating weight",
                value: w,
                requirement: "in (0, 1e6]",
            });
        }
    }
    Ok(())
}
