//! `ComputedTorque` for Python: conversion and error mapping around
//! `regrasp_control::computed_torque`.

use numpy::PyArray1;
use pyo3::prelude::*;
use regrasp_control::computed_torque::{ComputedTorque, ComputedTorqueConfig, JointReference, JointState};

use crate::chain::PySerialChain;
use crate::convert::{Obj, Vector, joint_vector, to_py};
use crate::errors::pyresult;

/// The computed-torque law (eq. 2 of "Dynamic Regrasping with Asynchronous Vision Feedback
/// using a Minimalist Robotic System") over a model of the arm, with torque limits.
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
        kp: &Obj<'_>,
        kd: &Obj<'_>,
        torque_limit: &Obj<'_>,
        compensate_losses: bool,
    ) -> PyResult<Self> {
        let chain = model.get().named.chain;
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
    fn kp<'py>(&self, py: Python<'py>) -> Vector<'py> {
        self.vector(py, &self.inner.config().kp)
    }
    #[getter]
    fn kd<'py>(&self, py: Python<'py>) -> Vector<'py> {
        self.vector(py, &self.inner.config().kd)
    }
    #[getter]
    fn torque_limit<'py>(&self, py: Python<'py>) -> Vector<'py> {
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
        q: &Obj<'py>,
        qd: &Obj<'py>,
        q_des: &Obj<'py>,
        qd_des: &Obj<'py>,
        qdd_des: &Obj<'py>,
    ) -> PyResult<Vector<'py>> {
        Ok(self.vector(py, &self.command_inner(q, qd, q_des, qd_des, qdd_des)?.torque))
    }

    /// Like :meth:`update`, also giving the unclipped torques and which joints were clipped:
    /// ``(torque, unclipped, saturated)``.
    #[allow(clippy::type_complexity)]
    fn command<'py>(
        &self,
        py: Python<'py>,
        q: &Obj<'py>,
        qd: &Obj<'py>,
        q_des: &Obj<'py>,
        qd_des: &Obj<'py>,
        qdd_des: &Obj<'py>,
    ) -> PyResult<(Vector<'py>, Vector<'py>, Bound<'py, PyArray1<bool>>)> {
        let c = self.command_inner(q, qd, q_des, qd_des, qdd_des)?;
        let n = self.inner.model().dof();
        let saturated: Vec<bool> = (0..n).map(|i| c.saturated & (1 << i) != 0).collect();
        Ok((self.vector(py, &c.torque), self.vector(py, &c.unclipped), PyArray1::from_vec(py, saturated)))
    }
}

impl PyComputedTorque {
    fn vector<'py>(&self, py: Python<'py>, v: &regrasp_kinematics::serial_chain::JointVector) -> Vector<'py> {
        to_py(py, &v.as_slice()[..self.inner.model().dof()])
    }

    fn command_inner(
        &self,
        q: &Obj<'_>,
        qd: &Obj<'_>,
        q_des: &Obj<'_>,
        qd_des: &Obj<'_>,
        qdd_des: &Obj<'_>,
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
