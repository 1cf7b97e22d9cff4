"""The ViperX plant: torque motors within the description's force ranges, primitive
collision shapes, a gripper that closes within a catch's time, and invdiscrete making
mj_inverse consistent with the integrator."""

from __future__ import annotations

import mujoco
import numpy as np

from regrasp.plants import vx300s


def test_primitive_collision_shapes_only() -> None:
    model = vx300s.load_model()
    primitives = {
        int(t)
        for t in (
            mujoco.mjtGeom.mjGEOM_PLANE,
            mujoco.mjtGeom.mjGEOM_BOX,
            mujoco.mjtGeom.mjGEOM_CAPSULE,
            mujoco.mjtGeom.mjGEOM_CYLINDER,
            mujoco.mjtGeom.mjGEOM_SPHERE,
        )
    }
    assert set(model.geom_type.tolist()) <= primitives
    assert model.nmesh == 0


def test_arm_motors_are_torque_motors_clipped_to_the_force_ranges() -> None:
    plant = vx300s.Vx300s()
    plant.reset()
    plant.step(np.full(6, 1000.0))
    forces = plant.data.actuator_force[plant.motor_index]
    np.testing.assert_allclose(forces, vx300s.TORQUE_LIMITS)
    # A torque motor: the joint force is the command (gear 1), not a servo's.
    plant.step(np.array([1.0, -2.0, 3.0, -0.5, 0.25, -0.125]))
    np.testing.assert_allclose(plant.data.qfrc_actuator[plant.dof_index], [1.0, -2.0, 3.0, -0.5, 0.25, -0.125])


def test_gripper_closes_fast_enough_to_catch() -> None:
    plant = vx300s.Vx300s()
    plant.reset(gripper=vx300s.GRIPPER_OPEN)
    gravity = plant.chain().gravity_forces(vx300s.HOME)  # hold the arm still meanwhile
    steps = 0
    while plant.gripper_opening() > vx300s.GRIPPER_CLOSED + 0.001:
        plant.step(gravity, gripper=vx300s.GRIPPER_CLOSED)
        steps += 1
        assert steps < 200, "jaws still open after 0.2 s"
    close_time = steps * plant.timestep
    # Near the apex an object falls g t^2 / 2: 4.4 mm in 30 ms; the jaws must beat that.
    print(
        f"\njaws close from {vx300s.GRIPPER_OPEN * 2000:.0f} mm to within 2 mm of {vx300s.GRIPPER_CLOSED * 2000:.0f} mm in {close_time * 1000:.0f} ms"
    )
    assert close_time < 0.06
    for _ in range(100):
        plant.step(gravity, gripper=vx300s.GRIPPER_CLOSED)
    right = plant.data.qpos[plant.finger_qpos + 1]
    assert abs(right + plant.gripper_opening()) < 1e-4  # the right finger mirrors the left
    assert abs(plant.gripper_opening() - vx300s.GRIPPER_CLOSED) < 1e-3


def test_invdiscrete_makes_mj_inverse_match_the_integrator() -> None:
    def mismatch(invdiscrete: bool) -> float:
        plant = vx300s.Vx300s()
        if not invdiscrete:
            plant.model.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_INVDISCRETE)
        m, d = plant.model, plant.data
        plant.reset(np.array([0.0, -0.6, 0.2, 0.0, -0.2, 0.0]))
        rng = np.random.default_rng(0)
        worst = 0.0
        for _ in range(50):
            tau = rng.uniform(-0.3, 0.3, 6) * vx300s.TORQUE_LIMITS
            before = mujoco.MjData(m)
            before.qpos[:], before.qvel[:], before.act[:] = d.qpos, d.qvel, d.act
            before.ctrl[:] = d.ctrl
            plant.step(tau)
            before.ctrl[plant.motor_index] = tau
            before.qacc[:] = (d.qvel - before.qvel) / m.opt.timestep
            mujoco.mj_inverse(m, before)
            applied = tau  # gear 1, within the force ranges
            worst = max(worst, float(np.max(np.abs(before.qfrc_inverse[plant.dof_index] - applied))))
        return worst

    with_flag, without = mismatch(True), mismatch(False)
    print(
        f"\nmax |qfrc_inverse - applied torque| over 50 steps: {with_flag:.1e} N m with invdiscrete, {without:.1e} without"
    )
    assert with_flag < 1e-6 < without
