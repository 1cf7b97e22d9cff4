//! The throw-and-catch regrasp for Python: conversion and error mapping around
//! `regrasp_control::strategies::throwcatch`, its config from one mapping.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use regrasp_control::Controller;
use regrasp_control::strategies::throwcatch::{
    JointPlan, Phase, PoseEstimate, RefinementOptions, ThrowCatchConfig, ThrowCatchController, ThrowCatchMeasurements,
    ThrowCatchTrajectory, ThrowError, ThrowFrame, ThrowResidual, pose_from_parts,
};
use regrasp_kinematics::serial_chain::JointVector;

use crate::chain::PySerialChain;
use crate::controller_methods::{CallPeriod, controller_pymethods};
use crate::convert::{Int, Obj, Vector, from_mapping, joint_vector, matrix_to_py, to_mapping, to_py, vector};
use crate::errors::pyresult;

type PosePy<'py> = (Vector<'py>, Vector<'py>);

/// A pose from a position (3,) and a unit quaternion (4,) `w, x, y, z`.
fn pose(names: (&'static str, &'static str), p: &Obj<'_>, q: &Obj<'_>) -> PyResult<Isometry3<f64>> {
    pyresult(pose_from_parts(names, &vector::<3>(names.0, p)?, &vector::<4>(names.1, q)?))
}

fn quat(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

fn pose_to_py<'py>(py: Python<'py>, pose: &Isometry3<f64>) -> PosePy<'py> {
    (to_py(py, pose.translation.vector.as_slice()), to_py(py, &quat(&pose.rotation)))
}

/// The plan and its trajectories as arrays, every sample of plan time.
fn plan_to_py<'py>(
    py: Python<'py>,
    trajectory: &ThrowCatchTrajectory,
    plan: &JointPlan,
    dof: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let (s, at) = (plan.samples(), trajectory.sampled_along(plan));
    let n = s.len();
    d.set_item("t", to_py(py, &at.iter().map(|a| a.t).collect::<Vec<_>>()))?;
    d.set_item("q", matrix_to_py(py, n, dof, |i, j| s[i].q[j]))?;
    d.set_item("qd", matrix_to_py(py, n, dof, |i, j| s[i].qd[j]))?;
    d.set_item("qdd", matrix_to_py(py, n, dof, |i, j| s[i].qdd[j]))?;
    d.set_item("ee_position", matrix_to_py(py, n, 3, |i, j| at[i].end_effector.pose.translation.vector[j]))?;
    d.set_item("ee_velocity", matrix_to_py(py, n, 3, |i, j| at[i].end_effector.linear_velocity[j]))?;
    d.set_item("ee_quaternion", matrix_to_py(py, n, 4, |i, j| quat(&at[i].end_effector.pose.rotation)[j]))?;
    let desired = |i: usize| at[i].object_desired.pose;
    d.set_item("object_desired_position", matrix_to_py(py, n, 3, |i, j| desired(i).translation.vector[j]))?;
    d.set_item("object_desired_quaternion", matrix_to_py(py, n, 4, |i, j| quat(&desired(i).rotation)[j]))?;
    let commanded = |i: usize, j: usize| at[i].object_commanded.pose.translation.vector[j];
    d.set_item("object_commanded_position", matrix_to_py(py, n, 3, commanded))?;
    d.set_item("release_time", trajectory.release_time())?;
    d.set_item("apex_time", trajectory.apex_time())?;
    d.set_item("desired_start", pose_to_py(py, &trajectory.desired_start()))?;
    d.set_item("desired_apex", pose_to_py(py, &trajectory.desired_apex()))?;
    d.set_item("grasp", pose_to_py(py, trajectory.grasp()))?;
    d.set_item("desired_grasp", pose_to_py(py, &trajectory.desired_grasp()))?;
    d.set_item("catch_pose", pose_to_py(py, trajectory.catch_pose()))?;
    let f = trajectory.frame();
    d.set_item("frame_axes", matrix_to_py(py, 3, 3, |i, j| [f.x, f.y, f.z][i][j]))?;
    d.set_item("stats", to_mapping(py, &plan.stats())?)?;
    Ok(d)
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

