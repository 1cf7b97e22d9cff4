//! The scoop strategy of seed 004 for Python: `FiveBarDigit`, `ScoopPlan` and
//! `ScoopController` around `regrasp_control::scoop`, with argument conversion and
//! error mapping only.

use nalgebra::{SVector, Vector2};
use numpy::PyArray1;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use regrasp_control::impedance::{CollisionSignal, ImpedanceError};
use regrasp_control::scoop::{self, ScoopConfig, ScoopError};
use regrasp_kinematics::Elbow;

use crate::convert::{matrix_to_py, vector, vector_to_py};
use crate::errors::{IntoPyErr, pyresult};

create_exception!(
    regrasp,
    UnreachableTask,
    PyValueError,
    "The scoop asks for a configuration the gripper cannot assume. args: (message, name, value, min, max): the parameter (\"alpha\" or \"d\"), its value and the range of it the gripper can reach with the other parameters fixed (NaN, NaN when none)."
);

impl IntoPyErr for ScoopError {
    fn into_pyerr(self) -> PyErr {
        // Every scoop error is bad input (ValueError): a parameter out of range, a
        // non-finite value, an unreachable task or a time that does not increase.
        match self {
            ScoopError::Unreachable { name, value, min, max, .. } => {
                UnreachableTask::new_err((self.to_string(), name, value, min, max))
            }
            _ => PyValueError::new_err(self.to_string()),
        }
    }
}

impl IntoPyErr for ImpedanceError {
    fn into_pyerr(self) -> PyErr {
        PyValueError::new_err(self.to_string())
    }
}

fn elbow_from_str(elbow: &str) -> PyResult<Elbow> {
    match elbow {
        "positive" => Ok(Elbow::Positive),
        "negative" => Ok(Elbow::Negative),
        other => Err(PyValueError::new_err(format!("elbow must be 'positive' or 'negative', got {other:?}"))),
    }
}

/// One digit of the direct-drive gripper: a coaxial five-bar of four equal links with a
/// rigid fingertip extending distal link 0 (see `regrasp_control::scoop::FiveBarDigit`).
/// Planar gripper frame (x, z); a link at angle theta points along (cos theta, -sin theta).
#[pyclass(name = "FiveBarDigit", module = "regrasp._native", frozen)]
pub struct PyFiveBarDigit {
    inner: scoop::FiveBarDigit,
}

#[pymethods]
impl PyFiveBarDigit {
    #[new]
    /// Limits default to those of `ScoopConfig::default()` (rad).
    #[pyo3(signature = (base, link, tip_length, spread_min = None, spread_max = None, joint_min = None, joint_max = None))]
    fn new(
        base: &Bound<'_, PyAny>,
        link: f64,
        tip_length: f64,
        spread_min: Option<f64>,
        spread_max: Option<f64>,
        joint_min: Option<f64>,
        joint_max: Option<f64>,
    ) -> PyResult<Self> {
        let base = vector::<2>("base", base)?;
        let c = ScoopConfig::default();
        Ok(Self {
            inner: pyresult(scoop::FiveBarDigit::new(
                "digit",
                base,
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
    fn base<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, &self.inner.base())
    }
    /// The fingertip point (2,) for motor angles (theta0, theta1).
    fn tip<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, &self.inner.tip(&Vector2::new(theta0, theta1)))
    }
    fn knee0<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, &self.inner.knee0(&Vector2::new(theta0, theta1)))
    }
    fn knee1<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, &self.inner.knee1(&Vector2::new(theta0, theta1)))
    }
    fn distal_joint<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, &self.inner.distal_joint(&Vector2::new(theta0, theta1)))
    }
    /// d tip / d (theta0, theta1), shape (2, 2).
    fn tip_jacobian<'py>(&self, py: Python<'py>, theta0: f64, theta1: f64) -> Bound<'py, numpy::PyArray2<f64>> {
        matrix_to_py(py, &self.inner.tip_jacobian(&Vector2::new(theta0, theta1)))
    }
    /// Motor angles (2,) putting the tip at `target` on the `elbow` branch (sign of
    /// theta1 - theta0); ValueError when out of reach or singular.
    fn tip_ik<'py>(
        &self,
        py: Python<'py>,
        target: &Bound<'py, PyAny>,
        elbow: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = pyresult(self.inner.tip_ik(&vector::<2>("target", target)?, elbow_from_str(elbow)?))?;
        Ok(vector_to_py(py, &q))
    }
}

/// A validated scoop: the configurations before and after the collision.
#[pyclass(name = "ScoopPlan", module = "regrasp._native", frozen)]
#[derive(Clone)]
pub struct PyScoopPlan {
    inner: scoop::ScoopPlan,
}

