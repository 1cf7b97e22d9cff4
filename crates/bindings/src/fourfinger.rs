//! `FourFingerController` and the grasp mechanics for Python:
//! `regrasp_control::strategies::fourfinger` and `regrasp_kinematics::grasp`, the
//! controller's config from one mapping. Conversion and error mapping only.

use nalgebra::{Vector3, Vector6};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use regrasp_control::Controller;
use regrasp_control::strategies::fourfinger::{
    FINGERS, FourFingerCommand, FourFingerConfig, FourFingerController, FourFingerHand, FourFingerMeasurements,
    FourFingerPhase, JOINTS, MANIPULATING_WEIGHTS,
};
use regrasp_kinematics::grasp::{ContactForces, ThreeContactGrasp, decompose_along, friction_angle};

use crate::chain::PySerialChain;
use crate::controller_methods::CallPeriod;
use crate::convert::{Int, Matrix, Obj, Vector, from_mapping, matrix, matrix_to_py, to_mapping, to_py, vector};
use crate::errors::pyresult;

fn rows3(name: &str, obj: &Obj<'_>) -> PyResult<[Vector3<f64>; 3]> {
    let m = matrix(name, obj, 3, 3)?;
    Ok([0, 1, 2].map(|i| Vector3::new(m[3 * i], m[3 * i + 1], m[3 * i + 2])))
}

fn measurements(joints: &Obj<'_>, tip_forces: &Obj<'_>) -> PyResult<FourFingerMeasurements> {
    let q = vector::<JOINTS>("joints", joints)?;
    let f = matrix("tip_forces", tip_forces, FINGERS, 3)?;
    let mut m = FourFingerMeasurements { joints: [0.0; JOINTS], tip_forces: [[0.0; 3]; FINGERS] };
    m.joints.copy_from_slice(q.as_slice());
    for (i, row) in m.tip_forces.iter_mut().enumerate() {
        row.copy_from_slice(&f[3 * i..3 * i + 3]);
    }
    Ok(m)
}

/// Three point contacts on a rigid object (positions (3, 3) in m from the object's
/// origin, one row per contact): the grasp map and the grasping and manipulating forces
/// of "Regrasping Control by Multi-fingered Robot Hand" (eqs. 4-15).
#[pyclass(name = "ThreeContactGrasp", module = "regrasp._native", frozen)]
pub struct PyThreeContactGrasp {
    inner: ThreeContactGrasp,
}

#[pymethods]
impl PyThreeContactGrasp {
    #[new]
    fn new(points: &Obj<'_>) -> PyResult<Self> {
        Ok(Self { inner: pyresult(ThreeContactGrasp::new(rows3("points", points)?))? })
    }

    /// `J_o` (9, 6): `J_oᵀ F` is the resultant `[f; N]` of the contact forces `F`.
    fn grasp_map<'py>(&self, py: Python<'py>) -> Matrix<'py> {
        let j = self.inner.grasp_map();
        matrix_to_py(py, 9, 6, |r, c| j[(r, c)])
    }

    /// `B_g` (9, 3), columns for the pairs (0, 1), (0, 2), (1, 2).
    fn grasping_basis<'py>(&self, py: Python<'py>) -> Matrix<'py> {
        let b = self.inner.grasping_basis();
        matrix_to_py(py, 9, 3, |r, c| b[(r, c)])
    }

    /// `F_m = B_m (J_oᵀ B_m)⁻¹ T` (9,) for the resultant `wrench` (6,) and the contact
    /// weights (3,) of `B_m`.
    fn manipulating_forces<'py>(&self, py: Python<'py>, weights: &Obj<'_>, wrench: &Obj<'_>) -> PyResult<Vector<'py>> {
        let w = vector::<3>("weights", weights)?;
        let t = vector::<6>("wrench", wrench)?;
        let f = pyresult(self.inner.manipulating_forces(&[w[0], w[1], w[2]], &Vector6::from(t)))?;
        Ok(to_py(py, f.as_slice()))
    }

    /// The split `forces = B_g h_g + B_m h_m` of contact forces (9,): `(h_g (3,), h_m (6,))`.
    fn decompose<'py>(
        &self,
        py: Python<'py>,
        weights: &Obj<'_>,
        forces: &Obj<'_>,
    ) -> PyResult<(Vector<'py>, Vector<'py>)> {
        let w = vector::<3>("weights", weights)?;
        let f = ContactForces::from(vector::<9>("forces", forces)?);
        let (hg, hm) = pyresult(self.inner.decompose(&[w[0], w[1], w[2]], &f))?;
        Ok((to_py(py, hg.as_slice()), to_py(py, hm.as_slice())))
    }
}

/// The angle (rad) between a contact force `force` (3,) and the inward surface normal
/// `normal` (3,): inside the friction cone (eq. 10) when at most atan(mu).
#[pyfunction]
fn grasp_friction_angle(force: &Obj<'_>, normal: &Obj<'_>) -> PyResult<f64> {
    pyresult(friction_angle(&vector::<3>("force", force)?, &vector::<3>("normal", normal)?))
}

/// Eq. 22: the components (3,) of `force` (3,) along the three directions, rows of
/// `directions` (3, 3) (e_14, e_13, e_12; normalised here).
#[pyfunction]
fn grasp_decompose_along<'py>(py: Python<'py>, force: &Obj<'_>, directions: &Obj<'_>) -> PyResult<Vector<'py>> {
    let f = vector::<3>("force", force)?;
    let e = rows3("directions", directions)?;
    Ok(to_py(py, pyresult(decompose_along(&f, &e))?.as_slice()))
}

