//! `InHandController` for Python: the seed-000 phase machine of `regrasp_control::inhand`.

use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use regrasp_control::ControlError;
use regrasp_control::inhand::{
    CatchTrigger, InHandConfig, InHandController, InHandMeasurements, ObjectEstimate, Phase,
};

use crate::convert::{vector, vector_to_py};
use crate::errors::{IntoPyErr, pyresult};
use crate::kinematics::PyPlanarFinger;

fn trigger_name(trigger: CatchTrigger) -> &'static str {
    match trigger {
        CatchTrigger::Angle => "angle",
        CatchTrigger::Predicted => "predicted",
    }
}

fn trigger_from_str(name: &str) -> PyResult<CatchTrigger> {
    match name {
        "angle" => Ok(CatchTrigger::Angle),
        "predicted" => Ok(CatchTrigger::Predicted),
        other => Err(PyValueError::new_err(format!("catch_trigger must be 'angle' or 'predicted', got {other:?}"))),
    }
}

/// Sets `config.field` from an optional keyword argument.
macro_rules! set {
    ($config:ident . $($field:ident).+ = $value:expr) => {
        if let Some(v) = $value {
            $config.$($field).+ = v;
        }
    };
}

/// The in-hand regrasp controller of seed 000 (rotate, release, catch), in Rust.
///
/// Angles in radians, lengths in metres, times in integer nanoseconds. Joint order:
/// left theta1, left theta2, right theta1, right theta2. Every keyword left as None
/// takes the paper's value (see `InHandController.defaults`).
#[pyclass(name = "InHandController", module = "regrasp._native")]
pub struct PyInHandController {
    inner: InHandController,
}

