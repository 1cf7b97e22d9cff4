//! `PlanarFinger` for Python: argument conversion and error mapping around
//! `regrasp_kinematics::PlanarFinger`.

use nalgebra::Vector2;
use pyo3::prelude::*;
use pyo3::types::PyType;
use regrasp_kinematics::{self as kin, Side, finite_joints, finite_state};

use crate::convert::{Matrix, Obj, Vector, choice, matrix_to_py, to_py, vector};
use crate::errors::pyresult;
use crate::scoop::ELBOWS;

const SIDES: [(&str, Side); 2] = [("left", Side::Left), ("right", Side::Right)];

fn side_to_str(side: Side) -> &'static str {
    SIDES.iter().find(|(_, s)| *s == side).map_or("left", |(n, _)| n)
}

fn mat2<'py, const N: usize>(py: Python<'py>, m: &nalgebra::SMatrix<f64, N, N>) -> Matrix<'py> {
    matrix_to_py(py, N, N, |i, j| m[(i, j)])
}

/// A planar 2-DoF finger with a hemispherical tip (Fig. 3 of "Dynamic In-Hand Regrasping
/// Using a High-Speed Robot Hand and High-Speed Vision").
///
/// Lengths in metres, angles in radians. Frame R: x away from the palm, y across it;
/// the left finger's base is at (0, +base_offset), the right one's at (0, -base_offset).
/// A positive joint rate turns a link clockwise, as in the paper's matrix A.
#[pyclass(name = "PlanarFinger", module = "regrasp._native", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyPlanarFinger {
    pub inner: kin::PlanarFinger,
}

#[pymethods]
impl PyPlanarFinger {
    #[new]
    #[pyo3(signature = (l1, l2, tip_radius, base_offset, side, singular_tolerance = 1e-4))]
    fn new(l1: f64, l2: f64, tip_radius: f64, base_offset: f64, side: &str, singular_tolerance: f64) -> PyResult<Self> {
        let finger = pyresult(kin::PlanarFinger::new(l1, l2, tip_radius, base_offset, choice("side", side, &SIDES)?))?;
        Ok(Self { inner: pyresult(finger.with_singular_tolerance(singular_tolerance))? })
    }

    /// The finger of the paper, section 4.1: L1 = 0.0635, L2 = 0.0365, r = 0.0085, d = 0.045 m.
    #[classmethod]
    fn paper(_cls: &Bound<'_, PyType>, side: &str) -> PyResult<Self> {
        Ok(Self { inner: kin::PlanarFinger::paper(choice("side", side, &SIDES)?) })
    }