fn park(value: Option<&Bound<'_, PyAny>>, default: [f64; 2]) -> PyResult<[f64; 2]> {
    match value {
        None => Ok(default),
        Some(v) => {
            let v = vector::<2>("finger_park", v)?;
            Ok([v.x, v.y])
        }
    }
}

#[pymethods]
impl PyScoopPlan {
    /// Every argument is keyword-only and optional; missing ones take the defaults of
    /// `regrasp_control::scoop::ScoopConfig` (SI units, radians).
    #[new]
    #[pyo3(signature = (
        *, thumb_base_x = None, thumb_base_z = None, thumb_link = None, thumb_tip_length = None,
        finger_base_x = None, finger_base_z = None, finger_link = None, finger_tip_length = None,
        spread_min = None, spread_max = None, joint_min = None, joint_max = None, card_width = None, card_thickness = None,
        alpha = None, d = None, strike_gap = None, thumb_proximal_angle = None,
        finger_clearance = None, thumb_goal_overshoot = None, thumb_goal_lift = None,
        finger_goal_press = None, single_digit = None, finger_park = None, velocity_gain = None,
        approach_gain_finger = None, approach_gain_thumb = None, strike_gain_finger = None,
        strike_gain_thumb = None, torque_limit = None, max_stiffness_rate = None,
        max_damping_rate = None, velocity_time_constant = None, deviation_threshold = None,
        effort_threshold = None, debounce = None, approach_speed = None, stop_deceleration = None,
        close_time = None, lift_speed = None, lift_acceleration = None, lift_height = None, hold_time = None,
        approach_timeout = None
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        thumb_base_x: Option<f64>,
        thumb_base_z: Option<f64>,
        thumb_link: Option<f64>,
        thumb_tip_length: Option<f64>,
        finger_base_x: Option<f64>,
        finger_base_z: Option<f64>,
        finger_link: Option<f64>,
        finger_tip_length: Option<f64>,
        spread_min: Option<f64>,
        spread_max: Option<f64>,
        joint_min: Option<f64>,
        joint_max: Option<f64>,
        card_width: Option<f64>,
        card_thickness: Option<f64>,
        alpha: Option<f64>,
        d: Option<f64>,
        strike_gap: Option<f64>,
        thumb_proximal_angle: Option<f64>,
        finger_clearance: Option<f64>,
        thumb_goal_overshoot: Option<f64>,
        thumb_goal_lift: Option<f64>,
        finger_goal_press: Option<f64>,
        single_digit: Option<bool>,
        finger_park: Option<&Bound<'_, PyAny>>,
        velocity_gain: Option<f64>,
        approach_gain_finger: Option<f64>,
        approach_gain_thumb: Option<f64>,
        strike_gain_finger: Option<f64>,
        strike_gain_thumb: Option<f64>,
        torque_limit: Option<f64>,
        max_stiffness_rate: Option<f64>,
        max_damping_rate: Option<f64>,
        velocity_time_constant: Option<f64>,
        deviation_threshold: Option<f64>,
        effort_threshold: Option<f64>,
        debounce: Option<u32>,
        approach_speed: Option<f64>,
        stop_deceleration: Option<f64>,
        close_time: Option<f64>,
        lift_speed: Option<f64>,
        lift_acceleration: Option<f64>,
        lift_height: Option<f64>,
        hold_time: Option<f64>,
        approach_timeout: Option<f64>,
    ) -> PyResult<Self> {
        let c0 = ScoopConfig::default();
        let mut c = c0;
        c.thumb.base_x = thumb_base_x.unwrap_or(c0.thumb.base_x);
        c.thumb.base_z = thumb_base_z.unwrap_or(c0.thumb.base_z);
        c.thumb.link = thumb_link.unwrap_or(c0.thumb.link);
        c.thumb.tip_length = thumb_tip_length.unwrap_or(c0.thumb.tip_length);
        c.finger.base_x = finger_base_x.unwrap_or(c0.finger.base_x);
        c.finger.base_z = finger_base_z.unwrap_or(c0.finger.base_z);
        c.finger.link = finger_link.unwrap_or(c0.finger.link);
        c.finger.tip_length = finger_tip_length.unwrap_or(c0.finger.tip_length);
        c.spread_min = spread_min.unwrap_or(c0.spread_min);
        c.spread_max = spread_max.unwrap_or(c0.spread_max);
        c.joint_min = joint_min.unwrap_or(c0.joint_min);
        c.joint_max = joint_max.unwrap_or(c0.joint_max);
        c.card_width = card_width.unwrap_or(c0.card_width);
        c.card_thickness = card_thickness.unwrap_or(c0.card_thickness);
        c.alpha = alpha.unwrap_or(c0.alpha);
        c.d = d.unwrap_or(c0.d);
        c.strike_gap = strike_gap.unwrap_or(c0.strike_gap);
        c.thumb_proximal_angle = thumb_proximal_angle.unwrap_or(c0.thumb_proximal_angle);
        c.finger_clearance = finger_clearance.unwrap_or(c0.finger_clearance);
        c.thumb_goal_overshoot = thumb_goal_overshoot.unwrap_or(c0.thumb_goal_overshoot);
        c.thumb_goal_lift = thumb_goal_lift.unwrap_or(c0.thumb_goal_lift);
        c.finger_goal_press = finger_goal_press.unwrap_or(c0.finger_goal_press);
        c.single_digit = single_digit.unwrap_or(c0.single_digit);
        c.finger_park = park(finger_park, c0.finger_park)?;
        c.velocity_gain = velocity_gain.unwrap_or(c0.velocity_gain);
        c.approach_gains.finger = approach_gain_finger.unwrap_or(c0.approach_gains.finger);
        c.approach_gains.thumb = approach_gain_thumb.unwrap_or(c0.approach_gains.thumb);
        c.strike_gains.finger = strike_gain_finger.unwrap_or(c0.strike_gains.finger);
        c.strike_gains.thumb = strike_gain_thumb.unwrap_or(c0.strike_gains.thumb);
        c.torque_limit = torque_limit.unwrap_or(c0.torque_limit);
        c.max_stiffness_rate = max_stiffness_rate.unwrap_or(c0.max_stiffness_rate);
        c.max_damping_rate = max_damping_rate.unwrap_or(c0.max_damping_rate);
        c.velocity_time_constant = velocity_time_constant.unwrap_or(c0.velocity_time_constant);
        c.deviation_threshold = deviation_threshold.unwrap_or(c0.deviation_threshold);
        c.effort_threshold = effort_threshold.unwrap_or(c0.effort_threshold);
        c.debounce = debounce.unwrap_or(c0.debounce);
        c.approach_speed = approach_speed.unwrap_or(c0.approach_speed);
        c.stop_deceleration = stop_deceleration.unwrap_or(c0.stop_deceleration);
        c.close_time = close_time.unwrap_or(c0.close_time);
        c.lift_speed = lift_speed.unwrap_or(c0.lift_speed);
        c.lift_acceleration = lift_acceleration.unwrap_or(c0.lift_acceleration);
        c.lift_height = lift_height.unwrap_or(c0.lift_height);
        c.hold_time = hold_time.unwrap_or(c0.hold_time);
        c.approach_timeout = approach_timeout.unwrap_or(c0.approach_timeout);
        Ok(Self { inner: pyresult(scoop::ScoopPlan::new(&c))? })
    }

    /// Motor angles (4,) held during the approach: thumb m0, m1, finger m0, m1 (rad).
    fn approach<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, self.inner.approach())
    }
    /// Motor angles (4,) commanded on collision (rad).
    fn goal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, self.inner.goal())
    }
    /// Thumb tip (x, z) at touchdown in the gripper frame (m).
    fn thumb_touchdown<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, &self.inner.thumb_touchdown())
    }
    /// Finger tip (x, z) at touchdown in the gripper frame (m).
    fn finger_touchdown<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, &self.inner.finger_touchdown())
    }
    fn thumb(&self) -> PyFiveBarDigit {
        PyFiveBarDigit { inner: *self.inner.thumb() }
    }
    fn finger(&self) -> PyFiveBarDigit {
        PyFiveBarDigit { inner: *self.inner.finger() }
    }
    /// (min, max) of alpha (rad) the gripper can reach with the other parameters fixed.
    fn alpha_range(&self) -> PyResult<(f64, f64)> {
        pyresult(scoop::ScoopPlan::alpha_range(self.inner.config()))
    }
    /// (min, max) of d (m) the gripper can reach with the other parameters fixed.
    fn d_range(&self) -> PyResult<(f64, f64)> {
        pyresult(scoop::ScoopPlan::d_range(self.inner.config()))
    }
    /// The configuration actually used, as a dict of the constructor's arguments.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.config();
        let d = PyDict::new(py);
        for (k, v) in [
            ("thumb_base_x", c.thumb.base_x),
            ("thumb_base_z", c.thumb.base_z),
            ("thumb_link", c.thumb.link),
            ("thumb_tip_length", c.thumb.tip_length),
            ("finger_base_x", c.finger.base_x),
            ("finger_base_z", c.finger.base_z),
            ("finger_link", c.finger.link),
            ("finger_tip_length", c.finger.tip_length),
            ("spread_min", c.spread_min),
            ("spread_max", c.spread_max),
            ("joint_min", c.joint_min),
            ("joint_max", c.joint_max),
            ("card_width", c.card_width),
            ("card_thickness", c.card_thickness),
            ("alpha", c.alpha),
            ("d", c.d),
            ("strike_gap", c.strike_gap),
            ("thumb_proximal_angle", c.thumb_proximal_angle),
            ("finger_clearance", c.finger_clearance),
            ("thumb_goal_overshoot", c.thumb_goal_overshoot),
            ("thumb_goal_lift", c.thumb_goal_lift),
            ("finger_goal_press", c.finger_goal_press),
            ("velocity_gain", c.velocity_gain),
            ("approach_gain_finger", c.approach_gains.finger),
            ("approach_gain_thumb", c.approach_gains.thumb),
            ("strike_gain_finger", c.strike_gains.finger),
            ("strike_gain_thumb", c.strike_gains.thumb),
            ("torque_limit", c.torque_limit),
            ("max_stiffness_rate", c.max_stiffness_rate),
            ("max_damping_rate", c.max_damping_rate),
            ("velocity_time_constant", c.velocity_time_constant),
            ("deviation_threshold", c.deviation_threshold),
            ("effort_threshold", c.effort_threshold),
            ("approach_speed", c.approach_speed),
            ("stop_deceleration", c.stop_deceleration),
            ("close_time", c.close_time),
            ("lift_speed", c.lift_speed),
            ("lift_acceleration", c.lift_acceleration),
            ("lift_height", c.lift_height),
            ("hold_time", c.hold_time),
            ("approach_timeout", c.approach_timeout),
        ] {
            d.set_item(k, v)?;
        }
        d.set_item("single_digit", c.single_digit)?;
        d.set_item("finger_park", (c.finger_park[0], c.finger_park[1]))?;
        d.set_item("debounce", c.debounce)?;
        Ok(d)
    }
}

