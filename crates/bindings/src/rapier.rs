//! `RapierInHandPlant` for Python: `regrasp_sim_rapier::InHandPlant`, the in-hand scene
//! in rapier3d, with the accessors of the MuJoCo plant the in-hand trial reads.

use nalgebra::Vector2;
use pyo3::prelude::*;
use regrasp_sim_rapier::{ContactParameters, Cube, HandParameters, InHandPlant};

use crate::convert::{Int, Obj, Vector, to_py, vector};
use crate::errors::pyresult;

/// The in-hand regrasping scene of "Dynamic In-Hand Regrasping Using a High-Speed Robot
/// Hand and High-Speed Vision" in rapier3d (f64, enhanced determinism): two 2-DoF
/// fingers with hemispherical tips and a cube of side `cube_size` (m) and mass
/// `cube_mass` (kg) on a low-friction table. The MuJoCo plant's figures, the frictions,
/// armature and torque limit given; `substep_ns` is the physics substep.
#[pyclass(name = "RapierInHandPlant", module = "regrasp._native", unsendable)]
pub struct PyRapierInHandPlant {
    inner: InHandPlant,
}

#[pymethods]
impl PyRapierInHandPlant {
    #[new]
    #[pyo3(signature = (cube_size, cube_mass, *, table_friction = 0.07, tip_friction = 1.0, armature = 2e-4, torque_limit = 2.0, substep_ns = Int(100_000)))]
    #[pyo3(
        text_signature = "(cube_size, cube_mass, *, table_friction=0.07, tip_friction=1.0, armature=2e-4, torque_limit=2.0, substep_ns=100000)"
    )]
    fn new(
        cube_size: f64,
        cube_mass: f64,
        table_friction: f64,
        tip_friction: f64,
        armature: f64,
        torque_limit: f64,
        substep_ns: Int<i64>,
    ) -> PyResult<Self> {
        let Int(substep_ns) = substep_ns;
        let hand = HandParameters { armature, torque_limit, ..HandParameters::default() };
        let contact = ContactParameters { table_friction, tip_friction, substep_ns, ..ContactParameters::default() };
        let cube = Cube { size: cube_size, mass: cube_mass };
        Ok(Self { inner: pyresult(InHandPlant::new(hand, contact, cube))? })
    }

    /// Puts the cube at `cube_xy` turned by `cube_theta` and both fingertips on its side
    /// faces at the contact abscissa `grasp_x`; returns the joint angles (4,).
    #[pyo3(signature = (cube_xy, cube_theta, grasp_x, t_ns = Int(0)))]
    #[pyo3(text_signature = "($self, cube_xy, cube_theta, grasp_x, t_ns=0)")]
    fn place<'py>(
        &mut self,
        py: Python<'py>,
        cube_xy: &Obj<'py>,
        cube_theta: f64,
        grasp_x: f64,
        t_ns: Int<i64>,
    ) -> PyResult<Vector<'py>> {
        let xy: Vector2<f64> = vector::<2>("cube_xy", cube_xy)?;
        let q = pyresult(self.inner.place(xy, cube_theta, grasp_x, t_ns.0))?;
        Ok(to_py(py, q.as_slice()))
    }

    /// Holds `torque` (4,) N m on the motors, saturated at the torque limit.
    fn set_torque(&mut self, torque: &Obj<'_>) -> PyResult<()> {
        pyresult(self.inner.set_torque(&vector::<4>("torque", torque)?))
    }

    /// Steps the physics by as many whole substeps as fit before `t_ns`.
    fn advance(&mut self, t_ns: Int<i64>) -> PyResult<()> {
        pyresult(self.inner.advance(t_ns.0))
    }

    /// The plant's time (ns).
    #[getter]
    fn t_ns(&self) -> i64 {
        self.inner.t_ns()
    }

    /// Joint angles (4,) rad.
    fn joint_positions<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.joint_positions().as_slice())
    }

    /// Joint rates (4,) rad/s.
    fn joint_velocities<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.joint_velocities().as_slice())
    }

    /// (x, y, z, yaw) of the cube, yaw in (-pi, pi].
    fn cube_pose(&self) -> (f64, f64, f64, f64) {
        let p = self.inner.cube_pose();
        (p.x, p.y, p.z, p.yaw)
    }

    /// (vx, vy, vz, wx, wy, wz) of the cube in the world frame.
    fn cube_velocity<'py>(&self, py: Python<'py>) -> Vector<'py> {
        to_py(py, self.inner.cube_velocity().as_slice())
    }

    /// (left, right) total normal force (N) of each finger on the cube.
    fn finger_forces_pair(&self) -> (f64, f64) {
        let [l, r] = self.inner.finger_forces();
        (l, r)
    }

    /// Where each fingertip touches the cube (world x, y), or None: {"left": .., "right": ..}.
    fn tip_contact_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        for (side, p) in ["left", "right"].iter().zip(self.inner.tip_contact_points()) {
            match p {
                Some(p) => d.set_item(side, to_py(py, p.as_slice()))?,
                None => d.set_item(side, py.None())?,
            }
        }
        Ok(d)
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRapierInHandPlant>()
}
