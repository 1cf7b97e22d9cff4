//! Every Python exception of regrasp, and the mapping of every crate error onto them:
//! bad input is a `ValueError`, a reason of regrasp's own a `RegraspError` subclass. The
//! errors of the control crate, of every strategy and of the plants map by their
//! [`ErrorKind`] ([`pyerr`]), so a new strategy's errors need nothing here.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use regrasp_control::{ErrorKind, StrategyError};
use regrasp_rtloop::RtloopError;

create_exception!(
    regrasp,
    RegraspError,
    PyException,
    "Base class of every error regrasp raises for a reason of its own (bad input raises ValueError)."
);
create_exception!(
    regrasp,
    SingularConfiguration,
    RegraspError,
    "The rolling-contact matrix A is singular here: |det A| is below the finger's tolerance (eq. 12 of \"Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision\")."
);
create_exception!(
    regrasp,
    IkNotConverged,
    RegraspError,
    "Damped-least-squares inverse kinematics stopped above its tolerance: the target may be out of reach."
);
create_exception!(
    regrasp,
    UnreachableTask,
    PyValueError,
    "The scoop asks for a configuration the gripper cannot assume. args: (message, name, value, min, max): the parameter (\"alpha\" or \"d\"), its value and the range of it the gripper can reach with the other parameters fixed (NaN, NaN when none)."
);
create_exception!(
    regrasp,
    PlanInfeasible,
    RegraspError,
    "Algorithm 1 cannot plan this throw on this arm: out of reach, through a singularity, or beyond its motors' rates or torques."
);
create_exception!(
    regrasp,
    TaskFault,
    RegraspError,
    "Raised by a task or plant callback to make the loop fault (safe stop); also the base of StaleData."
);
create_exception!(
    regrasp,
    StaleData,
    TaskFault,
    "A delay line's stale-data watchdog fired: nothing fresh for longer than its limit."
);
create_exception!(regrasp, LoopFaulted, RegraspError, "The loop made a safe stop earlier and does not run again.");
create_exception!(
    regrasp,
    StopLoop,
    PyException,
    "Raised by a task or plant callback to end the run after this instant (not an error)."
);

/// Any error of the control crate, of a strategy (a new one's included) or of a plant, as
/// the Python exception of its [`ErrorKind`]: bad input a `ValueError`, the other kinds a
/// `RegraspError` subclass. The message is the error's own.
pub fn pyerr<E: StrategyError + ?Sized>(error: &E) -> PyErr {
    let message = error.to_string();
    match error.kind() {
        ErrorKind::InvalidInput => PyValueError::new_err(message),
        ErrorKind::Singular => SingularConfiguration::new_err(message),
        ErrorKind::NotConverged => IkNotConverged::new_err(message),
        ErrorKind::OutOfReach { name, value, min, max } => UnreachableTask::new_err((message, name, value, min, max)),
        ErrorKind::Infeasible => PlanInfeasible::new_err(message),
        ErrorKind::Failed => RegraspError::new_err(message),
    }
}

/// `result` with its error turned into the Python exception of its kind ([`pyerr`]).
pub fn pyresult<T, E: StrategyError>(result: Result<T, E>) -> PyResult<T> {
    result.map_err(|e| pyerr(&e))
}

/// An error of the loop, a delay line or a sensor bank as the Python exception users
/// catch.
pub fn loop_pyerr(error: RtloopError) -> PyErr {
    let message = error.to_string();
    match error {
        RtloopError::StaleData { .. } => StaleData::new_err(message),
        RtloopError::TaskFailed { .. } => TaskFault::new_err(message),
        RtloopError::Faulted { .. } => LoopFaulted::new_err(message),
        RtloopError::Clock { .. } | RtloopError::RealtimeRefused { .. } => RegraspError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// `result` with its loop error turned into a Python exception ([`loop_pyerr`]).
pub fn loop_result<T>(result: Result<T, RtloopError>) -> PyResult<T> {
    result.map_err(loop_pyerr)
}

/// A config mapping that does not deserialize: the message names the field's path
/// (`servo.kp`) and what was wrong (an unknown field, a wrong type, a bad value).
pub fn config_pyerr(error: &serde_path_to_error::Error<pythonize::PythonizeError>) -> PyErr {
    PyValueError::new_err(format!("config field {}: {}", error.path(), error.inner()))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RegraspError", py.get_type::<RegraspError>())?;
    m.add("SingularConfiguration", py.get_type::<SingularConfiguration>())?;
    m.add("IkNotConverged", py.get_type::<IkNotConverged>())?;
    m.add("UnreachableTask", py.get_type::<UnreachableTask>())?;
    m.add("PlanInfeasible", py.get_type::<PlanInfeasible>())?;
    m.add("TaskFault", py.get_type::<TaskFault>())?;
    m.add("StaleData", py.get_type::<StaleData>())?;
    m.add("LoopFaulted", py.get_type::<LoopFaulted>())?;
    m.add("StopLoop", py.get_type::<StopLoop>())?;
    Ok(())
}
