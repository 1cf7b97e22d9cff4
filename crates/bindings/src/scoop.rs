//! The scoop strategy for Python: `FiveBarDigit`, `ScoopPlan` (its config from one
//! mapping) and `ScoopController` around `regrasp_control::strategies::scoop`.

use pyo3::prelude::*;
use pyo3::types::PyType;
use regrasp_control::Controller;
use regrasp_control::strategies::scoop::{FiveBarDigit, ScoopConfig, ScoopController, ScoopPlan, motor_angles};
use regrasp_kinematics::Elbow;

use crate::controller_methods::CallPeriod;
use crate::convert::{Int, Matrix, Obj, Vector, choice, from_mapping, matrix_to_py, to_mapping, to_py, vector};
use crate::errors::pyresult;

pub const ELBOWS: [(&str, Elbow); 2] = [("positive", Elbow::Positive), ("negative", Elbow::Negative)];

/// One digit of the direct-drive gripper: a coaxial five-bar of four equal links with a
/// rigid fingertip extending distal link 0 (see `regrasp_control::strategies::scoop::FiveBarDigit`).
/// Planar gripper frame (x, z); a link at angle theta points along (cos theta, -sin theta).
#[pyclass(name = "FiveBarDigit", module = "regrasp._native", frozen)]
pub struct PyFiveBarDigit {
    inner: FiveBarDigit,
}

#[pymethods]
impl PyFiveBarDigit {
    #[new]
    /// Limits default to those of `ScoopConfig::default()` (rad).
    #[pyo3(signature = (base, link, tip_length, spread_min = None, spread_max = None, joint_min = None, joint_max = None))]
    fn new(
        base: &Obj<'_>,
        link: f64,
        tip_length: f64,
        spread_min: Option<f64>,
        spread_max: Option<f64>,
        joint_min: Option<f64>,
        joint_max: Option<f64>,
    ) -> PyResult<Self> {
        let c = ScoopConfig::default();
        Ok(Self {
            inner: pyresult(FiveBarDigit::new(
                "digit",
                vector::<2>("base", base)?,
                link,
                tip_length,
                spread_min.unwrap_or(c.spread_min),
                spread_max.unwrap_or(c.spread_max),
                joint_min.unwrap_or(c.joint_min),
                joint_max.unwrap_or(c.joint_max),
            ))?,
        })
    }

    /// (min, max) angle between the proximal links away from the singularities (rad).
    #[getter]
    fn spread_limits(&self) -> (f64, f64) {
        self.inner.spread_limits()
    }
    /// (min, max) motor angle, the mechanical stops (rad).
    #[getter]
    fn joint_limits(&self) -> (f64, f64) {
        self.inner.joint_limits()
    }
    #[getter]
    fn link(&self) -> f64 {
        self.inner.link()
    }
    #[getter]
    fn tip_length(&self) -> f64 {
        self.inner.tip_length()
    }
    fn base<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.base().as_slice())
    }
    /// The fingertip point (2,) for motor angles (theta0, theta1).
    fn tip<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> PyResult<Vector<'py>> {
        Ok(to_py(py, self.inner.tip(&pyresult(motor_angles(theta0, theta1))?).as_slice()))
    }
    fn knee0<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> PyResult<Vector<'py>> {
        Ok(to_py(py, self.inner.knee0(&pyresult(motor_angles(theta0, theta1))?).as_slice()))
    }
    fn knee1<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> PyResult<Vector<'py>> {
        Ok(to_py(py, self.inner.knee1(&pyresult(motor_angles(theta0, theta1))?).as_slice()))
    }
    fn distal_joint<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> PyResult<Vector<'py>> {
        Ok(to_py(py, self.inner.distal_joint(&pyresult(motor_angles(theta0, theta1))?).as_slice()))
    }
    /// d tip / d (theta0, theta1), shape (2, 2).
    fn tip_jacobian<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> PyResult<Matrix<'py>> {
        let j = self.inner.tip_jacobian(&pyresult(motor_angles(theta0, theta1))?);
        Ok(matrix_to_py(py, 2, 2, |r, c| j[(r, c)]))
    }
    /// Motor angles (2,) putting the tip at `target` on the `elbow` branch (sign of
    /// theta1 - theta0); ValueError when out of reach or singular.
    fn tip_ik<'py>(&self, py: Python<'py>, target: &Obj<'py>, elbow: &str) -> PyResult<Vector<'py>> {
        let q = pyresult(self.inner.tip_ik(&vector::<2>("target", target)?, choice("elbow", elbow, &ELBOWS)?))?;
        Ok(to_py(py, q.as_slice()))
    }
}

/// A validated scoop: the configurations before and after the collision. `config` maps
/// the fields of `ScoopConfig` (see `ScoopPlan.defaults`); every one may be left out.
#[pyclass(name = "ScoopPlan", module = "regrasp._native", frozen)]
#[derive(Clone)]
pub struct PyScoopPlan {
    inner: ScoopPlan,
}

