//! `InHandController` for Python: `regrasp_control::strategies::inhand`, its config from
//! one mapping.

use pyo3::prelude::*;
use pyo3::types::PyType;
use regrasp_control::Controller;
use regrasp_control::strategies::inhand::{InHandConfig, InHandController, InHandMeasurements, ObjectEstimate, Phase};

use crate::controller_methods::{CallPeriod, controller_pymethods};
use crate::convert::{Int, Obj, Vector, from_mapping, to_mapping, to_py, vector};
use crate::errors::pyresult;

/// The in-hand regrasp controller (rotate, release, catch) of "Dynamic In-Hand Regrasping
/// Using a High-Speed Robot Hand and High-Speed Vision", in Rust.
///
/// Angles in radians, lengths in metres, times in integer nanoseconds. Joint order:
/// left theta1, left theta2, right theta1, right theta2. `config` maps the fields of
/// `InHandConfig` (see `InHandController.defaults`); every field but `object_size` may
/// be left out and takes the paper's value.
#[pyclass(name = "InHandController", module = "regrasp._native")]
pub struct PyInHandController {
    pub(crate) inner: InHandController,
    pub(crate) period: CallPeriod,
}

controller_pymethods! {
    PyInHandController,
    phases: Phase,
    config: "The configuration in force, as a config mapping.",
    {
        #[new]
        fn new(config: &Obj<'_>) -> PyResult<Self> {
            let inner = pyresult(InHandController::new(from_mapping::<InHandConfig>(config)?))?;
            Ok(Self { inner, period: CallPeriod::default() })
        }

        /// The configuration regrasp runs for a cube of side `object_size`
        /// (`InHandConfig::realistic_loop`: the paper's with the realistic loop's refits),
        /// as a config mapping; the experiment's config defaults are read from it.
        #[classmethod]
        fn defaults<'py>(
            _cls: &Bound<'py, PyType>,
            py: Python<'py>,
            object_size: f64,
        ) -> PyResult<Bound<'py, PyAny>> {
            to_mapping(py, &pyresult(InHandConfig::realistic_loop(object_size).validated())?)
        }

        /// The paper's own configuration for a cube of side `object_size`
        /// (`InHandConfig::paper`), as a config mapping.
        #[classmethod]
        fn paper<'py>(_cls: &Bound<'py, PyType>, py: Python<'py>, object_size: f64) -> PyResult<Bound<'py, PyAny>> {
            to_mapping(py, &pyresult(InHandConfig::paper(object_size).validated())?)
        }

        /// Starts a regrasp at `t_ns` from the measured joints `q` (4,).
        fn reset(&mut self, t_ns: Int<i64>, q: &Obj<'_>) -> PyResult<()> {
            let m = InHandMeasurements { joints: vector::<4>("q", q)?, camera: None };
            self.period.restart();
            pyresult(Controller::reset(&mut self.inner, t_ns.0, &m))
        }

        /// One tick: encoder readings `joints` (4,) and the newest visible camera estimate
        /// `camera` = (t_ns, x, y, theta) or None. Returns the joint torques (4,).
        #[pyo3(signature = (t_ns, joints, camera = None))]
        fn update<'py>(
            &mut self,
            py: Python<'py>,
            t_ns: Int<i64>,
            joints: &Obj<'py>,
            camera: Option<(Int<i64>, f64, f64, f64)>,
        ) -> PyResult<Vector<'py>> {
            let m = InHandMeasurements {
                joints: vector::<4>("joints", joints)?,
                camera: camera.map(|(Int(t_ns), x, y, theta)| ObjectEstimate { t_ns, x, y, theta }),
            };
            let period = self.period.next(t_ns.0);
            Ok(to_py(py, pyresult(Controller::update(&mut self.inner, t_ns.0, period, &m))?.torque.as_slice()))
        }

        /// The joint references (4,) the servo tracks (rad).
        #[getter]
        fn reference<'py>(&self, py: Python<'py>) -> Vector<'py> {
            to_py(py, self.inner.reference().as_slice())
        }

        /// The unwrapped object angle the controller believes (rad).
        #[getter]
        fn theta_obj(&self) -> f64 {
            self.inner.theta_obj()
        }

        /// Counters and phase start times (ns; -1 where a phase was not reached).
        fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            to_mapping(py, self.inner.diagnostics())
        }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyInHandController>()
}
