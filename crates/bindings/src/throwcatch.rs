//! The throw-and-catch regrasp of seed 001 for Python: conversion and error mapping around
//! `regrasp_control::throwcatch`.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use regrasp_control::throwcatch::{
    GraspChange, JointPlan, Phase, PoseEstimate, RefinementOptions, ThrowCatchConfig, ThrowCatchController,
    ThrowCatchError, ThrowCatchMeasurements, ThrowCatchTrajectory, ThrowError, ThrowFrame, ThrowResidual,
};
use regrasp_kinematics::serial_chain::JointVector;

use crate::chain::{PySerialChain, joint_vector};
use crate::convert::vector;
use crate::errors::{IntoPyErr, RegraspError, pyresult};

create_exception!(
    regrasp,
    PlanInfeasible,
    RegraspError,
    "Algorithm 1 cannot plan this throw on this arm: out of reach, through a singularity, or beyond its motors' rates or torques."
);

impl IntoPyErr for ThrowCatchError {
    fn into_pyerr(self) -> PyErr {
        match self {
            ThrowCatchError::Control(e) => e.into_pyerr(),
            ThrowCatchError::Chain(e) => e.into_pyerr(),
            ThrowCatchError::Dynamics(e) => e.into_pyerr(),
            ThrowCatchError::Unreachable { .. }
            | ThrowCatchError::Singular { .. }
            | ThrowCatchError::TorqueInfeasible { .. }
            | ThrowCatchError::SpeedInfeasible { .. }
            | ThrowCatchError::PlanTooLong { .. } => PlanInfeasible::new_err(self.to_string()),
            ThrowCatchError::NotAboutJawAxis { .. } => PyValueError::new_err(self.to_string()),
            ThrowCatchError::NoPlan { .. } => RegraspError::new_err(self.to_string()),
        }
    }
}

// ---- conversion ----------------------------------------------------------------------

/// A pose from a position (3,) and a unit quaternion (4,) `w, x, y, z`, named `name`.
fn pose(name: &str, position: &Bound<'_, PyAny>, quaternion: &Bound<'_, PyAny>) -> PyResult<Isometry3<f64>> {
    let p = vector::<3>(&format!("{name} position"), position)?;
    let q = vector::<4>(&format!("{name} quaternion"), quaternion)?;
    for (i, v) in p.iter().chain(q.iter()).enumerate() {
        if !v.is_finite() {
            let what = if i < 3 { "position" } else { "quaternion" };
            return Err(PyValueError::new_err(format!("{name} {what} must be finite, got {v}")));
        }
    }
    let norm = q.norm();
    if (norm - 1.0).abs() > 1e-6 {
        return Err(PyValueError::new_err(format!(
            "{name} quaternion must have unit norm (w, x, y, z), got norm {norm}"
        )));
    }
    let unit = UnitQuaternion::new_normalize(Quaternion::new(q[0], q[1], q[2], q[3]));
    Ok(Isometry3::from_parts(Translation3::from(p), unit))
}

type PosePy<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

fn pose_to_py<'py>(py: Python<'py>, pose: &Isometry3<f64>) -> PosePy<'py> {
    let q = pose.rotation.quaternion();
    (PyArray1::from_slice(py, pose.translation.vector.as_slice()), PyArray1::from_slice(py, &[q.w, q.i, q.j, q.k]))
}

fn rows<'py>(py: Python<'py>, n: usize, cols: usize, f: impl Fn(usize, usize) -> f64) -> Bound<'py, PyArray2<f64>> {
    PyArray2::from_owned_array(py, Array2::from_shape_fn((n, cols), |(i, j)| f(i, j)))
}