/// The throw-and-catch controller of "Dynamic Regrasping with Asynchronous Vision
/// Feedback using a Minimalist Robotic System", in Rust: observe the object's start pose
/// with the camera, plan with Algorithm 1, throw it straight up with computed torque,
/// release at the planned instant, catch it at the apex with the desired grasp change.
///
/// SI units, radians, times in integer nanoseconds. `model` is the controller's model of
/// the arm (an identified one, as on a real robot). `config` maps the fields of
/// `ThrowCatchConfig` (see `ThrowCatchController.defaults`); every one may be left out.
#[pyclass(name = "ThrowCatchController", module = "regrasp._native")]
pub struct PyThrowCatchController {
    pub(crate) inner: ThrowCatchController,
    pub(crate) period: CallPeriod,
}

impl PyThrowCatchController {
    fn dof(&self) -> usize {
        self.inner.model().dof()
    }
    fn joints<'py>(&self, py: Python<'py>, v: &JointVector) -> Vector<'py> {
        to_py(py, &v.as_slice()[..self.dof()])
    }
}

controller_pymethods! {
    PyThrowCatchController,
    phases: Phase,
    defaults: (
        "The default configuration (for the ViperX 300 of `regrasp.plants.vx300s`), as a config mapping.",
        ThrowCatchConfig::default()
    ),
    config: "The configuration in force (validated for the model's joints), as a config mapping.",
    {
        #[new]
        #[pyo3(signature = (model, config = None))]
        fn new(model: PyRef<'_, PySerialChain>, config: Option<&Obj<'_>>) -> PyResult<Self> {
            let config = config.map(from_mapping::<ThrowCatchConfig>).transpose()?.unwrap_or_default();
            let inner = pyresult(ThrowCatchController::new(model.named.chain, config))?;
            Ok(Self { inner, period: CallPeriod::default() })
        }

        /// Starts a regrasp at `t_ns` from the measured joints `q`, the object in the closed
        /// gripper.
        fn reset(&mut self, t_ns: Int<i64>, q: &Obj<'_>) -> PyResult<()> {
            let q = joint_vector("q", q, self.dof())?;
            let m = ThrowCatchMeasurements { q, qd: JointVector::zeros(), camera: None };
            self.period.restart();
            pyresult(Controller::reset(&mut self.inner, t_ns.0, &m))
        }

        /// One tick: encoder positions `q` and velocities `qd` (dof,), and the newest visible
        /// camera estimate `camera = (t_ns, position (3,), quaternion (4,) w x y z)` or None.
        /// Returns ``(torque (dof,), gripper)``: motor torques (N m) and the jaw target (m).
        #[pyo3(signature = (t_ns, q, qd, camera = None))]
        fn update<'py>(
            &mut self,
            py: Python<'py>,
            t_ns: Int<i64>,
            q: &Obj<'py>,
            qd: &Obj<'py>,
            camera: Option<(Int<i64>, Bound<'py, PyAny>, Bound<'py, PyAny>)>,
        ) -> PyResult<(Vector<'py>, f64)> {
            let t_ns = t_ns.0;
            let camera = camera
                .map(|(Int(t), p, r)| {
                    let (p, r) = (vector::<3>("camera position", &p)?, vector::<4>("camera quaternion", &r)?);
                    pyresult(PoseEstimate::new(t, &p, &r))
                })
                .transpose()?;
            let n = self.dof();
            let m = ThrowCatchMeasurements { q: joint_vector("q", q, n)?, qd: joint_vector("qd", qd, n)?, camera };
            let period = self.period.next(t_ns);
            let cmd = pyresult(Controller::update(&mut self.inner, t_ns, period, &m))?;
            Ok((self.joints(py, &cmd.torque), cmd.gripper))
        }

        /// The joint reference of the last tick: ``(q, qd, qdd)``, each (dof,).
        #[getter]
        fn reference<'py>(&self, py: Python<'py>) -> (Vector<'py>, Vector<'py>, Vector<'py>) {
            let r = self.inner.reference();
            (self.joints(py, &r.q), self.joints(py, &r.qd), self.joints(py, &r.qdd))
        }

        /// Phase start times and planned instants (ns; -1 where not reached), frame counts,
        /// saturated ticks and the largest reference-minus-encoder error per joint.
        fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
            let d = to_mapping(py, self.inner.diagnostics())?;
            d.set_item("max_tracking_error", self.joints(py, &self.inner.diagnostics().max_tracking_error))?;
            Ok(d)
        }

        /// The plan being run (see `preview` for its keys), or None before planning ends.
        fn plan<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
            self.inner.active_plan().map(|(t, plan)| plan_to_py(py, t, plan, self.dof())).transpose()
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
            q_start: &Obj<'py>,
            position: &Obj<'py>,
            quaternion: &Obj<'py>,
        ) -> PyResult<Bound<'py, PyDict>> {
            let q = joint_vector("q_start", q_start, self.dof())?;
            let start = pose(("object start position", "object start quaternion"), position, quaternion)?;
            let (trajectory, plan) = pyresult(self.inner.preview(&start, &q))?;
            plan_to_py(py, &trajectory, &plan, self.dof())
        }

        /// `X^O(0)`: the camera's start pose ``(position, quaternion)``, once observed.
        #[getter]
        fn start_estimate<'py>(&self, py: Python<'py>) -> Option<PosePy<'py>> {
            self.inner.start_estimate().map(|p| pose_to_py(py, p))
        }

        /// `X^O(t_apex)`: ``(t_ns, position, quaternion)`` of the frame exposed nearest the
        /// planned apex, once one came.
        #[getter]
        fn apex_estimate<'py>(&self, py: Python<'py>) -> Option<(i64, Vector<'py>, Vector<'py>)> {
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
}

