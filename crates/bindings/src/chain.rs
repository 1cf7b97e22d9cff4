//! `SerialChain` for Python: argument conversion and error mapping around
//! `regrasp_kinematics::serial_chain` and `regrasp_control::dynamics`.

use nalgebra::{Matrix3, Vector3};
use numpy::ndarray::Array2;
use numpy::{
    AllowTypeChange, PyArray1, PyArray2, PyArrayDyn, PyArrayLike1, PyArrayLike2, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::create_exception;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PySequence, PyString};
use regrasp_control::dynamics::{self as dy, DynamicsError, PARAMETER_NAMES, PARAMS_PER_LINK};
use regrasp_kinematics::serial_chain::{
    ChainError, IkOptions, JointVector, MAX_DOF, MjcfBody, MjcfJoint, MjcfJointType, MjcfSite, MjcfTree, SerialChain,
};

use crate::errors::{IntoPyErr, RegraspError, pyresult};

create_exception!(
    regrasp,
    IkNotConverged,
    RegraspError,
    "Damped-least-squares inverse kinematics stopped above its tolerance: the target may be out of reach."
);

impl IntoPyErr for ChainError {
    fn into_pyerr(self) -> PyErr {
        match self {
            ChainError::IkNotConverged { .. } => IkNotConverged::new_err(self.to_string()),
            _ => PyValueError::new_err(self.to_string()),
        }
    }
}

impl IntoPyErr for DynamicsError {
    fn into_pyerr(self) -> PyErr {
        match self {
            DynamicsError::Chain(e) => e.into_pyerr(),
            _ => PyValueError::new_err(self.to_string()),
        }
    }
}

// ---- conversion ----------------------------------------------------------------------

/// A length-`n` float vector (a 1-D array or a sequence) named `name`, zero-padded.
pub fn joint_vector(name: &str, obj: &Bound<'_, PyAny>, n: usize) -> PyResult<JointVector> {
    let mut out = JointVector::zeros();
    if let Ok(array) = obj.cast::<PyArray1<f64>>() {
        if array.len() != n {
            return Err(shape_error(name, n, &format!("({},)", array.len())));
        }
        // SAFETY: the GIL is held and the data is copied out before any Python code runs.
        if let Ok(slice) = unsafe { array.as_slice() } {
            out.as_mut_slice()[..n].copy_from_slice(slice);
            return Ok(out);
        }
        for (slot, v) in out.iter_mut().zip(array.readonly().as_array().iter()) {
            *slot = *v;
        }
        return Ok(out);
    }
    if let Ok(array) = obj.cast::<PyArrayDyn<f64>>() {
        return Err(shape_error(name, n, &format!("{:?}", array.shape())));
    }
    if let Ok(array) = obj.cast::<PyUntypedArray>() {
        // Another dtype (int, float32, ...): let numpy convert it, as np.asarray would.
        if array.ndim() != 1 || array.len() != n {
            return Err(shape_error(name, n, &format!("{:?}", array.shape())));
        }
        let converted: PyArrayLike1<'_, f64, AllowTypeChange> = obj
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("{name} must hold floats, got dtype {}", array.dtype())))?;
        for (slot, v) in out.iter_mut().zip(converted.as_array().iter()) {
            *slot = *v;
        }
        return Ok(out);
    }
    if obj.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(format!("{name} must be a sequence of {n} floats, got a str")));
    }
    let seq = obj.cast::<PySequence>().map_err(|_| {
        PyTypeError::new_err(format!("{name} must be a sequence of {n} floats, got {}", type_name(obj)))
    })?;
    let len = seq.len()?;
    if len != n {
        return Err(shape_error(name, n, &format!("({len},)")));
    }
    for i in 0..n {
        let item = seq.get_item(i)?;
        out[i] = item
            .extract::<f64>()
            .map_err(|_| PyTypeError::new_err(format!("{name}[{i}] must be a float, got {}", type_name(&item))))?;
    }
    Ok(out)
}