fn signal_name(s: CollisionSignal) -> &'static str {
    match s {
        CollisionSignal::EncoderDeviation => "encoder_deviation",
        CollisionSignal::MotorEffort => "motor_effort",
    }
}

/// The scoop phase machine: `update(t, encoders)` once per tick.
#[pyclass(name = "ScoopController", module = "regrasp._native")]
pub struct PyScoopController {
    inner: scoop::ScoopController,
}

#[pymethods]
impl PyScoopController {
    #[new]
    fn new(plan: &PyScoopPlan) -> PyResult<Self> {
        Ok(Self { inner: pyresult(scoop::ScoopController::new(plan.inner))? })
    }

    /// Ready for a new scoop; the next update is its first tick.
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// One tick: `encoders` (4,) in rad at time `t` (s, strictly increasing). Returns
    /// (torques (4,) N m, arm position m, arm velocity m/s, phase).
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        encoders: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, f64, f64, &'static str)> {
        let q: SVector<f64, 4> = vector::<4>("encoders", encoders)?;
        let cmd = pyresult(self.inner.update(t, &q))?;
        Ok((vector_to_py(py, &cmd.torque), cmd.arm.position, cmd.arm.velocity, cmd.phase.name()))
    }

    #[getter]
    fn phase(&self) -> &'static str {
        self.inner.phase().name()
    }

    /// The collision that triggered the reflex as (t, joint, signal, value, threshold),
    /// or None.
    #[getter]
    fn collision(&self) -> Option<(f64, usize, &'static str, f64, f64)> {
        self.inner.collision().map(|c| (c.t, c.joint, signal_name(c.signal), c.value, c.threshold))
    }

    /// Stiffness (4,) (N m/rad) and damping (4,) (N m s/rad) in force.
    fn gains<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let g = self.inner.reflex().law().gains();
        (vector_to_py(py, g.stiffness()), vector_to_py(py, g.damping()))
    }

    /// The joint velocity estimate (4,) of the last tick (rad/s).
    fn velocity_estimate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        vector_to_py(py, self.inner.reflex().velocity_estimate())
    }

    #[getter]
    fn plan(&self) -> PyScoopPlan {
        PyScoopPlan { inner: *self.inner.plan() }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("UnreachableTask", m.py().get_type::<UnreachableTask>())?;
    m.add_class::<PyFiveBarDigit>()?;
    m.add_class::<PyScoopPlan>()?;
    m.add_class::<PyScoopController>()?;
    Ok(())
}