type PoseArgs<'py> = (Bound<'py, PyAny>, Bound<'py, PyAny>);

/// `e_throw = X^O(t_apex)^-1 X^O(0) X_d^O(0)^-1 X_d^O(t_apex)` (section III-C of "Dynamic
/// Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic System") of four
/// poses, each ``(position, quaternion w x y z)``, read in the throw frame of a gripper
/// whose jaw axis points along `jaw_axis` (world) under `gravity`: keys x, y, z (m),
/// pitch (rad about the jaw axis), off_axis_rotation (rad), transform.
#[pyfunction]
#[pyo3(signature = (start, apex, desired_start, desired_apex, *, jaw_axis = None, gravity = None))]
fn throw_error<'py>(
    py: Python<'py>,
    start: PoseArgs<'py>,
    apex: PoseArgs<'py>,
    desired_start: PoseArgs<'py>,
    desired_apex: PoseArgs<'py>,
    jaw_axis: Option<&Obj<'py>>,
    gravity: Option<&Obj<'py>>,
) -> PyResult<Bound<'py, PyDict>> {
    let axis = jaw_axis.map(|a| vector::<3>("jaw_axis", a)).transpose()?.unwrap_or_else(Vector3::y);
    let g = gravity.map(|a| vector::<3>("gravity", a)).transpose()?.unwrap_or(Vector3::new(0.0, 0.0, -9.81));
    let frame = pyresult(ThrowFrame::new(&axis, &g))?;
    let e = ThrowError::new(
        &pose(("start position", "start quaternion"), &start.0, &start.1)?,
        &pose(("apex position", "apex quaternion"), &apex.0, &apex.1)?,
        &pose(("desired_start position", "desired_start quaternion"), &desired_start.0, &desired_start.1)?,
        &pose(("desired_apex position", "desired_apex quaternion"), &desired_apex.0, &desired_apex.1)?,
        &frame,
    );
    error_to_py(py, &e)
}

/// The residual update of the throw (section III-C): ``residual + gain * error`` on
/// (x, z, pitch), each clipped to ±max_translation (m) or ±max_pitch (rad).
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
    let out = pyresult(r.updated(&e, &options))?;
    Ok((out.x, out.z, out.pitch))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyThrowCatchController>()?;
    m.add_function(wrap_pyfunction!(throw_error, m)?)?;
    m.add_function(wrap_pyfunction!(refine_residual, m)?)?;
    Ok(())
}