fn shape_error(name: &str, n: usize, got: &str) -> PyErr {
    PyValueError::new_err(format!("{name} must have shape ({n},), got {got}"))
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "an object".to_owned())
}

fn vec3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    Ok(joint_vector(name, obj, 3)?.fixed_rows::<3>(0).into_owned())
}

fn mat3(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<Matrix3<f64>> {
    let a: PyArrayLike2<'_, f64, AllowTypeChange> = obj
        .extract()
        .map_err(|_| PyTypeError::new_err(format!("{name} must be a (3, 3) float array, got {}", type_name(obj))))?;
    let v = a.as_array();
    if v.shape() != [3, 3] {
        return Err(PyValueError::new_err(format!("{name} must have shape (3, 3), got {:?}", v.shape())));
    }
    Ok(Matrix3::from_fn(|i, j| v[(i, j)]))
}

fn out_vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

fn out_matrix<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    f: impl Fn(usize, usize) -> f64,
) -> Bound<'py, PyArray2<f64>> {
    PyArray2::from_owned_array(py, Array2::from_shape_fn((rows, cols), |(i, j)| f(i, j)))
}

// ---- building from MuJoCo's arrays ---------------------------------------------------

fn item<'py>(d: &Bound<'py, PyDict>, group: &str, key: &str) -> PyResult<Bound<'py, PyAny>> {
    d.get_item(key)?.ok_or_else(|| PyValueError::new_err(format!("{group} is missing the entry {key:?}")))
}

fn rows<const C: usize>(d: &Bound<'_, PyDict>, group: &str, key: &str, n: usize) -> PyResult<Vec<[f64; C]>> {
    let a: PyArrayLike2<'_, f64, AllowTypeChange> = item(d, group, key)?.extract()?;
    let v = a.as_array();
    if v.shape() != [n, C] {
        return Err(PyValueError::new_err(format!("{group}[{key:?}] must have shape ({n}, {C}), got {:?}", v.shape())));
    }
    Ok((0..n).map(|i| std::array::from_fn(|j| v[(i, j)])).collect())
}

fn column(d: &Bound<'_, PyDict>, group: &str, key: &str, n: usize) -> PyResult<Vec<f64>> {
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = item(d, group, key)?.extract()?;
    let v = a.as_array();
    if v.len() != n {
        return Err(PyValueError::new_err(format!("{group}[{key:?}] must have shape ({n},), got ({},)", v.len())));
    }
    Ok(v.to_vec())
}

fn indices(d: &Bound<'_, PyDict>, group: &str, key: &str, n: usize) -> PyResult<Vec<i64>> {
    let v: Vec<i64> = item(d, group, key)?.extract()?;
    if v.len() != n {
        return Err(PyValueError::new_err(format!("{group}[{key:?}] must have {n} entries, got {}", v.len())));
    }
    Ok(v)
}

fn index(group: &str, key: &str, v: i64) -> PyResult<usize> {
    usize::try_from(v).map_err(|_| PyValueError::new_err(format!("{group}[{key:?}] holds a negative index {v}")))
}

