//! Conversions between Python objects and the crates' values: float vectors (fixed and
//! runtime lengths through one reader), matrices, named choices and config mappings.
//!
//! Vectors come in as any 1-D numpy array or sequence of floats of the right length; a
//! wrong shape or type is a `ValueError`/`TypeError` that names the argument.

use nalgebra::SVector;
use numpy::ndarray::Array2;
use numpy::{
    AllowTypeChange, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayLike1, PyArrayLike2, PyArrayMethods,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyOverflowError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PySequence, PyString};
use pyo3::{Borrowed, FromPyObject};
use regrasp_kinematics::serial_chain::JointVector;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::errors::config_pyerr;

/// Any Python object handed in.
pub type Obj<'py> = Bound<'py, PyAny>;
/// A float vector handed back: a 1-D numpy array.
pub type Vector<'py> = Bound<'py, PyArray1<f64>>;
/// A float matrix handed back: a C-ordered 2-D numpy array.
pub type Matrix<'py> = Bound<'py, PyArray2<f64>>;

/// An integer argument (ns, a size) of Rust type `T`: a Python int outside the range of
/// `T` is a `ValueError` giving the range (pyo3 notes which argument it was), not a bare
/// `OverflowError`.
pub struct Int<T>(pub T);

macro_rules! int_argument {
    ($($t:ty),*) => {
        $(impl<'a, 'py> FromPyObject<'a, 'py> for Int<$t> {
            type Error = PyErr;
            fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
                obj.extract::<$t>().map(Int).map_err(|e| {
                    if e.is_instance_of::<PyOverflowError>(obj.py()) {
                        PyValueError::new_err(format!(
                            "must be an integer in [{}, {}], got {}",
                            <$t>::MIN,
                            <$t>::MAX,
                            obj.str().map(|s| s.to_string()).unwrap_or_default()
                        ))
                    } else {
                        e
                    }
                })
            }
        })*
    };
}
int_argument!(i64, u64, usize);

/// Fills `out` from `obj` (named `name`), which must hold exactly `out.len()` floats.
pub fn read_floats(name: &str, obj: &Obj<'_>, out: &mut [f64]) -> PyResult<()> {
    let n = out.len();
    let shape_error = |got: String| PyValueError::new_err(format!("{name} must have shape ({n},), got {got}"));
    if let Ok(array) = obj.cast::<PyArray1<f64>>() {
        if array.len() != n {
            return Err(shape_error(format!("({},)", array.len())));
        }
        // SAFETY: the GIL is held and the data is copied out before any Python code can
        // run, so nothing can mutate or free the array meanwhile. This skips numpy's
        // dynamic borrow tracking, which costs more than the kinematics itself.
        if let Ok(slice) = unsafe { array.as_slice() } {
            out.copy_from_slice(slice);
            return Ok(());
        }
        out.iter_mut().zip(array.readonly().as_array().iter()).for_each(|(o, v)| *o = *v);
        return Ok(());
    }
    if let Ok(array) = obj.cast::<PyArrayDyn<f64>>() {
        return Err(shape_error(format!("{:?}", array.shape())));
    }
    if let Ok(array) = obj.cast::<PyUntypedArray>() {
        // Another dtype (int, float32, ...): numpy converts it, as np.asarray would.
        if array.ndim() != 1 || array.len() != n {
            return Err(shape_error(format!("{:?}", array.shape())));
        }
        // numpy would drop a complex array's imaginary part with only a warning.
        if array.dtype().kind() == b'c' {
            return Err(PyTypeError::new_err(format!("{name} must hold real numbers, got dtype {}", array.dtype())));
        }
        let converted: PyArrayLike1<'_, f64, AllowTypeChange> = obj
            .extract()
            .map_err(|_| PyTypeError::new_err(format!("{name} must hold floats, got dtype {}", array.dtype())))?;
        out.iter_mut().zip(converted.as_array().iter()).for_each(|(o, v)| *o = *v);
        return Ok(());
    }
    let not_a_sequence =
        |what: String| PyTypeError::new_err(format!("{name} must be a sequence of {n} floats, got {what}"));
    if obj.is_instance_of::<PyString>() {
        return Err(not_a_sequence("a str".to_owned()));
    }
    let seq = obj.cast::<PySequence>().map_err(|_| not_a_sequence(type_name(obj)))?;
    let len = seq.len()?;
    if len != n {
        return Err(shape_error(format!("({len},)")));
    }
    for (i, slot) in out.iter_mut().enumerate() {
        let item = seq.get_item(i)?;
        *slot = item
            .extract::<f64>()
            .map_err(|_| PyTypeError::new_err(format!("{name}[{i}] must be a float, got {}", type_name(&item))))?;
    }
    Ok(())
}

