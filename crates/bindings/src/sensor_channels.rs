//! The sensor channels of `regrasp_rtloop` for Python: the delay line (with its
//! stale-data watchdog) and the sensor bank (saturation, noise, quantisation, latency).
//! Conversion only: the arithmetic is the crate's.

use numpy::PyArray1;
use pyo3::prelude::*;
use regrasp_rtloop::{DelayLine, NoiseAt, SensorBank};

use crate::convert::{Int, Obj, Vector, choice, read_floats};
use crate::errors::loop_result;

/// A delay line with an optional stale-data watchdog (see `regrasp.rtloop.DelayLine`).
#[pyclass(name = "DelayLine", module = "regrasp._native")]
pub struct PyDelayLine {
    pub(crate) inner: DelayLine,
}

#[pymethods]
impl PyDelayLine {
    #[new]
    #[pyo3(signature = (latency_ns, width, capacity, *, limit_ns = None, start_ns = Int(0)))]
    #[pyo3(text_signature = "(latency_ns, width, capacity, *, limit_ns=None, start_ns=0)")]
    fn new(
        latency_ns: Int<u64>,
        width: Int<usize>,
        capacity: Int<usize>,
        limit_ns: Option<Int<u64>>,
        start_ns: Int<u64>,
    ) -> PyResult<Self> {
        let latency_ns = latency_ns.0;
        let width = width.0;
        let capacity = capacity.0;
        let start_ns = start_ns.0;
        let limit_ns = limit_ns.map(|Int(limit)| limit);
        let inner = loop_result(DelayLine::new(latency_ns, width, capacity))?;
        let inner = match limit_ns {
            Some(limit) => loop_result(inner.with_watchdog(limit, start_ns))?,
            None => inner,
        };
        Ok(Self { inner })
    }

    #[getter]
    fn latency_ns(&self) -> u64 {
        self.inner.latency_ns()
    }
    #[getter]
    fn width(&self) -> usize {
        self.inner.width()
    }
    #[getter]
    fn capacity(&self) -> usize {
        self.inner.capacity()
    }
    #[getter]
    fn limit_ns(&self) -> Option<u64> {
        self.inner.limit_ns()
    }
    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn push(&mut self, t_sample_ns: Int<u64>, values: &Obj<'_>) -> PyResult<()> {
        let t_sample_ns = t_sample_ns.0;
        let mut v = vec![0.0; self.inner.width()];
        read_floats("values", values, &mut v)?;
        loop_result(self.inner.push(t_sample_ns, &v))
    }

    fn latest<'py>(&self, py: Python<'py>, t_now_ns: Int<u64>) -> PyResult<Option<(u64, Vector<'py>)>> {
        let t_now_ns = t_now_ns.0;
        Ok(loop_result(self.inner.latest(t_now_ns))?.map(|s| (s.t_sample_ns, PyArray1::from_slice(py, s.values))))
    }

    fn check(&self, t_now_ns: Int<u64>) -> PyResult<()> {
        let t_now_ns = t_now_ns.0;
        loop_result(self.inner.check(t_now_ns))
    }

    fn __repr__(&self) -> String {
        self.inner.to_string()
    }
}

/// A bank of sampled sensor channels (see `regrasp_rtloop::SensorBank`).
#[pyclass(name = "SensorBank", module = "regrasp._native")]
pub struct PySensorBank {
    pub(crate) inner: SensorBank,
    // The arguments copied out of numpy, allocated once.
    truth: Vec<f64>,
    noise: Vec<f64>,
}

#[pymethods]
impl PySensorBank {
    #[new]
    #[pyo3(signature = (resolution, *, range = f64::INFINITY, noise_at = "counts", latency_ns = Int(0), capacity = Int(4)))]
    #[pyo3(text_signature = "(resolution, *, range=inf, noise_at='counts', latency_ns=0, capacity=4)")]
    fn new(
        resolution: Vec<f64>,
        range: f64,
        noise_at: &str,
        latency_ns: Int<u64>,
        capacity: Int<usize>,
    ) -> PyResult<Self> {
        let noise_at = choice("noise_at", noise_at, &[("counts", NoiseAt::Counts), ("signal", NoiseAt::Signal)])?;
        let inner = loop_result(SensorBank::new(&resolution, range, noise_at, latency_ns.0, capacity.0))?;
        let width = inner.width();
        Ok(Self { inner, truth: vec![0.0; width], noise: vec![0.0; width] })
    }

    #[getter]
    fn width(&self) -> usize {
        self.inner.width()
    }
    #[getter]
    fn latency_ns(&self) -> u64 {
        self.inner.latency_ns()
    }

    #[pyo3(signature = (truth, noise = None))]
    fn sample<'py>(&mut self, py: Python<'py>, truth: &Obj<'py>, noise: Option<&Obj<'py>>) -> PyResult<Vector<'py>> {
        let noisy = self.copy_in(truth, noise)?;
        let noise = noisy.then_some(self.noise.as_slice());
        Ok(PyArray1::from_slice(py, loop_result(self.inner.sample(&self.truth, noise))?))
    }

    #[pyo3(signature = (t_ns, truth, noise = None))]
    fn read<'py>(
        &mut self,
        py: Python<'py>,
        t_ns: Int<u64>,
        truth: &Obj<'py>,
        noise: Option<&Obj<'py>>,
    ) -> PyResult<Vector<'py>> {
        let noisy = self.copy_in(truth, noise)?;
        let noise = noisy.then_some(self.noise.as_slice());
        Ok(PyArray1::from_slice(py, loop_result(self.inner.read(t_ns.0, &self.truth, noise))?))
    }
}

impl PySensorBank {
    /// Copies `truth` (and `noise`, when given) out of numpy into the buffers; whether
    /// there was noise.
    fn copy_in(&mut self, truth: &Obj<'_>, noise: Option<&Obj<'_>>) -> PyResult<bool> {
        read_floats("truth", truth, &mut self.truth)?;
        if let Some(noise) = noise {
            read_floats("noise", noise, &mut self.noise)?;
        }
        Ok(noise.is_some())
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyDelayLine>()?;
    m.add_class::<PySensorBank>()?;
    Ok(())
}
