//! Python exceptions of regrasp and the mapping of each crate's error enum onto them.

use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use regrasp_kinematics::KinematicsError;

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
    "The rolling-contact matrix A is singular here: |det A| is below the finger's tolerance (eq. 12 of seed 000)."
);

/// Converts a crate error into the Python exception users catch.
pub trait IntoPyErr {
    fn into_pyerr(self) -> PyErr;
}

impl IntoPyErr for KinematicsError {
    fn into_pyerr(self) -> PyErr {
        match self {
            KinematicsError::Singular { .. } => SingularConfiguration::new_err(self.to_string()),
            KinematicsError::InvalidParameter { .. }
            | KinematicsError::NonFinite { .. }
            | KinematicsError::Unreachable { .. } => PyValueError::new_err(self.to_string()),
        }
    }
}

/// `result` with its error turned into a Python exception.
pub fn pyresult<T, E: IntoPyErr>(result: Result<T, E>) -> PyResult<T> {
    result.map_err(IntoPyErr::into_pyerr)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RegraspError", py.get_type::<RegraspError>())?;
    m.add("SingularConfiguration", py.get_type::<SingularConfiguration>())?;
    Ok(())
}