#[pymethods]
impl PyInHandController {
    #[new]
    #[pyo3(signature = (
        object_size, *, omega = None, extrapolate_vision = None, rotate_speed = None, release_theta_f = None, release_left = None,
        release_right_theta1 = None, catch_theta_obj = None, catch_trigger = None,
        catch_earliest_theta = None,
        catch_arrival_theta = None, catch_lead_time = None, release_time_constant = None,
        catch_speed = None, catch_squeeze = None, squeeze = None, hold_speed = None,
        grasp_duration_ns = None, kp = None, kd = None, torque_limit = None,
        speed_limit = None, accel_limit = None, velocity_filter_hz = None, period_ns = None,
        left = None, right = None,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        object_size: f64,
        omega: Option<f64>,
        extrapolate_vision: Option<bool>,
        rotate_speed: Option<f64>,
        release_theta_f: Option<f64>,
        release_left: Option<(f64, f64)>,
        release_right_theta1: Option<f64>,
        catch_theta_obj: Option<f64>,
        catch_trigger: Option<&str>,
        catch_earliest_theta: Option<f64>,
        catch_arrival_theta: Option<f64>,
        catch_lead_time: Option<f64>,
        release_time_constant: Option<f64>,
        catch_speed: Option<f64>,
        catch_squeeze: Option<f64>,
        squeeze: Option<f64>,
        hold_speed: Option<f64>,
        grasp_duration_ns: Option<i64>,
        kp: Option<f64>,
        kd: Option<f64>,
        torque_limit: Option<f64>,
        speed_limit: Option<f64>,
        accel_limit: Option<f64>,
        velocity_filter_hz: Option<f64>,
        period_ns: Option<i64>,
        left: Option<PyRef<'_, PyPlanarFinger>>,
        right: Option<PyRef<'_, PyPlanarFinger>>,
    ) -> PyResult<Self> {
        let mut c = InHandConfig::paper(object_size);
        set!(c.left = left.map(|f| f.inner));
        set!(c.right = right.map(|f| f.inner));
        set!(c.omega = omega);
        set!(c.extrapolate_vision = extrapolate_vision);
        set!(c.rotate_speed = rotate_speed);
        set!(c.release_theta_f = release_theta_f);
        set!(c.release_left = release_left.map(|(a, b)| [a, b]));
        set!(c.release_right_theta1 = release_right_theta1);
        set!(c.catch_theta_obj = catch_theta_obj);
        set!(c.catch_trigger = catch_trigger.map(trigger_from_str).transpose()?);
        set!(c.catch_earliest_theta = catch_earliest_theta);
        set!(c.catch_arrival_theta = catch_arrival_theta);
        set!(c.catch_lead_time = catch_lead_time);
        set!(c.release_time_constant = release_time_constant);
        set!(c.catch_speed = catch_speed);
        set!(c.catch_squeeze = catch_squeeze);
        set!(c.squeeze = squeeze);
        set!(c.hold_speed = hold_speed);
        set!(c.grasp_duration_ns = grasp_duration_ns);
        set!(c.servo.kp = kp);
        set!(c.servo.kd = kd);
        set!(c.servo.torque_limit = torque_limit);
        set!(c.servo.speed_limit = speed_limit);
        set!(c.servo.accel_limit = accel_limit);
        set!(c.velocity_filter_hz = velocity_filter_hz);
        set!(c.period_ns = period_ns);
        Ok(Self { inner: pyresult(InHandController::new(c))? })
    }

    /// The paper's configuration for a cube of side `object_size`, as keyword arguments.
    #[classmethod]
    fn defaults<'py>(_cls: &Bound<'py, PyType>, py: Python<'py>, object_size: f64) -> PyResult<Bound<'py, PyDict>> {
        let c = InHandConfig::paper(object_size);
        let d = PyDict::new(py);
        d.set_item("omega", c.omega)?;
        d.set_item("extrapolate_vision", c.extrapolate_vision)?;
        d.set_item("rotate_speed", c.rotate_speed)?;
        d.set_item("release_theta_f", c.release_theta_f)?;
        d.set_item("release_left", (c.release_left[0], c.release_left[1]))?;
        d.set_item("release_right_theta1", c.release_right_theta1)?;
        d.set_item("catch_theta_obj", c.catch_theta_obj)?;
        d.set_item("catch_trigger", trigger_name(c.catch_trigger))?;
        d.set_item("catch_earliest_theta", c.catch_earliest_theta)?;
        d.set_item("catch_arrival_theta", c.catch_arrival_theta)?;
        d.set_item("catch_lead_time", c.catch_lead_time)?;
        d.set_item("release_time_constant", c.release_time_constant)?;
        d.set_item("catch_speed", c.catch_speed)?;
        d.set_item("catch_squeeze", c.catch_squeeze)?;
        d.set_item("squeeze", c.squeeze)?;
        d.set_item("hold_speed", c.hold_speed)?;
        d.set_item("grasp_duration_ns", c.grasp_duration_ns)?;
        d.set_item("kp", c.servo.kp)?;
        d.set_item("kd", c.servo.kd)?;
        d.set_item("torque_limit", c.servo.torque_limit)?;
        d.set_item("speed_limit", c.servo.speed_limit)?;
        d.set_item("accel_limit", c.servo.accel_limit)?;
        d.set_item("velocity_filter_hz", c.velocity_filter_hz)?;
        d.set_item("period_ns", c.period_ns)?;
        Ok(d)
    }

    /// Starts a regrasp at `t_ns` from the measured joints `q` (4,).
    fn reset(&mut self, t_ns: i64, q: &Bound<'_, PyAny>) -> PyResult<()> {
        pyresult(self.inner.reset(t_ns, &vector::<4>("q", q)?))
    }

    /// One tick: encoder readings `joints` (4,) and the newest visible camera estimate
    /// `camera` = (t_ns, x, y, theta) or None. Returns the joint torques (4,).
    #[pyo3(signature = (t_ns, joints, camera = None))]
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        t_ns: i64,
        joints: &Bound<'py, PyAny>,
        camera: Option<(i64, f64, f64, f64)>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = InHandMeasurements {
            joints: vector::<4>("joints", joints)?,
            camera: camera.map(|(t_ns, x, y, theta)| ObjectEstimate { t_ns, x, y, theta }),
        };
        let command = pyresult(self.inner.update(t_ns, &m))?;
        Ok(vector_to_py(py, &command.torque))
    }

    /// The current phase: grasping, rotating, releasing, catching, holding or fault.
    #[getter]
    fn phase(&self) -> &'static str {
        self.inner.phase().name()
    }

    /// The phase as its index in `PHASES`.
    #[getter]
    fn phase_index(&self) -> u8 {
        self.inner.phase() as u8
    }

    /// Names of the phases, indexed by `phase_index`.
    #[classattr]
    #[allow(non_snake_case)]
    fn PHASES() -> [&'static str; 6] {
        Phase::ALL.map(Phase::name)
    }

    /// The joint references (4,) the servo tracks (rad).
    #[getter]
    fn reference<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, &self.inner.reference())
    }

    /// The unwrapped object angle the controller believes (rad).
    #[getter]
    fn theta_obj(&self) -> f64 {
        self.inner.theta_obj()
    }

    /// Counters and phase start times (ns; -1 where a phase was not reached).
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.inner.diagnostics();
        let out = PyDict::new(py);
        out.set_item("singular_ticks", d.singular_ticks)?;
        out.set_item("unreachable_ticks", d.unreachable_ticks)?;
        out.set_item("blind_ticks", d.blind_ticks)?;
        out.set_item("release_theta_obj", d.release_theta_obj)?;
        let starts = PyDict::new(py);
        for phase in Phase::ALL {
            starts.set_item(phase.name(), d.phase_start_ns[phase as usize])?;
        }
        out.set_item("phase_start_ns", starts)?;
        Ok(out)
    }
}

impl IntoPyErr for ControlError {
    fn into_pyerr(self) -> PyErr {
        match self {
            ControlError::Kinematics(e) => e.into_pyerr(),
            ControlError::InvalidConfig { .. }
            | ControlError::NonFiniteMeasurement { .. }
            | ControlError::NonMonotonicTime { .. } => PyValueError::new_err(self.to_string()),
        }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyInHandController>()
}