/// A length-`N` vector.
pub fn vector<const N: usize>(name: &str, obj: &Obj<'_>) -> PyResult<SVector<f64, N>> {
    let mut out = SVector::<f64, N>::zeros();
    read_floats(name, obj, out.as_mut_slice())?;
    Ok(out)
}

/// The `dof` joint values of a chain, zero-padded to [`JointVector`].
pub fn joint_vector(name: &str, obj: &Obj<'_>, dof: usize) -> PyResult<JointVector> {
    let mut out = JointVector::zeros();
    read_floats(name, obj, &mut out.as_mut_slice()[..dof])?;
    Ok(out)
}

/// A (rows, cols) float matrix, numpy converting other dtypes; its value at (i, j).
pub fn matrix(name: &str, obj: &Obj<'_>, rows: usize, cols: usize) -> PyResult<Vec<f64>> {
    if let Ok(array) = obj.cast::<PyArray2<f64>>() {
        // SAFETY: as in `read_floats`: the GIL is held and the data is copied out at
        // once. The fast path of a C-contiguous float array of the right shape (a
        // control tick's measurements), skipping the conversion machinery below.
        if array.shape() == [rows, cols]
            && let Ok(slice) = unsafe { array.as_slice() }
        {
            return Ok(slice.to_vec());
        }
    }
    refuse_complex(name, obj)?;
    let a: PyArrayLike2<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        PyTypeError::new_err(format!("{name} must be a ({rows}, {cols}) float array, got {}", type_name(obj)))
    })?;
    let v = a.as_array();
    if v.shape() != [rows, cols] {
        return Err(PyValueError::new_err(format!("{name} must have shape ({rows}, {cols}), got {:?}", v.shape())));
    }
    Ok(v.iter().copied().collect())
}

/// A series of samples: a 1-D array (n,) (width 1) or a 2-D array (n, width), numpy
/// converting other dtypes; its values row-major, n and width.
pub fn series(name: &str, obj: &Obj<'_>) -> PyResult<(Vec<f64>, usize, usize)> {
    refuse_complex(name, obj)?;
    if let Ok(a) = obj.extract::<PyArrayLike1<'_, f64, AllowTypeChange>>() {
        let v = a.as_array();
        return Ok((v.iter().copied().collect(), v.len(), 1));
    }
    let a: PyArrayLike2<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{name} must be a float array of shape (n,) or (n, width), got {}",
            type_name(obj)
        ))
    })?;
    let v = a.as_array();
    Ok((v.iter().copied().collect(), v.shape()[0], v.shape()[1]))
}

/// numpy would drop a complex array's imaginary part with only a warning.
fn refuse_complex(name: &str, obj: &Obj<'_>) -> PyResult<()> {
    match obj.cast::<PyUntypedArray>() {
        Ok(array) if array.dtype().kind() == b'c' => {
            Err(PyTypeError::new_err(format!("{name} must hold real numbers, got dtype {}", array.dtype())))
        }
        _ => Ok(()),
    }
}

pub fn type_name(obj: &Obj<'_>) -> String {
    obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "an object".to_owned())
}

/// A 1-D numpy array holding `v`.
pub fn to_py<'py>(py: Python<'py>, v: &[f64]) -> Vector<'py> {
    PyArray1::from_slice(py, v)
}

/// A C-ordered (rows, cols) numpy array of `f(i, j)`.
pub fn matrix_to_py<'py>(py: Python<'py>, rows: usize, cols: usize, f: impl Fn(usize, usize) -> f64) -> Matrix<'py> {
    PyArray2::from_owned_array(py, Array2::from_shape_fn((rows, cols), |(i, j)| f(i, j)))
}

/// The option of `options` (name, value) called `value`, else a `ValueError` listing them.
pub fn choice<T: Copy>(name: &str, value: &str, options: &[(&str, T)]) -> PyResult<T> {
    options.iter().find(|(n, _)| *n == value).map(|(_, v)| *v).ok_or_else(|| {
        let names: Vec<String> = options.iter().map(|(n, _)| format!("'{n}'")).collect();
        let listed = match names.split_last() {
            Some((last, [])) => last.clone(),
            Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
            None => String::new(),
        };
        PyValueError::new_err(format!("{name} must be {listed}, got {value:?}"))
    })
}

/// A config (or any serde type) from a Python mapping; an error names the field's path.
pub fn from_mapping<T: DeserializeOwned>(obj: &Obj<'_>) -> PyResult<T> {
    let mut de = pythonize::Depythonizer::from_object(obj);
    serde_path_to_error::deserialize(&mut de).map_err(|e| config_pyerr(&e))
}

/// A config (or any serde type) as Python dicts, lists and scalars.
pub fn to_mapping<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, value).map_err(|e| PyValueError::new_err(e.to_string()))
}
