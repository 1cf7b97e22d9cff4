//! Conversions between Python objects and fixed-size nalgebra values.
//!
//! Vectors come in as any 1-D float sequence or numpy array of the right length; a wrong
//! shape or type is a `ValueError`/`TypeError` that names the argument.

use nalgebra::{SMatrix, SVector};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PySequence, PyString};

/// A length-`N` float vector from a sequence or a 1-D numpy array named `name`.
pub fn vector<const N: usize>(name: &str, obj: &Bound<'_, PyAny>) -> PyResult<SVector<f64, N>> {
    let mut out = SVector::<f64, N>::zeros();
    if let Ok(array) = obj.cast::<PyArray1<f64>>() {
        if array.len() != N {
            return Err(PyValueError::new_err(format!("{name} must have shape ({N},), got ({},)", array.len())));
        }
        // SAFETY: the GIL is held and the data is copied out before any Python code can
        // run, so nothing can mutate or free the array meanwhile. This skips numpy's
        // dynamic borrow tracking, which costs more than the kinematics itself.
        if let Ok(slice) = unsafe { array.as_slice() } {
            out.copy_from_slice(slice);
            return Ok(out);
        }
        let array = array.readonly();
        for (slot, value) in out.iter_mut().zip(array.as_array().iter()) {
            *slot = *value;
        }
        return Ok(out);
    }
    if let Ok(array) = obj.cast::<PyArrayDyn<f64>>() {
        return Err(PyValueError::new_err(format!("{name} must have shape ({N},), got {:?}", array.shape())));
    }
    if obj.is_instance_of::<PyString>() {
        return Err(PyTypeError::new_err(format!("{name} must be a sequence of {N} floats, got a str")));
    }
    let seq = obj.cast::<PySequence>().map_err(|_| {
        PyTypeError::new_err(format!("{name} must be a sequence of {N} floats, got {}", type_name(obj)))
    })?;
    let len = seq.len()?;
    if len != N {
        return Err(PyValueError::new_err(format!("{name} must have shape ({N},), got ({len},)")));
    }
    for (i, slot) in out.iter_mut().enumerate() {
        let item = seq.get_item(i)?;
        *slot = item
            .extract::<f64>()
            .map_err(|_| PyTypeError::new_err(format!("{name}[{i}] must be a float, got {}", type_name(&item))))?;
    }
    Ok(out)
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "an object".to_owned())
}

/// A 1-D numpy array holding `v`.
pub fn vector_to_py<'py, const N: usize>(py: Python<'py>, v: &SVector<f64, N>) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v.as_slice())
}

/// A C-ordered 2-D numpy array holding `m`.
pub fn matrix_to_py<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    PyArray2::from_owned_array(py, Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]))
}