/// The plan and its trajectories as arrays, every sample of plan time.
fn plan_to_py<'py>(
    py: Python<'py>,
    trajectory: &ThrowCatchTrajectory,
    plan: &JointPlan,
    dof: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let s = plan.samples();
    let n = s.len();
    let dt = plan.period();
    let t: Vec<f64> = (0..n).map(|k| k as f64 * dt).collect();
    d.set_item("t", PyArray1::from_slice(py, &t))?;
    d.set_item("q", rows(py, n, dof, |i, j| s[i].q[j]))?;
    d.set_item("qd", rows(py, n, dof, |i, j| s[i].qd[j]))?;
    d.set_item("qdd", rows(py, n, dof, |i, j| s[i].qdd[j]))?;
    let ee: Vec<_> = t.iter().map(|&x| trajectory.end_effector(x)).collect();
    let desired: Vec<_> = t.iter().map(|&x| trajectory.object_desired(x)).collect();
    let commanded: Vec<_> = t.iter().map(|&x| trajectory.object_commanded(x)).collect();
    d.set_item("ee_position", rows(py, n, 3, |i, j| ee[i].pose.translation.vector[j]))?;
    d.set_item("ee_velocity", rows(py, n, 3, |i, j| ee[i].linear_velocity[j]))?;
    d.set_item("ee_quaternion", rows(py, n, 4, |i, j| quat(&ee[i].pose.rotation)[j]))?;
    d.set_item("object_desired_position", rows(py, n, 3, |i, j| desired[i].pose.translation.vector[j]))?;
    d.set_item("object_desired_quaternion", rows(py, n, 4, |i, j| quat(&desired[i].pose.rotation)[j]))?;
    d.set_item("object_commanded_position", rows(py, n, 3, |i, j| commanded[i].pose.translation.vector[j]))?;
    d.set_item("release_time", trajectory.release_time())?;
    d.set_item("apex_time", trajectory.apex_time())?;
    d.set_item("desired_start", pose_to_py(py, &trajectory.desired_start()))?;
    d.set_item("desired_apex", pose_to_py(py, &trajectory.desired_apex()))?;
    d.set_item("grasp", pose_to_py(py, trajectory.grasp()))?;
    d.set_item("desired_grasp", pose_to_py(py, &trajectory.desired_grasp()))?;
    d.set_item("catch_pose", pose_to_py(py, trajectory.catch_pose()))?;
    let f = trajectory.frame();
    d.set_item("frame_axes", rows(py, 3, 3, |i, j| [f.x, f.y, f.z][i][j]))?;
    let stats = plan.stats();
    let st = PyDict::new(py);
    st.set_item("max_torque_ratio", stats.max_torque_ratio)?;
    st.set_item("max_torque_joint", stats.max_torque_joint)?;
    st.set_item("max_torque_time", stats.max_torque_time)?;
    st.set_item("min_singular_value", stats.min_singular_value)?;
    st.set_item("max_joint_speed", stats.max_joint_speed)?;
    st.set_item("max_ik_iterations", stats.max_ik_iterations)?;
    st.set_item("max_ik_residual", stats.max_ik_residual)?;
    d.set_item("stats", st)?;
    Ok(d)
}

fn quat(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

fn error_to_py<'py>(py: Python<'py>, e: &ThrowError) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("x", e.translation.x)?;
    d.set_item("y", e.translation.y)?;
    d.set_item("z", e.translation.z)?;
    d.set_item("pitch", e.pitch)?;
    d.set_item("off_axis_rotation", e.off_axis_rotation)?;
    d.set_item("transform", pose_to_py(py, &e.transform))?;
    Ok(d)
}

/// Sets `config.field` from an optional keyword argument.
macro_rules! set {
    ($config:ident . $($field:ident).+ = $value:expr) => {
        if let Some(v) = $value {
            $config.$($field).+ = v;
        }
    };
}

// ---- the controller ------------------------------------------------------------------

/// The throw-and-catch controller of seed 001, in Rust: observe the object's start pose
/// with the camera, plan with Algorithm 1, throw it straight up with computed torque,
/// release at the planned instant, catch it at the apex with the desired grasp change.
///
/// SI units, radians, times in integer nanoseconds. `model` is the controller's model of
/// the arm (an identified one, as on a real robot). Every keyword left as None takes the
/// default of `ThrowCatchController.defaults()`.
#[pyclass(name = "ThrowCatchController", module = "regrasp._native")]
pub struct PyThrowCatchController {
    inner: ThrowCatchController,
}

