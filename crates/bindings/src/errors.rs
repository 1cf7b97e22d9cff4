//! Every Python exception of regrasp, and the mapping of every crate error onto them:
//! bad input is a `ValueError`, a reason of regrasp's own a `RegraspError` subclass.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use regrasp_control::ControlError;
use regrasp_control::dtw::DtwError;
use regrasp_control::dynamics::DynamicsError;
use regrasp_control::strategies::scoop::ScoopError;
use regrasp_control::strategies::spin::SpinError;
use regrasp_control::strategies::throwcatch::ThrowCatchError;
use regrasp_kinematics::KinematicsError;
use regrasp_kinematics::serial_chain::ChainError;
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

/// Converts a crate error into the Python exception users catch.
pub trait IntoPyErr {
    fn into_pyerr(self) -> PyErr;
}

/// `result` with its error turned into a Python exception.
pub fn pyresult<T, E: IntoPyErr>(result: Result<T, E>) -> PyResult<T> {
    result.map_err(IntoPyErr::into_pyerr)
}

/// Every error of the control crate, the module errors it wraps included: each maps
/// onto the same exception whichever way it came up.
impl IntoPyErr for ControlError {
    fn into_pyerr(self) -> PyErr {
        use ControlError as C;
        use ThrowCatchError as T;
        let message = self.to_string();
        match self {
            C::Kinematics(KinematicsError::Singular { .. }) => SingularConfiguration::new_err(message),
            C::Chain(ChainError::IkNotConverged { .. })
            | C::Dynamics(DynamicsError::Chain(ChainError::IkNotConverged { .. }))
            | C::ThrowCatch(T::Chain(ChainError::IkNotConverged { .. }))
            | C::ThrowCatch(T::Dynamics(DynamicsError::Chain(ChainError::IkNotConverged { .. }))) => {
                IkNotConverged::new_err(message)
            }
            C::Scoop(ScoopError::Unreachable { name, value, min, max, .. }) => {
                UnreachableTask::new_err((message, name, value, min, max))
            }
            C::ThrowCatch(T::NoPlan { .. }) => RegraspError::new_err(message),
            C::ThrowCatch(T::Chain(_) | T::Dynamics(_) | T::NotAboutJawAxis { .. } | T::ObjectNotInGripper { .. }) => {
                PyValueError::new_err(message)
            }
            C::ThrowCatch(_) => PlanInfeasible::new_err(message),
            _ => PyValueError::new_err(message),
        }
    }
}

/// The module errors map as the crate error that wraps them.
macro_rules! as_control_error {
    ($($error:ty),*) => {
        $(impl IntoPyErr for $error {
            fn into_pyerr(self) -> PyErr {
                ControlError::from(self).into_pyerr()
            }
        })*
    };
}
as_control_error!(KinematicsError, ChainError, DynamicsError, ScoopError, ThrowCatchError, SpinError, DtwError);

impl IntoPyErr for RtloopError {
    fn into_pyerr(self) -> PyErr {
        let message = self.to_string();
        match self {
            RtloopError::StaleData { .. } => StaleData::new_err(message),
            RtloopError::TaskFailed { .. } => TaskFault::new_err(message),
            RtloopError::Faulted { .. } => LoopFaulted::new_err(message),
            RtloopError::Clock { .. } | RtloopError::RealtimeRefused { .. } => RegraspError::new_err(message),
            _ => PyValueError::new_err(message),
        }
    }
}

/// A config mapping that does not deserialize: the message names the field's path
/// (`servo.kp`) and what was wrong (an unknown field, a wrong type, a bad value).
impl IntoPyErr for serde_path_to_error::Error<pythonize::PythonizeError> {
    fn into_pyerr(self) -> PyErr {
        PyValueError::new_err(format!("config field {}: {}", self.path(), self.inner()))
    }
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