fn tree_from_dicts(
    bodies: &Bound<'_, PyDict>,
    joints: &Bound<'_, PyDict>,
    sites: &Bound<'_, PyDict>,
    gravity: &Bound<'_, PyAny>,
) -> PyResult<MjcfTree> {
    let names: Vec<String> = item(bodies, "bodies", "name")?.extract()?;
    let nb = names.len();
    let parent = indices(bodies, "bodies", "parent", nb)?;
    let (pos, quat) = (rows::<3>(bodies, "bodies", "pos", nb)?, rows::<4>(bodies, "bodies", "quat", nb)?);
    let (ipos, iquat) = (rows::<3>(bodies, "bodies", "ipos", nb)?, rows::<4>(bodies, "bodies", "iquat", nb)?);
    let mass = column(bodies, "bodies", "mass", nb)?;
    let inertia = rows::<3>(bodies, "bodies", "inertia", nb)?;
    let mut body_list = Vec::with_capacity(nb);
    for i in 0..nb {
        body_list.push(MjcfBody {
            name: names[i].clone(),
            parent: index("bodies", "parent", parent[i])?,
            pos: pos[i],
            quat: quat[i],
            ipos: ipos[i],
            iquat: iquat[i],
            mass: mass[i],
            inertia: inertia[i],
        });
    }

    let jnames: Vec<String> = item(joints, "joints", "name")?.extract()?;
    let nj = jnames.len();
    let kind = indices(joints, "joints", "type", nj)?;
    let body = indices(joints, "joints", "body", nj)?;
    let (jpos, axis) = (rows::<3>(joints, "joints", "pos", nj)?, rows::<3>(joints, "joints", "axis", nj)?);
    let qpos0 = column(joints, "joints", "qpos0", nj)?;
    let hold = column(joints, "joints", "hold", nj)?;
    let range = rows::<2>(joints, "joints", "range", nj)?;
    let limited: Vec<bool> = item(joints, "joints", "limited")?.extract()?;
    if limited.len() != nj {
        return Err(PyValueError::new_err(format!(
            "joints[\"limited\"] must have {nj} entries, got {}",
            limited.len()
        )));
    }
    let armature = column(joints, "joints", "armature", nj)?;
    let damping = column(joints, "joints", "damping", nj)?;
    let frictionloss = column(joints, "joints", "frictionloss", nj)?;
    let mut joint_list = Vec::with_capacity(nj);
    for i in 0..nj {
        joint_list.push(MjcfJoint {
            name: jnames[i].clone(),
            kind: MjcfJointType::from_code(kind[i]).ok_or_else(|| {
                PyValueError::new_err(format!("joint {:?} has an unknown type code {}", jnames[i], kind[i]))
            })?,
            body: index("joints", "body", body[i])?,
            pos: jpos[i],
            axis: axis[i],
            qpos0: qpos0[i],
            hold: hold[i],
            range: limited[i].then_some(range[i]),
            armature: armature[i],
            damping: damping[i],
            frictionloss: frictionloss[i],
        });
    }

    let snames: Vec<String> = item(sites, "sites", "name")?.extract()?;
    let ns = snames.len();
    let sbody = indices(sites, "sites", "body", ns)?;
    let (spos, squat) = (rows::<3>(sites, "sites", "pos", ns)?, rows::<4>(sites, "sites", "quat", ns)?);
    let mut site_list = Vec::with_capacity(ns);
    for i in 0..ns {
        site_list.push(MjcfSite {
            name: snames[i].clone(),
            body: index("sites", "body", sbody[i])?,
            pos: spos[i],
            quat: squat[i],
        });
    }
    let g = vec3("gravity", gravity)?;
    Ok(MjcfTree { bodies: body_list, joints: joint_list, sites: site_list, gravity: [g.x, g.y, g.z] })
}

// ---- the class -----------------------------------------------------------------------

/// A serial chain of hinge and slide joints built from an MJCF body tree, with its
/// inertial parameters: kinematics (world frame) and rigid-body dynamics.
#[pyclass(name = "SerialChain", module = "regrasp._native", frozen)]
#[derive(Clone)]
pub struct PySerialChain {
    pub chain: SerialChain,
    joint_names: Vec<String>,
    base_body: String,
    tip_site: String,
}

impl PySerialChain {
    fn q(&self, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<JointVector> {
        joint_vector(name, obj, self.chain.dof())
    }

    fn out<'py>(&self, py: Python<'py>, v: &JointVector) -> Bound<'py, PyArray1<f64>> {
        out_vector(py, &v.as_slice()[..self.chain.dof()])
    }
}

