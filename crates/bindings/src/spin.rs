//! The spin strategy for Python: `dtw_symmetric1`, `SpinHand`, `SpinController` and
//! `GaitingController` around `regrasp_control::strategies::spin` (configs from one
//! mapping each).

use numpy::PyArray2;
use numpy::ndarray::Array2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyType;
use regrasp_control::Controller;
use regrasp_control::dtw::dtw_symmetric1 as dtw;
use regrasp_control::strategies::spin::{
    DiskFrame, GaitingConfig, GaitingController, GaitingPhase, HandGeometry, SpinConfig, SpinController, SpinHand,
    SpinMeasurements, SpinPhase,
};

use crate::controller_methods::{CallPeriod, controller_pymethods};
use crate::convert::{Int, Matrix, Obj, Vector, from_mapping, matrix_to_py, series, to_mapping, to_py, vector};
use crate::errors::pyresult;

/// Dynamic time warping of series `a` (n,) or (n, width) and `b` (m,) or (m, width)
/// with the symmetric1 step pattern (eq. 8 of "Nonprehensile Manipulation for Rapid
/// Object Spinning via Multisensory Learning from Demonstration"), Euclidean distance
/// between samples. Returns (distance, path (L, 2) of (index in a, index in b)).
#[pyfunction]
fn dtw_symmetric1<'py>(py: Python<'py>, a: &Obj<'py>, b: &Obj<'py>) -> PyResult<(f64, Bound<'py, PyArray2<i64>>)> {
    let (va, _, wa) = series("a", a)?;
    let (vb, _, wb) = series("b", b)?;
    if wa != wb {
        return Err(PyValueError::new_err(format!("a and b must have the same width, got {wa} and {wb}")));
    }
    let out = pyresult(dtw(&va, &vb, wa))?;
    let path = Array2::from_shape_fn((out.path.len(), 2), |(i, j)| {
        let (p, q) = out.path[i];
        (if j == 0 { p } else { q }) as i64
    });
    Ok((out.distance, PyArray2::from_owned_array(py, path)))
}

fn measurements(joints: &Obj<'_>, camera: Option<(Int<i64>, f64)>) -> PyResult<SpinMeasurements> {
    Ok(SpinMeasurements {
        joints: vector::<4>("joints", joints)?,
        camera: camera.map(|(Int(t_ns), angle)| DiskFrame { t_ns, angle }),
    })
}

/// One tick of a spin or gaiting controller from the Python arguments of `update`.
fn tick<C: Controller<Measurements = SpinMeasurements>>(
    inner: &mut C,
    period: &mut CallPeriod,
    t_ns: Int<i64>,
    joints: &Obj<'_>,
    camera: Option<(Int<i64>, f64)>,
) -> PyResult<C::Command> {
    let m = measurements(joints, camera)?;
    pyresult(Controller::update(inner, t_ns.0, period.next(t_ns.0), &m))
}

/// The two fingers over the disk: geometry, tip centres, `J(theta)`, eq. 9's `J^T F`.
/// `geometry` maps the fields of `HandGeometry` (l1, l2, tip_radius, base_offset,
/// disk_x, disk_radius), all given; None: the in-hand paper's finger scaled (`defaults`).
#[pyclass(name = "SpinHand", module = "regrasp._native", frozen)]
pub struct PySpinHand {
    inner: SpinHand,
}

#[pymethods]
impl PySpinHand {
    #[new]
    #[pyo3(signature = (geometry = None))]
    fn new(geometry: Option<&Obj<'_>>) -> PyResult<Self> {
        let g = geometry.map(from_mapping::<HandGeometry>).transpose()?.unwrap_or(HandGeometry::SCALED);
        Ok(Self { inner: pyresult(SpinHand::new(g))? })
    }
    /// The default geometry, as a mapping.
    #[classmethod]
    fn defaults<'py>(_cls: &Bound<'py, PyType>, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_mapping(py, &HandGeometry::SCALED)
    }
    /// The geometry in force, as a mapping.
    fn geometry<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_mapping(py, self.inner.geometry())
    }
    /// Tip centres (2, 2): left then right (x, y) in frame R (m).
    fn tip_centers<'py>(&self, py: Python<'py>, q: &Obj<'py>) -> PyResult<Matrix<'py>> {
        let t = pyresult(self.inner.tip_centers(&vector::<4>("q", q)?))?;
        Ok(matrix_to_py(py, 2, 2, |i, j| t[i][j]))
    }
    /// The block-diagonal Jacobian (4, 4) of both tip centres.
    fn jacobian<'py>(&self, py: Python<'py>, q: &Obj<'py>) -> PyResult<Matrix<'py>> {
        let j = pyresult(self.inner.jacobian(&vector::<4>("q", q)?))?;
        Ok(matrix_to_py(py, 4, 4, |r, c| j[(r, c)]))
    }
    /// Eq. 9's `J(q)^T F` (4,): tangential forces (2,) along the disk's clockwise
    /// tangent at each tip and `normal` (N) into the disk.
    fn feedforward<'py>(
        &self,
        py: Python<'py>,
        q: &Obj<'py>,
        tangential: &Obj<'py>,
        normal: f64,
    ) -> PyResult<Vector<'py>> {
        let f = vector::<2>("tangential", tangential)?;
        let tau = pyresult(self.inner.feedforward(&vector::<4>("q", q)?, &[f[0], f[1]], normal))?;
        Ok(to_py(py, tau.as_slice()))
    }
    /// The disk's clockwise tangent (2,) at the contact of finger `index`'s tip at `tip` (2,).
    fn clockwise_tangent<'py>(&self, py: Python<'py>, index: Int<usize>, tip: &Obj<'py>) -> PyResult<Vector<'py>> {
        if index.0 > 1 {
            return Err(PyValueError::new_err(format!("index must be 0 (left) or 1 (right), got {}", index.0)));
        }
        Ok(to_py(py, pyresult(self.inner.clockwise_tangent(index.0, &vector::<2>("tip", tip)?))?.as_slice()))
    }
    /// Joint angles (4,) putting both tip centres at `radius` from the disk's centre,
    /// at polar angles pi/2 + beta (left) and -pi/2 + beta (right).
    fn pose<'py>(&self, py: Python<'py>, radius: f64, beta: f64) -> PyResult<Vector<'py>> {
        Ok(to_py(py, pyresult(self.inner.pose(radius, beta))?.as_slice()))
    }
    /// Radius of tip centres touching the disk (m).
    #[getter]
    fn contact_radius(&self) -> f64 {
        self.inner.contact_radius()
    }
}