#[pymethods]
impl PyThrowCatchController {
    #[new]
    #[pyo3(signature = (
        model, *, release_position = None, vertical_speed = None, throw_duration = None, grasp_change = None,
        residual = None, max_residual_translation = None, max_residual_pitch = None, kp = None, kd = None,
        torque_limit = None, torque_margin = None, max_joint_speed = None, singular_threshold = None,
        open_lead = None, close_lead = None, grip_closed = None, grip_open = None, observe_time = None,
        start_frames = None, samples_per_tick = None, period_ns = None,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        model: PyRef<'_, PySerialChain>,
        release_position: Option<&Bound<'_, PyAny>>,
        vertical_speed: Option<f64>,
        throw_duration: Option<f64>,
        grasp_change: Option<(f64, f64, f64)>,
        residual: Option<(f64, f64, f64)>,
        max_residual_translation: Option<f64>,
        max_residual_pitch: Option<f64>,
        kp: Option<&Bound<'_, PyAny>>,
        kd: Option<&Bound<'_, PyAny>>,
        torque_limit: Option<&Bound<'_, PyAny>>,
        torque_margin: Option<f64>,
        max_joint_speed: Option<f64>,
        singular_threshold: Option<f64>,
        open_lead: Option<f64>,
        close_lead: Option<f64>,
        grip_closed: Option<f64>,
        grip_open: Option<f64>,
        observe_time: Option<f64>,
        start_frames: Option<usize>,
        samples_per_tick: Option<usize>,
        period_ns: Option<i64>,
    ) -> PyResult<Self> {
        let chain = model.chain;
        let n = chain.dof();
        let mut c = ThrowCatchConfig::default();
        set!(c.release_position = release_position.map(|p| vector::<3>("release_position", p)).transpose()?);
        set!(c.vertical_speed = vertical_speed);
        set!(c.throw_duration = throw_duration);
        set!(c.grasp_change = grasp_change.map(|(dx, dz, pitch)| GraspChange { dx, dz, pitch }));
        set!(c.residual = residual.map(|(x, z, pitch)| ThrowResidual { x, z, pitch }));
        set!(c.refinement.max_translation = max_residual_translation);
        set!(c.refinement.max_pitch = max_residual_pitch);
        set!(c.kp = kp.map(|v| joint_vector("kp", v, n)).transpose()?);
        set!(c.kd = kd.map(|v| joint_vector("kd", v, n)).transpose()?);
        set!(c.torque_limit = torque_limit.map(|v| joint_vector("torque_limit", v, n)).transpose()?);
        set!(c.torque_margin = torque_margin);
        set!(c.max_joint_speed = max_joint_speed);
        set!(c.singular_threshold = singular_threshold);
        set!(c.open_lead = open_lead);
        set!(c.close_lead = close_lead);
        set!(c.grip_closed = grip_closed);
        set!(c.grip_open = grip_open);
        set!(c.observe_time = observe_time);
        set!(c.start_frames = start_frames);
        set!(c.samples_per_tick = samples_per_tick);
        set!(c.period_ns = period_ns);
        Ok(Self { inner: pyresult(ThrowCatchController::new(chain, c))? })
    }

    /// The default configuration (for the ViperX 300 of `regrasp.plants.vx300s`), as
    /// keyword arguments.
    #[classmethod]
    fn defaults<'py>(_cls: &Bound<'py, PyType>, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = ThrowCatchConfig::default();
        let d = PyDict::new(py);
        let p = c.release_position;
        d.set_item("release_position", (p.x, p.y, p.z))?;
        d.set_item("vertical_speed", c.vertical_speed)?;
        d.set_item("throw_duration", c.throw_duration)?;
        let g = c.grasp_change;
        d.set_item("grasp_change", (g.dx, g.dz, g.pitch))?;
        d.set_item("residual", (c.residual.x, c.residual.z, c.residual.pitch))?;
        d.set_item("max_residual_translation", c.refinement.max_translation)?;
        d.set_item("max_residual_pitch", c.refinement.max_pitch)?;
        d.set_item("kp", c.kp.as_slice()[..6].to_vec())?;
        d.set_item("kd", c.kd.as_slice()[..6].to_vec())?;
        d.set_item("torque_limit", c.torque_limit.as_slice()[..6].to_vec())?;
        d.set_item("torque_margin", c.torque_margin)?;
        d.set_item("max_joint_speed", c.max_joint_speed)?;
        d.set_item("singular_threshold", c.singular_threshold)?;
        d.set_item("open_lead", c.open_lead)?;
        d.set_item("close_lead", c.close_lead)?;
        d.set_item("grip_closed", c.grip_closed)?;
        d.set_item("grip_open", c.grip_open)?;
        d.set_item("observe_time", c.observe_time)?;
        d.set_item("start_frames", c.start_frames)?;
        d.set_item("samples_per_tick", c.samples_per_tick)?;
        d.set_item("period_ns", c.period_ns)?;
        Ok(d)
    }

    /// Starts a regrasp at `t_ns` from the measured joints `q`, the object in the closed
    /// gripper.
    fn reset(&mut self, t_ns: i64, q: &Bound<'_, PyAny>) -> PyResult<()> {
        let q = joint_vector("q", q, self.inner.model().dof())?;
        pyresult(self.inner.reset(t_ns, &q))
    }

    /// One tick: encoder positions `q` and velocities `qd` (dof,), and the newest visible
    /// camera estimate `camera = (t_ns, position (3,), quaternion (4,) w x y z)` or None.
    /// Returns ``(torque (dof,), gripper)``: motor torques (N m) and the jaw target (m).
    #[pyo3(signature = (t_ns, q, qd, camera = None))]
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        t_ns: i64,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        camera: Option<(i64, Bound<'py, PyAny>, Bound<'py, PyAny>)>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64)> {
        let n = self.inner.model().dof();
        let camera = match camera {
            Some((t, p, r)) => Some(PoseEstimate { t_ns: t, pose: pose("camera", &p, &r)? }),
            None => None,
        };
        let m = ThrowCatchMeasurements { q: joint_vector("q", q, n)?, qd: joint_vector("qd", qd, n)?, camera };
        let cmd = pyresult(self.inner.update(t_ns, &m))?;
        Ok((PyArray1::from_slice(py, &cmd.torque.as_slice()[..n]), cmd.gripper))
    }

    /// The current phase: observing, planning, throwing, catching, holding or fault.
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

    /// The joint reference of the last tick: ``(q, qd, qdd)``, each (dof,).
    #[getter]
    #[allow(clippy::type_complexity)]
    fn reference<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let r = self.inner.reference();
        let n = self.inner.model().dof();
        let v = |x: &JointVector| PyArray1::from_slice(py, &x.as_slice()[..n]);
        (v(&r.q), v(&r.qd), v(&r.qdd))
    }

    /// Phase start times and planned instants (ns; -1 where not reached), frame counts,
    /// saturated ticks and the largest reference-minus-encoder error per joint.
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.inner.diagnostics();
        let out = PyDict::new(py);
        let starts = PyDict::new(py);
        for phase in Phase::ALL {
            starts.set_item(phase.name(), d.phase_start_ns[phase as usize])?;
        }
        out.set_item("phase_start_ns", starts)?;
        out.set_item("throw_start_ns", d.throw_start_ns)?;
        out.set_item("release_ns", d.release_ns)?;
        out.set_item("apex_ns", d.apex_ns)?;
        out.set_item("open_command_ns", d.open_command_ns)?;
        out.set_item("close_command_ns", d.close_command_ns)?;
        out.set_item("frames_seen", d.frames_seen)?;
        out.set_item("start_frames_used", d.start_frames_used)?;
        out.set_item("saturated_ticks", d.saturated_ticks)?;
        let n = self.inner.model().dof();
        out.set_item("max_tracking_error", PyArray1::from_slice(py, &d.max_tracking_error.as_slice()[..n]))?;
        Ok(out)
    }

    /// The plan being run (see `preview` for its keys), or None before planning ends.
    fn plan<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let past_planning = matches!(self.inner.phase(), Phase::Throwing | Phase::Catching | Phase::Holding)
            || (self.inner.phase() == Phase::Fault && self.inner.diagnostics().throw_start_ns >= 0);
        match (self.inner.trajectory(), past_planning) {
            (Some(t), true) => Ok(Some(plan_to_py(py, t, self.inner.plan(), self.inner.model().dof())?)),
            _ => Ok(None),
        }
    }

    /// Plans, outside the loop, the throw this controller would make from joints
    /// `q_start` with the object at pose (`position`, `quaternion` w x y z). Returns the
    /// joint plan (`t`, `q`, `qd`, `qdd`), the end-effector and object trajectories at
    /// the same instants, the release and apex times, the desired start and apex poses,
    /// the grasp before and after, the catch pose, the throw frame's axes (rows x, y, z)
    /// and the plan's figures (`stats`). Raises PlanInfeasible when the arm cannot.
    fn preview<'py>(
        &self,
        py: Python<'py>,
        q_start: &Bound<'py, PyAny>,
        position: &Bound<'py, PyAny>,
        quaternion: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let q = joint_vector("q_start", q_start, self.inner.model().dof())?;
        let start = pose("object start", position, quaternion)?;
        let (trajectory, plan) = pyresult(self.inner.preview(&start, &q))?;
        plan_to_py(py, &trajectory, &plan, self.inner.model().dof())
    }

    /// `X^O(0)`: the camera's start pose ``(position, quaternion)``, once observed.
    #[getter]
    fn start_estimate<'py>(&self, py: Python<'py>) -> Option<PosePy<'py>> {
        self.inner.start_estimate().map(|p| pose_to_py(py, p))
    }

    /// `X^O(t_apex)`: ``(t_ns, position, quaternion)`` of the frame exposed nearest the
    /// planned apex, once one came.
    #[getter]
    #[allow(clippy::type_complexity)]
    fn apex_estimate<'py>(
        &self,
        py: Python<'py>,
    ) -> Option<(i64, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>)> {
        self.inner.apex_estimate().map(|e| {
            let (p, q) = pose_to_py(py, &e.pose);
            (e.t_ns, p, q)
        })
    }

    /// `e_throw` of this throw (keys x, y, z, pitch, off_axis_rotation, transform), once
    /// the apex frame came.
    fn throw_error<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.inner.throw_error().map(|e| error_to_py(py, &e)).transpose()
    }
}