#[pymethods]
impl PyScoopPlan {
    #[new]
    #[pyo3(signature = (config = None))]
    fn new(config: Option<&Obj<'_>>) -> PyResult<Self> {
        let config = config.map(from_mapping::<ScoopConfig>).transpose()?.unwrap_or_default();
        Ok(Self { inner: pyresult(ScoopPlan::new(&config))? })
    }

    /// The default configuration (the paper's values where it gives them), as a mapping.
    #[classmethod]
    fn defaults<'py>(_cls: &Bound<'py, PyType>, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_mapping(py, &ScoopConfig::default())
    }

    /// Motor angles (4,) held during the approach: thumb m0, m1, finger m0, m1 (rad).
    fn approach<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.approach().as_slice())
    }
    /// Motor angles (4,) commanded on collision (rad).
    fn goal<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.goal().as_slice())
    }
    /// Thumb tip (x, z) at touchdown in the gripper frame (m).
    fn thumb_touchdown<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.thumb_touchdown().as_slice())
    }
    /// Finger tip (x, z) at touchdown in the gripper frame (m).
    fn finger_touchdown<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.finger_touchdown().as_slice())
    }
    fn thumb(&self) -> PyFiveBarDigit {
        PyFiveBarDigit { inner: *self.inner.thumb() }
    }
    fn finger(&self) -> PyFiveBarDigit {
        PyFiveBarDigit { inner: *self.inner.finger() }
    }
    /// (min, max) of alpha (rad) the gripper can reach with the other parameters fixed.
    fn alpha_range(&self) -> PyResult<(f64, f64)> {
        pyresult(ScoopPlan::alpha_range(self.inner.config()))
    }
    /// (min, max) of d (m) the gripper can reach with the other parameters fixed.
    fn d_range(&self) -> PyResult<(f64, f64)> {
        pyresult(ScoopPlan::d_range(self.inner.config()))
    }
    /// The configuration actually used, as a config mapping.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_mapping(py, self.inner.config())
    }
}

/// The scoop phase machine: `update(t_ns, encoders)` once per tick.
#[pyclass(name = "ScoopController", module = "regrasp._native")]
pub struct PyScoopController {
    pub(crate) inner: ScoopController,
    pub(crate) period: CallPeriod,
}

#[pymethods]
impl PyScoopController {
    #[new]
    fn new(plan: &PyScoopPlan) -> PyResult<Self> {
        Ok(Self { inner: pyresult(ScoopController::new(plan.inner))?, period: CallPeriod::default() })
    }

    /// Ready for a new scoop; the next update is its first tick.
    fn reset(&mut self) -> PyResult<()> {
        // A controller never reset starts at its first tick: a fresh one on the same plan.
        self.inner = pyresult(ScoopController::new(*self.inner.plan()))?;
        self.period.restart();
        Ok(())
    }

    /// One tick: `encoders` (4,) in rad at time `t_ns` (integer ns, strictly increasing).
    /// Returns (torques (4,) N m, arm position m, arm velocity m/s, phase).
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        t_ns: Int<i64>,
        encoders: &Obj<'py>,
    ) -> PyResult<(Vector<'py>, f64, f64, &'static str)> {
        let (encoders, period) = (vector::<4>("encoders", encoders)?, self.period.next(t_ns.0));
        let cmd = pyresult(Controller::update(&mut self.inner, t_ns.0, period, &encoders))?;
        Ok((to_py(py, cmd.torque.as_slice()), cmd.arm.position, cmd.arm.velocity, cmd.phase.name()))
    }

    #[getter]
    fn phase(&self) -> &'static str {
        Controller::phase(&self.inner).name()
    }

    /// The collision that triggered the reflex as (t, joint, signal, value, threshold),
    /// or None.
    #[getter]
    fn collision(&self) -> Option<(f64, usize, &'static str, f64, f64)> {
        self.inner.collision().map(|c| (c.t, c.joint, c.signal.name(), c.value, c.threshold))
    }

    /// Stiffness (4,) (N m/rad) and damping (4,) (N m s/rad) in force.
    fn gains<'py>(&self, py: Python<'py>) -> (Vector<'py>, Vector<'py>) {
        let g = self.inner.reflex().law().gains();
        (to_py(py, g.stiffness().as_slice()), to_py(py, g.damping().as_slice()))
    }

    /// The joint velocity estimate (4,) of the last tick (rad/s).
    fn velocity_estimate<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.reflex().velocity_estimate().as_slice())
    }

    #[getter]
    fn plan(&self) -> PyScoopPlan {
        PyScoopPlan { inner: *self.inner.plan() }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyFiveBarDigit>()?;
    m.add_class::<PyScoopPlan>()?;
    m.add_class::<PyScoopController>()?;
    Ok(())
}
