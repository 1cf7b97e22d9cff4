//! `ComputedTorque` for Python: conversion and error mapping around
//! `regrasp_control::computed_torque`.

use numpy::PyArray1;
use pyo3::prelude::*;
use regrasp_control::computed_torque::{ComputedTorque, ComputedTorqueConfig, JointReference, JointState};

use crate::chain::{PySerialChain, joint_vector};
use crate::errors::pyresult;

/// The computed-torque law of seed 001, eq. 2, over a model of the arm, with torque limits.
#[pyclass(name = "ComputedTorque", module = "regrasp._native", frozen)]
pub struct PyComputedTorque {
    inner: ComputedTorque,
    model: Py<PySerialChain>,
}

#[pymethods]
impl PyComputedTorque {
    #[new]
    #[pyo3(signature = (model, kp, kd, torque_limit, compensate_losses = true))]
    fn new(
        model: Bound<'_, PySerialChain>,
        kp: &Bound<'_, PyAny>,
        kd: &Bound<'_, PyAny>,
        torque_limit: &Bound<'_, PyAny>,
        compensate_losses: bool,
    ) -> PyResult<Self> {
        let chain = model.get().chain;
        let n = chain.dof();
        let config = ComputedTorqueConfig {
            kp: joint_vector("kp", kp, n)?,
            kd: joint_vector("kd", kd, n)?,
            torque_limit: joint_vector("torque_limit", torque_limit, n)?,
            compensate_losses,
        };
        Ok(Self { inner: pyresult(ComputedTorque::new(chain, config))?, model: model.unbind() })
    }

    /// The controller's model of the arm (H̃, C̃, g̃).
    #[getter]
    fn model(&self, py: Python<'_>) -> Py<PySerialChain> {
        self.model.clone_ref(py)
    }
    #[getter]
    fn kp<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.vector(py, &self.inner.config().kp)
    }
    #[getter]
    fn kd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.vector(py, &self.inner.config().kd)
    }
    #[getter]
    fn torque_limit<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.vector(py, &self.inner.config().torque_limit)
    }
    #[getter]
    fn compensate_losses(&self) -> bool {
        self.inner.config().compensate_losses
    }

    /// Torques (dof,) for the measured (q, qd) and the reference (q_des, qd_des, qdd_des),
    /// clipped to ±torque_limit.
    fn update<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        q_des: &Bound<'py, PyAny>,
        qd_des: &Bound<'py, PyAny>,
        qdd_des: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.vector(py, &self.command_inner(q, qd, q_des, qd_des, qdd_des)?.torque))
    }

    /// Like :meth:`update`, also giving the unclipped torques and which joints were clipped:
    /// ``(torque, unclipped, saturated)``.
    #[allow(clippy::type_complexity)]
    fn command<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        q_des: &Bound<'py, PyAny>,
        qd_des: &Bound<'py, PyAny>,
        qdd_des: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<bool>>)> {
        let c = self.command_inner(q, qd, q_des, qd_des, qdd_des)?;
        let n = self.inner.model().dof();
        let saturated: Vec<bool> = (0..n).map(|i| c.saturated & (1 << i) != 0).collect();
        Ok((self.vector(py, &c.torque), self.vector(py, &c.unclipped), PyArray1::from_vec(py, saturated)))
    }
}

impl PyComputedTorque {
    fn vector<'py>(
        &self,
        py: Python<'py>,
        v: &regrasp_kinematics::serial_chain::JointVector,
    ) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &v.as_slice()[..self.inner.model().dof()])
    }

    fn command_inner(
        &self,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        q_des: &Bound<'_, PyAny>,
        qd_des: &Bound<'_, PyAny>,
        qdd_des: &Bound<'_, PyAny>,
    ) -> PyResult<regrasp_control::computed_torque::TorqueCommand> {
        let n = self.inner.model().dof();
        let state = JointState { q: joint_vector("q", q, n)?, qd: joint_vector("qd", qd, n)? };
        let reference = JointReference {
            q: joint_vector("q_des", q_des, n)?,
            qd: joint_vector("qd_des", qd_des, n)?,
            qdd: joint_vector("qdd_des", qdd_des, n)?,
        };
        pyresult(self.inner.update(&state, &reference))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyComputedTorque>()
}