// ---- functions -----------------------------------------------------------------------

/// `e_throw = X^O(t_apex)^-1 X^O(0) X_d^O(0)^-1 X_d^O(t_apex)` (seed 001, section III-C)
/// of four poses, each ``(position, quaternion w x y z)``, read in the throw frame of a
/// gripper whose jaw axis points along `jaw_axis` (world) under `gravity`: keys x, y, z
/// (m), pitch (rad about the jaw axis), off_axis_rotation (rad), transform.
#[pyfunction]
#[pyo3(signature = (start, apex, desired_start, desired_apex, *, jaw_axis = None, gravity = None))]
#[allow(clippy::type_complexity)]
fn throw_error<'py>(
    py: Python<'py>,
    start: (Bound<'py, PyAny>, Bound<'py, PyAny>),
    apex: (Bound<'py, PyAny>, Bound<'py, PyAny>),
    desired_start: (Bound<'py, PyAny>, Bound<'py, PyAny>),
    desired_apex: (Bound<'py, PyAny>, Bound<'py, PyAny>),
    jaw_axis: Option<&Bound<'py, PyAny>>,
    gravity: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let axis = jaw_axis.map(|a| vector::<3>("jaw_axis", a)).transpose()?.unwrap_or_else(Vector3::y);
    let g = gravity.map(|a| vector::<3>("gravity", a)).transpose()?.unwrap_or(Vector3::new(0.0, 0.0, -9.81));
    let frame = pyresult(ThrowFrame::new(&axis, &g))?;
    let e = ThrowError::new(
        &pose("start", &start.0, &start.1)?,
        &pose("apex", &apex.0, &apex.1)?,
        &pose("desired_start", &desired_start.0, &desired_start.1)?,
        &pose("desired_apex", &desired_apex.0, &desired_apex.1)?,
        &frame,
    );
    error_to_py(py, &e)
}

/// The residual update of the throw (seed 001, section III-C): ``residual + gain *
/// error`` on (x, z, pitch), each clipped to ±max_translation (m) or ±max_pitch (rad).
#[pyfunction]
#[pyo3(signature = (residual, error, *, gain = 0.7, max_translation = 0.05, max_pitch = 0.35))]
fn refine_residual(
    residual: (f64, f64, f64),
    error: (f64, f64, f64),
    gain: f64,
    max_translation: f64,
    max_pitch: f64,
) -> PyResult<(f64, f64, f64)> {
    let options = RefinementOptions { gain, max_translation, max_pitch };
    let r = ThrowResidual { x: residual.0, z: residual.1, pitch: residual.2 };
    let e = ThrowResidual { x: error.0, z: error.1, pitch: error.2 };
    let out = pyresult(r.updated(&e, &options).map_err(ThrowCatchError::from))?;
    Ok((out.x, out.z, out.pitch))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("PlanInfeasible", m.py().get_type::<PlanInfeasible>())?;
    m.add_class::<PyThrowCatchController>()?;
    m.add_function(wrap_pyfunction!(throw_error, m)?)?;
    m.add_function(wrap_pyfunction!(refine_residual, m)?)?;
    Ok(())
}
