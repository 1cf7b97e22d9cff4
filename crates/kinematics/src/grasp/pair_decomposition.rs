//! Eq. 22: a measured fingertip force written along the unit vectors from its contact
//! to three others, `f = a e_14 + b e_13 + c e_12`.

use nalgebra::{LU, Matrix3, U3, Vector3};

use super::error::{GraspError, GraspResult, finite_all, no_overflow};

/// Smallest |det [e_a e_b e_c]| accepted: below it the three directions are (nearly)
/// coplanar and the components are not determined.
pub const MIN_DIRECTION_DET: f64 = 1e-6;

/// The components `(a, b, c)` of `f` along the directions `e` (each normalised here):
/// `f = a e[0] + b e[1] + c e[2]`. Errors when an input is not finite, a direction is
/// zero, or the directions are coplanar.
pub fn decompose_along(f: &Vector3<f64>, e: &[Vector3<f64>; 3]) -> GraspResult<Vector3<f64>> {
    finite_all("fingertip force", f.as_slice())?;
    DirectionBasis::new(e)?.components(f)
}

/// Three directions normalised and factorised once, for several forces along them (the
/// same figures as [`decompose_along`], bit for bit).
#[derive(Debug, Clone, Copy)]
pub struct DirectionBasis {
    lu: LU<f64, U3, U3>,
    det: f64,
}

impl DirectionBasis {
    /// The basis of `e` (each normalised here); errors as [`decompose_along`] does on
    /// the directions.
    pub fn new(e: &[Vector3<f64>; 3]) -> GraspResult<Self> {
        let mut m = Matrix3::zeros();
        for (k, d) in e.iter().enumerate() {
            finite_all("inter-contact direction", d.as_slice())?;
            // Scaled by its largest entry first: the norm of 1e300-sized entries overflows.
            let scale = d.amax();
            let n = if scale > 0.0 { (d / scale).norm() * scale } else { 0.0 };
            if !(n > 0.0 && n.is_finite()) {
                return Err(GraspError::InvalidParameter {
                    name: "|inter-contact direction|",
                    value: n,
                    requirement: "> 0",
                });
            }
            m.set_column(k, &((d / scale) / (n / scale)));
        }
        let det = m.determinant();
        if det.abs() < MIN_DIRECTION_DET {
            return Err(GraspError::Singular { name: "[e_14 e_13 e_12]", det, tolerance: MIN_DIRECTION_DET });
        }
        Ok(Self { lu: m.lu(), det })
    }

    /// The components of `f` along the basis.
    pub fn components(&self, f: &Vector3<f64>) -> GraspResult<Vector3<f64>> {
        finite_all("fingertip force", f.as_slice())?;
        let singular = GraspError::Singular { name: "[e_14 e_13 e_12]", det: self.det, tolerance: MIN_DIRECTION_DET };
        let out = self.lu.solve(f).ok_or(singular)?;
        no_overflow("eq. 22 components", out.as_slice())?;
        Ok(out)
    }
}