/// The learned spin of "Nonprehensile Manipulation for Rapid Object Spinning via
/// Multisensory Learning from Demonstration": eq. 9 over the learned profile, then the
/// catch of eq. 10 from camera frames. `config` maps the fields of `SpinConfig` (see
/// `SpinController.defaults`); `profile` holds the learned table.
#[pyclass(name = "SpinController", module = "regrasp._native")]
pub struct PySpinController {
    pub(crate) inner: SpinController,
    pub(crate) period: CallPeriod,
}

controller_pymethods! {
    PySpinController,
    phases: SpinPhase,
    defaults: ("The default configuration (a two-sample placeholder profile), as a mapping.", SpinConfig::default()),
    config: "The configuration in force, as a mapping.",
    {
        #[new]
        fn new(config: &Obj<'_>) -> PyResult<Self> {
            let inner = pyresult(SpinController::new(from_mapping::<SpinConfig>(config)?))?;
            Ok(Self { inner, period: CallPeriod::default() })
        }
        /// One tick: encoder readings `joints` (4,) and the newest visible camera frame
        /// `camera` = (exposure t_ns, angle rad) or None. Returns (torques (4,), reference (4,)).
        #[pyo3(signature = (t_ns, joints, camera = None))]
        fn update<'py>(
            &mut self,
            py: Python<'py>,
            t_ns: Int<i64>,
            joints: &Obj<'py>,
            camera: Option<(Int<i64>, f64)>,
        ) -> PyResult<(Vector<'py>, Vector<'py>)> {
            let cmd = tick(&mut self.inner, &mut self.period, t_ns, joints, camera)?;
            Ok((to_py(py, cmd.torque.as_slice()), to_py(py, cmd.reference.as_slice())))
        }
        /// Joint angles (4,) of the open fingers and (4,) of the catch.
        fn poses<'py>(&self, py: Python<'py>) -> (Vector<'py>, Vector<'py>) {
            let (open, catch) = self.inner.poses();
            (to_py(py, open.as_slice()), to_py(py, catch.as_slice()))
        }
        /// When the catch was commanded (s of the loop's clock), or None.
        #[getter]
        fn catch_time(&self) -> Option<f64> {
            self.inner.catch_time()
        }
        /// The disk's rotation from the first frame (rad) at the newest frame, or None.
        #[getter]
        fn rotation(&self) -> Option<f64> {
            self.inner.tracker().newest().map(|(_, phi)| phi)
        }
        /// The disk's rate from the last two frames (rad/s), or None.
        #[getter]
        fn rate(&self) -> Option<f64> {
            self.inner.tracker().rate()
        }
        /// The learned profile's duration (s).
        #[getter]
        fn profile_duration(&self) -> f64 {
            self.inner.table().duration()
        }
    }
}

/// Finger gaiting, the paper's baseline: turns of at most `max_step` with regrasps
/// between them, each the camera-measured remainder. `config` maps `GaitingConfig`.
#[pyclass(name = "GaitingController", module = "regrasp._native")]
pub struct PyGaitingController {
    pub(crate) inner: GaitingController,
    pub(crate) period: CallPeriod,
}

controller_pymethods! {
    PyGaitingController,
    phases: GaitingPhase,
    defaults: ("The default configuration, as a mapping.", GaitingConfig::default()),
    {
        #[new]
        #[pyo3(signature = (config = None))]
        fn new(config: Option<&Obj<'_>>) -> PyResult<Self> {
            let config = config.map(from_mapping::<GaitingConfig>).transpose()?.unwrap_or_default();
            Ok(Self { inner: pyresult(GaitingController::new(config))?, period: CallPeriod::default() })
        }
        /// One tick, as `SpinController.update`. Returns (torques (4,), reference (4,)).
        #[pyo3(signature = (t_ns, joints, camera = None))]
        fn update<'py>(
            &mut self,
            py: Python<'py>,
            t_ns: Int<i64>,
            joints: &Obj<'py>,
            camera: Option<(Int<i64>, f64)>,
        ) -> PyResult<(Vector<'py>, Vector<'py>)> {
            let cmd = tick(&mut self.inner, &mut self.period, t_ns, joints, camera)?;
            Ok((to_py(py, cmd.torque.as_slice()), to_py(py, cmd.reference.as_slice())))
        }
        /// Turns commanded so far.
        #[getter]
        fn steps(&self) -> u32 {
            self.inner.steps()
        }
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(dtw_symmetric1, m)?)?;
    m.add_class::<PySpinHand>()?;
    m.add_class::<PySpinController>()?;
    m.add_class::<PyGaitingController>()?;
    Ok(())
}
