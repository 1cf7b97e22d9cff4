//! `SerialChain` for Python: argument conversion and error mapping around
//! `regrasp_kinematics::serial_chain` and `regrasp_control::dynamics`.

use nalgebra::{Matrix3, Vector3};
use pyo3::prelude::*;
use regrasp_control::dynamics::{self as dy, PARAMETER_NAMES, PARAMS_PER_LINK};
use regrasp_kinematics::serial_chain::{IkOptions, JointVector, MAX_DOF, MjcfTree, NamedChain, SerialChain};

use crate::convert::{
    Int, Matrix, Obj, Vector, from_mapping, joint_vector, matrix, matrix_to_py, read_floats, to_py, vector,
};
use crate::errors::pyresult;

// ---- the class -----------------------------------------------------------------------

/// A serial chain of hinge and slide joints built from an MJCF body tree, with its
/// inertial parameters: kinematics (world frame) and rigid-body dynamics.
#[pyclass(name = "SerialChain", module = "regrasp._native", frozen)]
#[derive(Clone)]
pub struct PySerialChain {
    pub named: NamedChain,
}

impl PySerialChain {
    fn chain(&self) -> &SerialChain {
        &self.named.chain
    }

    fn q(&self, name: &str, obj: &Obj<'_>) -> PyResult<JointVector> {
        joint_vector(name, obj, self.chain().dof())
    }

    fn out<'py>(&self, py: Python<'py>, v: &JointVector) -> Vector<'py> {
        to_py(py, &v.as_slice()[..self.chain().dof()])
    }
}