/// The four-finger grasp and regrasp controller of "Regrasping Control by Multi-fingered
/// Robot Hand", in Rust.
///
/// `config` maps the fields of `FourFingerConfig` (see `FourFingerController.defaults`;
/// every field may be left out); `chains` are the hand's four `SerialChain`s from the
/// world to each fingertip sensor frame (thumb with 4 joints, index, middle, ring with
/// 3). Joint order: the thumb's 4, then index, middle, ring. Times in integer ns.
#[pyclass(name = "FourFingerController", module = "regrasp._native")]
pub struct PyFourFingerController {
    pub(crate) inner: FourFingerController,
    pub(crate) period: CallPeriod,
}

fn command_mapping<'py>(py: Python<'py>, c: &FourFingerCommand) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("phase", c.phase.name())?;
    d.set_item("object_position", to_py(py, c.object_position.as_slice()))?;
    d.set_item("object_rotation", to_py(py, c.object_rotation.as_slice()))?;
    d.set_item("reference", matrix_to_py(py, 2, 3, |i, j| c.reference[i][j]))?;
    d.set_item("measured", matrix_to_py(py, 2, 3, |i, j| c.measured[i][j]))?;
    d.set_item("tip_force", matrix_to_py(py, FINGERS, 3, |i, j| c.tip_force[i][j]))?;
    d.set_item("measured_push", matrix_to_py(py, FINGERS, 3, |i, j| c.measured_push[i][j]))?;
    Ok(d)
}

#[pymethods]
impl PyFourFingerController {
    #[new]
    fn new(config: &Obj<'_>, chains: [PyRef<'_, PySerialChain>; 4]) -> PyResult<Self> {
        let hand = pyresult(FourFingerHand::new(chains.map(|c| c.named.chain)))?;
        let inner = pyresult(FourFingerController::new(from_mapping::<FourFingerConfig>(config)?, hand))?;
        Ok(Self { inner, period: CallPeriod::default() })
    }

    /// The default configuration (the paper's values where it gives them), as a mapping.
    #[classmethod]
    fn defaults<'py>(_cls: &Bound<'py, PyType>, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_mapping(py, &FourFingerConfig::default())
    }

    /// The configuration in force, as a mapping.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_mapping(py, Controller::config(&self.inner))
    }

    /// Starts at `t_ns` from the encoders `joints` (13,) and fingertip forces
    /// `tip_forces` (4, 3); raises when a grasp would start outside its friction cone.
    fn reset(&mut self, t_ns: Int<i64>, joints: &Obj<'_>, tip_forces: &Obj<'_>) -> PyResult<()> {
        let m = measurements(joints, tip_forces)?;
        self.period.restart();
        pyresult(Controller::reset(&mut self.inner, t_ns.0, &m))
    }

    /// One tick: encoders `joints` (13, rad) and the fingertip sensors' forces
    /// `tip_forces` (4, 3; the force each tip applies to the object, N, in its sensor
    /// frame). Returns the joint torques (13,).
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        t_ns: Int<i64>,
        joints: &Obj<'_>,
        tip_forces: &Obj<'_>,
    ) -> PyResult<Vector<'py>> {
        let m = measurements(joints, tip_forces)?;
        let period = self.period.next(t_ns.0);
        Ok(to_py(py, pyresult(Controller::update(&mut self.inner, t_ns.0, period, &m))?.torque.as_slice()))
    }

    /// The last tick's internals: phase, estimated object position and rotation vector,
    /// reference and measured grasping parameters (2, 3), commanded tip forces (4, 3),
    /// the tips' pushes as the sensors measure them (4, 3); None before the first tick.
    fn last<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner.last().map(|c| command_mapping(py, c)).transpose()
    }

    /// The last tick's reference and measured grasping parameters as one (12,) array
    /// (reference (2, 3) then measured (2, 3), row-major: what `last()` holds under
    /// "reference" and "measured", for a recorder that keeps them every tick); None
    /// before the first tick.
    fn grasping_parameters<'py>(&self, py: Python<'py>) -> Option<Vector<'py>> {
        self.inner.last().map(|c| {
            let mut out = [0.0; 12];
            for (i, row) in c.reference.iter().chain(c.measured.iter()).enumerate() {
                out[3 * i..3 * i + 3].copy_from_slice(row.as_slice());
            }
            to_py(py, &out)
        })
    }

    /// The current phase: initial, shifting or final.
    #[getter]
    fn phase(&self) -> &'static str {
        Controller::phase(&self.inner).name()
    }

    /// Names of the phases.
    #[classattr]
    #[allow(non_snake_case)]
    fn PHASES() -> [&'static str; 3] {
        FourFingerPhase::ALL.map(FourFingerPhase::name)
    }

    /// The weights of `B_m` the controller uses (thumb first).
    #[classattr]
    #[allow(non_snake_case)]
    fn MANIPULATING_WEIGHTS() -> [f64; 3] {
        MANIPULATING_WEIGHTS
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyThreeContactGrasp>()?;
    m.add_class::<PyFourFingerController>()?;
    m.add_function(wrap_pyfunction!(grasp_friction_angle, m)?)?;
    m.add_function(wrap_pyfunction!(grasp_decompose_along, m)?)?;
    Ok(())
}