#[pymethods]
impl PySerialChain {
    /// The chain from `base_body` to `tip_site` of a body tree given as MuJoCo's compiled
    /// arrays (use :func:`regrasp.models.chain_from_mjcf`, which gathers them).
    #[staticmethod]
    fn from_mjcf_arrays(
        bodies: &Bound<'_, PyDict>,
        joints: &Bound<'_, PyDict>,
        sites: &Bound<'_, PyDict>,
        gravity: &Bound<'_, PyAny>,
        base_body: &str,
        tip_site: &str,
    ) -> PyResult<Self> {
        let tree = tree_from_dicts(bodies, joints, sites, gravity)?;
        let named = pyresult(tree.serial_chain(base_body, tip_site))?;
        Ok(Self {
            chain: named.chain,
            joint_names: named.joint_names,
            base_body: named.base_body,
            tip_site: named.tip_site,
        })
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.chain.dof()
    }
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.joint_names.clone()
    }
    #[getter]
    fn base_body(&self) -> &str {
        &self.base_body
    }
    #[getter]
    fn tip_site(&self) -> &str {
        &self.tip_site
    }
    /// Gravity (3,) in the world frame, m/s^2.
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        out_vector(py, self.chain.gravity().as_slice())
    }
    /// Joint ranges (dof, 2), infinite for unlimited joints.
    #[getter]
    fn joint_ranges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let links = self.chain.links();
        out_matrix(py, links.len(), 2, |i, j| links[i].range[j])
    }
    /// Names of the entries of :attr:`parameters`, ``"<joint>.<parameter>"``.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.joint_names.iter().flat_map(|j| PARAMETER_NAMES.iter().map(move |p| format!("{j}.{p}"))).collect()
    }
    /// The dynamic parameters (13 dof,): per link, in its joint frame, mass, first
    /// moment (3), inertia about the joint origin (xx, yy, zz, xy, xz, yz), armature,
    /// damping, friction.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let p = dy::parameter_vector(&self.chain);
        out_vector(py, &p.as_slice()[..PARAMS_PER_LINK * self.chain.dof()])
    }

    /// The same chain with other dynamic parameters (an identified model).
    fn with_parameters(&self, parameters: &Bound<'_, PyAny>) -> PyResult<Self> {
        let n = PARAMS_PER_LINK * self.chain.dof();
        let a: PyArrayLike1<'_, f64, AllowTypeChange> = parameters.extract().map_err(|_| {
            PyTypeError::new_err(format!("parameters must be a 1-D float array, got {}", type_name(parameters)))
        })?;
        let v = a.as_array();
        if v.len() != n {
            return Err(PyValueError::new_err(format!("parameters must have shape ({n},), got ({},)", v.len())));
        }
        let chain = pyresult(dy::with_parameter_vector(&self.chain, &v.to_vec()))?;
        Ok(Self { chain, ..self.clone() })
    }

    /// Tip position (3,) and rotation matrix (3, 3) in the world frame.
    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>)> {
        let (p, r) = pyresult(self.chain.forward_kinematics(&self.q("q", q)?))?;
        Ok((out_vector(py, p.as_slice()), out_matrix(py, 3, 3, |i, j| r[(i, j)])))
    }

    /// Geometric Jacobian (6, dof) of the tip, world frame, rows [linear; angular].
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let j = pyresult(self.chain.jacobian(&self.q("q", q)?))?;
        Ok(out_matrix(py, 6, self.chain.dof(), |r, c| j[(r, c)]))
    }

    /// J̇(q, qd) qd (6,), world frame, rows [linear; angular].
    fn jacobian_dot_qdot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let v = pyresult(self.chain.jacobian_dot_qdot(&self.q("q", q)?, &self.q("qd", qd)?))?;
        Ok(out_vector(py, v.as_slice()))
    }

    /// Joint values (dof,) putting the tip at `target_pos` (and `target_rot`, when
    /// given) by damped least squares from `q0` (zeros by default), within the joint
    /// ranges. Raises IkNotConverged when the error stays above `tolerance`.
    #[pyo3(signature = (target_pos, target_rot = None, q0 = None, *, max_iterations = 200, tolerance = 1e-10, damping = 1e-3, max_step = 0.5))]
    #[allow(clippy::too_many_arguments)]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target_pos: &Bound<'py, PyAny>,
        target_rot: Option<&Bound<'py, PyAny>>,
        q0: Option<&Bound<'py, PyAny>>,
        max_iterations: usize,
        tolerance: f64,
        damping: f64,
        max_step: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let pos = vec3("target_pos", target_pos)?;
        let rot = target_rot.map(|r| mat3("target_rot", r)).transpose()?;
        let q0 = match q0 {
            Some(q) => self.q("q0", q)?,
            None => JointVector::zeros(),
        };
        let options = IkOptions { max_iterations, tolerance, damping, max_step };
        let sol = pyresult(self.chain.ik(&pos, rot.as_ref(), &q0, &options))?;
        Ok(self.out(py, &sol.q))
    }

    /// Rigid-body inverse dynamics (dof,) M(q) qdd + C(q, qd) qd + g(q), like
    /// mujoco.mj_rne: no armature, damping or friction.
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let tau = pyresult(dy::rnea(&self.chain, &self.q("q", q)?, &self.q("qd", qd)?, &self.q("qdd", qdd)?))?;
        Ok(self.out(py, &tau))
    }

    /// Motor torques (dof,) H(q) qdd + C qd + g + damping qd + Coulomb friction, H with
    /// armature.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let tau =
            pyresult(dy::inverse_dynamics(&self.chain, &self.q("q", q)?, &self.q("qd", qd)?, &self.q("qdd", qdd)?))?;
        Ok(self.out(py, &tau))
    }

    /// Joint-space mass matrix (dof, dof) by CRBA, armature on the diagonal (mj_fullM).
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let h = pyresult(dy::mass_matrix(&self.chain, &self.q("q", q)?))?;
        let n = self.chain.dof();
        Ok(out_matrix(py, n, n, |i, j| h[(i, j)]))
    }

    /// C(q, qd) qd + g(q) (dof,), MuJoCo's qfrc_bias.
    fn bias_forces<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let tau = pyresult(dy::bias_forces(&self.chain, &self.q("q", q)?, &self.q("qd", qd)?))?;
        Ok(self.out(py, &tau))
    }

    /// g(q) (dof,): the torques that hold the chain still.
    fn gravity_forces<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let tau = pyresult(dy::gravity_forces(&self.chain, &self.q("q", q)?))?;
        Ok(self.out(py, &tau))
    }

    /// Damping and Coulomb friction torques (dof,) the motors overcome at `qd`.
    fn joint_losses<'py>(&self, py: Python<'py>, qd: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let tau = pyresult(dy::joint_losses(&self.chain, &self.q("qd", qd)?))?;
        Ok(self.out(py, &tau))
    }

    /// The regressor Y (dof, 13 dof) with inverse_dynamics(q, qd, qdd) = Y @ parameters.
    fn regressor<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let y = pyresult(dy::regressor(&self.chain, &self.q("q", q)?, &self.q("qd", qd)?, &self.q("qdd", qdd)?))?;
        let n = self.chain.dof();
        Ok(out_matrix(py, n, PARAMS_PER_LINK * n, |i, j| y[(i, j)]))
    }

    fn __repr__(&self) -> String {
        format!(
            "SerialChain(base_body={:?}, tip_site={:?}, joints={:?})",
            self.base_body, self.tip_site, self.joint_names
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("IkNotConverged", m.py().get_type::<IkNotConverged>())?;
    m.add("MAX_DOF", MAX_DOF)?;
    m.add_class::<PySerialChain>()
}