#[pymethods]
impl PySerialChain {
    /// The chain from `base_body` to `tip_site` of an MJCF body tree: a mapping of
    /// `bodies`, `joints` and `sites` (lists of mappings of their fields) and `gravity`
    /// (use :func:`regrasp.models.chain_from_mjcf`, which gathers them from MuJoCo).
    #[staticmethod]
    fn from_mjcf(tree: &Obj<'_>, base_body: &str, tip_site: &str) -> PyResult<Self> {
        Ok(Self { named: pyresult(from_mapping::<MjcfTree>(tree)?.serial_chain(base_body, tip_site))? })
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.chain().dof()
    }
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.named.joint_names.clone()
    }
    #[getter]
    fn base_body(&self) -> &str {
        &self.named.base_body
    }
    #[getter]
    fn tip_site(&self) -> &str {
        &self.named.tip_site
    }
    /// Gravity (3,) in the world frame, m/s^2.
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.chain().gravity().as_slice())
    }
    /// Joint ranges (dof, 2), infinite for unlimited joints.
    #[getter]
    fn joint_ranges<'py>(&self, py: Python<'py>) -> Matrix<'py> {
        let links = self.chain().links();
        matrix_to_py(py, links.len(), 2, |i, j| links[i].range[j])
    }
    /// Names of the entries of :attr:`parameters`, ``"<joint>.<parameter>"``.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.named.joint_names.iter().flat_map(|j| PARAMETER_NAMES.iter().map(move |p| format!("{j}.{p}"))).collect()
    }
    /// The dynamic parameters (13 dof,): per link, in its joint frame, mass, first
    /// moment (3), inertia about the joint origin (xx, yy, zz, xy, xz, yz), armature,
    /// damping, friction.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> Vector<'py> {
        let p = dy::parameter_vector(self.chain());
        to_py(py, &p.as_slice()[..PARAMS_PER_LINK * self.chain().dof()])
    }

    /// The same chain with other dynamic parameters (an identified model).
    fn with_parameters(&self, parameters: &Obj<'_>) -> PyResult<Self> {
        let mut p = vec![0.0; PARAMS_PER_LINK * self.chain().dof()];
        read_floats("parameters", parameters, &mut p)?;
        let chain = pyresult(dy::with_parameter_vector(self.chain(), &p))?;
        Ok(Self { named: NamedChain { chain, ..self.named.clone() } })
    }

    /// Tip position (3,) and rotation matrix (3, 3) in the world frame.
    fn forward_kinematics<'py>(&self, py: Python<'py>, q: &Obj<'py>) -> PyResult<(Vector<'py>, Matrix<'py>)> {
        let (p, r) = pyresult(self.chain().forward_kinematics(&self.q("q", q)?))?;
        Ok((to_py(py, p.as_slice()), matrix_to_py(py, 3, 3, |i, j| r[(i, j)])))
    }

    /// Geometric Jacobian (6, dof) of the tip, world frame, rows [linear; angular].
    fn jacobian<'py>(&self, py: Python<'py>, q: &Obj<'py>) -> PyResult<Matrix<'py>> {
        let j = pyresult(self.chain().jacobian(&self.q("q", q)?))?;
        Ok(matrix_to_py(py, 6, self.chain().dof(), |r, c| j[(r, c)]))
    }

    /// J̇(q, qd) qd (6,), world frame, rows [linear; angular].
    fn jacobian_dot_qdot<'py>(&self, py: Python<'py>, q: &Obj<'py>, qd: &Obj<'py>) -> PyResult<Vector<'py>> {
        let v = pyresult(self.chain().jacobian_dot_qdot(&self.q("q", q)?, &self.q("qd", qd)?))?;
        Ok(to_py(py, v.as_slice()))
    }

    /// Joint values (dof,) putting the tip at `target_pos` (and `target_rot`, when
    /// given) by damped least squares from `q0` (zeros by default), within the joint
    /// ranges. Raises IkNotConverged when the error stays above `tolerance`.
    #[pyo3(signature = (target_pos, target_rot = None, q0 = None, *, max_iterations = Int(200), tolerance = 1e-10, damping = 1e-3, max_step = 0.5))]
    #[pyo3(
        text_signature = "($self, target_pos, target_rot=None, q0=None, *, max_iterations=200, tolerance=1e-10, damping=1e-3, max_step=0.5)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target_pos: &Obj<'py>,
        target_rot: Option<&Obj<'py>>,
        q0: Option<&Obj<'py>>,
        max_iterations: Int<usize>,
        tolerance: f64,
        damping: f64,
        max_step: f64,
    ) -> PyResult<Vector<'py>> {
        let max_iterations = max_iterations.0;
        let pos: Vector3<f64> = vector::<3>("target_pos", target_pos)?;
        let rot = target_rot.map(|r| matrix("target_rot", r, 3, 3)).transpose()?;
        let rot = rot.map(|m| Matrix3::from_row_slice(&m));
        let q0 = q0.map(|q| self.q("q0", q)).transpose()?.unwrap_or_else(JointVector::zeros);
        let options = IkOptions { max_iterations, tolerance, damping, max_step };
        let sol = pyresult(self.chain().ik(&pos, rot.as_ref(), &q0, &options))?;
        Ok(self.out(py, &sol.q))
    }

    /// Rigid-body inverse dynamics (dof,) M(q) qdd + C(q, qd) qd + g(q), like
    /// mujoco.mj_rne: no armature, damping or friction.
    fn rnea<'py>(&self, py: Python<'py>, q: &Obj<'py>, qd: &Obj<'py>, qdd: &Obj<'py>) -> PyResult<Vector<'py>> {
        let tau = pyresult(dy::rnea(self.chain(), &self.q("q", q)?, &self.q("qd", qd)?, &self.q("qdd", qdd)?))?;
        Ok(self.out(py, &tau))
    }

    /// Motor torques (dof,) H(q) qdd + C qd + g + damping qd + Coulomb friction, H with
    /// armature.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Obj<'py>,
        qd: &Obj<'py>,
        qdd: &Obj<'py>,
    ) -> PyResult<Vector<'py>> {
        let tau = pyresult(dy::inverse_dynamics(
            &self.named.chain,
            &self.q("q", q)?,
            &self.q("qd", qd)?,
            &self.q("qdd", qdd)?,
        ))?;
        Ok(self.out(py, &tau))
    }

    /// Joint-space mass matrix (dof, dof) by CRBA, armature on the diagonal (mj_fullM).
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Obj<'py>) -> PyResult<Matrix<'py>> {
        let h = pyresult(dy::mass_matrix(self.chain(), &self.q("q", q)?))?;
        let n = self.chain().dof();
        Ok(matrix_to_py(py, n, n, |i, j| h[(i, j)]))
    }

    /// C(q, qd) qd + g(q) (dof,), MuJoCo's qfrc_bias.
    fn bias_forces<'py>(&self, py: Python<'py>, q: &Obj<'py>, qd: &Obj<'py>) -> PyResult<Vector<'py>> {
        let tau = pyresult(dy::bias_forces(self.chain(), &self.q("q", q)?, &self.q("qd", qd)?))?;
        Ok(self.out(py, &tau))
    }

    /// g(q) (dof,): the torques that hold the chain still.
    fn gravity_forces<'py>(&self, py: Python<'py>, q: &Obj<'py>) -> PyResult<Vector<'py>> {
        let tau = pyresult(dy::gravity_forces(self.chain(), &self.q("q", q)?))?;
        Ok(self.out(py, &tau))
    }

    /// Damping and Coulomb friction torques (dof,) the motors overcome at `qd`.
    fn joint_losses<'py>(&self, py: Python<'py>, qd: &Obj<'py>) -> PyResult<Vector<'py>> {
        let tau = pyresult(dy::joint_losses(self.chain(), &self.q("qd", qd)?))?;
        Ok(self.out(py, &tau))
    }

    /// The regressor Y (dof, 13 dof) with inverse_dynamics(q, qd, qdd) = Y @ parameters.
    fn regressor<'py>(&self, py: Python<'py>, q: &Obj<'py>, qd: &Obj<'py>, qdd: &Obj<'py>) -> PyResult<Matrix<'py>> {
        let y = pyresult(dy::regressor(self.chain(), &self.q("q", q)?, &self.q("qd", qd)?, &self.q("qdd", qdd)?))?;
        let n = self.chain().dof();
        Ok(matrix_to_py(py, n, PARAMS_PER_LINK * n, |i, j| y[(i, j)]))
    }

    fn __repr__(&self) -> String {
        self.named.to_string()
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("MAX_DOF", MAX_DOF)?;
    m.add_class::<PySerialChain>()
}