    #[getter]
    fn l1(&self) -> f64 {
        self.inner.l1()
    }
    #[getter]
    fn l2(&self) -> f64 {
        self.inner.l2()
    }
    #[getter]
    fn tip_radius(&self) -> f64 {
        self.inner.tip_radius()
    }
    #[getter]
    fn base_offset(&self) -> f64 {
        self.inner.base_offset()
    }
    #[getter]
    fn side(&self) -> &'static str {
        side_to_str(self.inner.side())
    }
    #[getter]
    fn singular_tolerance(&self) -> f64 {
        self.inner.singular_tolerance()
    }

    /// Position (2,) of joint 1, the finger base, in frame R.
    fn base<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.base().as_slice())
    }

    /// Position (2,) of joint 2 in frame R.
    fn joint2<'py>(&self, py: Python<'py>, theta1: f64, theta2: f64) -> PyResult<Vector<'py>> {
        Ok(to_py(py, self.inner.joint2(&pyresult(finite_joints(theta1, theta2))?).as_slice()))
    }

    /// Centre (2,) of the hemispherical tip in frame R.
    fn tip_center<'py>(&self, py: Python<'py>, theta1: f64, theta2: f64) -> PyResult<Vector<'py>> {
        Ok(to_py(py, self.inner.tip_center(&pyresult(finite_joints(theta1, theta2))?).as_slice()))
    }

    /// Jacobian (2, 2) of the tip centre with respect to (theta1, theta2).
    fn tip_jacobian<'py>(&self, py: Python<'py>, theta1: f64, theta2: f64) -> PyResult<Matrix<'py>> {
        Ok(mat2(py, &self.inner.tip_jacobian(&pyresult(finite_joints(theta1, theta2))?)))
    }

    /// Joint angles (2,) that put the tip centre at `target`; `elbow` is "positive" or
    /// "negative" (the sign of theta2), by default the branch this side grasps with.
    #[pyo3(signature = (target, elbow = None))]
    fn tip_center_ik<'py>(&self, py: Python<'py>, target: &Obj<'py>, elbow: Option<&str>) -> PyResult<Vector<'py>> {
        let elbow = elbow.map(|e| choice("elbow", e, &ELBOWS)).transpose()?;
        let elbow = elbow.unwrap_or_else(|| self.inner.side().grasping_elbow());
        let q = pyresult(self.inner.tip_center_ik(&vector::<2>("target", target)?, elbow))?;
        Ok(to_py(py, q.as_slice()))
    }

    /// Angle theta_F (rad) of the contact point on the hemisphere from link 2's axis (eq. 3).
    fn theta_f(&self, theta1: f64, theta2: f64, theta_obj: f64) -> PyResult<f64> {
        let (q, theta_obj) = pyresult(finite_state(theta1, theta2, theta_obj))?;
        Ok(self.inner.theta_f(&q, theta_obj))
    }

    /// Contact point (2,) in frame R for the object angle `theta_obj`.
    fn contact_point<'py>(&self, py: Python<'py>, theta1: f64, theta2: f64, theta_obj: f64) -> PyResult<Vector<'py>> {
        let (q, theta_obj) = pyresult(finite_state(theta1, theta2, theta_obj))?;
        Ok(to_py(py, self.inner.contact_point(&q, theta_obj).as_slice()))
    }

    /// The rolling-contact matrix A (3, 3) of eqs. 4-8.
    fn rolling_jacobian<'py>(
        &self,
        py: Python<'py>,
        theta1: f64,
        theta2: f64,
        theta_obj: f64,
    ) -> PyResult<Matrix<'py>> {
        let (q, theta_obj) = pyresult(finite_state(theta1, theta2, theta_obj))?;
        Ok(mat2(py, &self.inner.rolling_jacobian(&q, theta_obj)))
    }

    /// det A in closed form (eq. 11), in metres.
    fn rolling_det(&self, theta1: f64, theta2: f64, theta_obj: f64) -> PyResult<f64> {
        let (q, theta_obj) = pyresult(finite_state(theta1, theta2, theta_obj))?;
        Ok(self.inner.rolling_det(&q, theta_obj))
    }

    /// (theta1_dot, theta2_dot, sigma) (3,) = A^-1 V (eq. 10) for the object's rotation
    /// centre `center` = (Ox, Oy) and `velocity` = (Ox_dot, Oy_dot, omega).
    ///
    /// Raises SingularConfiguration where |det A| < singular_tolerance.
    fn rolling_ik<'py>(
        &self,
        py: Python<'py>,
        theta1: f64,
        theta2: f64,
        theta_obj: f64,
        center: &Obj<'py>,
        velocity: &Obj<'py>,
    ) -> PyResult<Vector<'py>> {
        let x = pyresult(self.inner.rolling_ik(
            &Vector2::new(theta1, theta2),
            theta_obj,
            &vector::<2>("center", center)?,
            &vector::<3>("velocity", velocity)?,
        ))?;
        Ok(to_py(py, x.as_slice()))
    }

    /// Rotation in place about `center` at `omega` (eq. 13): (theta1_dot, theta2_dot, sigma).
    fn rotate_in_place<'py>(
        &self,
        py: Python<'py>,
        theta1: f64,
        theta2: f64,
        theta_obj: f64,
        center: &Obj<'py>,
        omega: f64,
    ) -> PyResult<Vector<'py>> {
        let x = pyresult(self.inner.rotate_in_place(
            &Vector2::new(theta1, theta2),
            theta_obj,
            &vector::<2>("center", center)?,
            omega,
        ))?;
        Ok(to_py(py, x.as_slice()))
    }

    /// The principal theta2 (rad, in (-pi/2, pi/2)) at which A is singular for `theta_f`.
    fn singular_theta2(&self, theta_f: f64) -> PyResult<f64> {
        pyresult(self.inner.singular_theta2(theta_f))
    }

    fn __repr__(&self) -> String {
        self.inner.to_string()
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyPlanarFinger>()
}
