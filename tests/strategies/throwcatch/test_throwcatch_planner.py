"""Algorithm 1 (the throw-and-catch paper) through the Python API, checked against MuJoCo: the planned
joints put the pinch site (mj_kinematics) on the planned end-effector pose, mj_jacSite
times q̇_d is the planned end-effector velocity, q̈_d is the derivative of q̇_d; and the
bad input of the native API gives clear errors."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from regrasp import PlanInfeasible
from regrasp.experiments.throwcatch.planner import Plan, ThrowCatchController, preview, refine_residual, throw_error
from regrasp.plants import vx300s

START = np.array([0.44, 0.0, 0.10])
LEVEL = np.array([1.0, 0.0, 0.0, 0.0])


@pytest.fixture(scope="module")
def arm():
    model = vx300s.load_model()
    chain = vx300s.Vx300s(model).chain()
    q0 = chain.ik(START, np.eye(3), np.array([0.0, 0.3, 0.9, 0.0, -1.2, 0.0]))
    return model, chain, q0


def _object_at(chain, q0, offset=(0.004, 0.0, 0.003)):
    p, r = chain.forward_kinematics(q0)
    return p + r @ np.asarray(offset), LEVEL


def test_plan_against_mujoco_kinematics(arm) -> None:
    model, chain, q0 = arm
    controller = ThrowCatchController(chain, {"residual": {"x": 0.003, "z": -0.002, "pitch": 0.02}})
    plan = preview(controller, q0, *_object_at(chain, q0))
    data = mujoco.MjData(model)
    plant = vx300s.Vx300s(model)
    site = model.site(vx300s.TIP_SITE).id
    jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
    worst_pose = worst_twist = 0.0
    for k in range(0, len(plan.t), 7):
        data.qpos[:] = model.qpos0
        data.qpos[plant.qpos_index] = plan.q[k]
        data.qvel[:] = 0.0
        data.qvel[plant.dof_index] = plan.qd[k]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        quat = np.empty(4)
        mujoco.mju_mat2Quat(quat, data.site_xmat[site])
        dq = abs(abs(float(quat @ plan.ee_quaternion[k])) - 1.0)
        worst_pose = max(worst_pose, float(np.abs(data.site_xpos[site] - plan.ee_position[k]).max()), dq)
        mujoco.mj_jacSite(model, data, jacp, jacr, site)
        v = jacp[:, plant.dof_index] @ plan.qd[k]
        worst_twist = max(worst_twist, float(np.abs(v - plan.ee_velocity[k]).max()))
    assert worst_pose < 1e-8, worst_pose
    assert worst_twist < 1e-8, worst_twist
    # q̈_d against central differences of q̇_d, away from the release (a C2 joint).
    dt = plan.t[1] - plan.t[0]
    inner = [k for k in range(1, len(plan.t) - 1) if abs(plan.t[k] - plan.release_time) > 1.5 * dt]
    fd = (plan.qd[[k + 1 for k in inner]] - plan.qd[[k - 1 for k in inner]]) / (2 * dt)
    assert np.abs(fd - plan.qdd[inner]).max() < 0.01 * np.abs(plan.qdd).max()
    # The release is at the planned instant, the apex v/g later, the catch at rest.
    assert plan.release_time == pytest.approx(0.25)
    assert plan.apex_time - plan.release_time == pytest.approx(1.6 / 9.81)
    assert np.abs(plan.qd[-1]).max() < 1e-9
    assert 0.5 < plan.stats["max_torque_ratio"] < 0.9


def test_plan_starts_where_the_arm_is_and_desired_flight_is_ballistic(arm) -> None:
    _, chain, q0 = arm
    plan = preview(ThrowCatchController(chain), q0, *_object_at(chain, q0))
    np.testing.assert_allclose(plan.q[0], q0, atol=1e-9)
    t = plan.t - plan.release_time
    flight = (t > 0) & (plan.t < plan.apex_time)
    z = plan.object_desired_position[flight, 2]
    expected = 0.20 + 1.6 * t[flight] - 0.5 * 9.81 * t[flight] ** 2
    np.testing.assert_allclose(z, expected, atol=1e-12)
    apex = plan.desired_apex[0]
    assert apex[2] == pytest.approx(0.20 + 1.6**2 / (2 * 9.81))


def test_infeasible_throws_raise_plan_infeasible(arm) -> None:
    _, chain, q0 = arm
    with pytest.raises(PlanInfeasible, match="N m at joint index|rad/s"):
        preview(ThrowCatchController(chain, {"vertical_speed": 4.0}), q0, *_object_at(chain, q0))
    strong = {"torque_limit": [1e6] * 6, "max_joint_speed": 1e6, "singular_threshold": 1e-12}
    with pytest.raises(PlanInfeasible, match="out of reach"):
        far = ThrowCatchController(chain, {"release_position": [0.9, 0.0, 0.2], **strong})  # type: ignore[typeddict-item]
        preview(far, q0, *_object_at(chain, q0))


def test_bad_input_is_refused_by_name(arm) -> None:
    _, chain, q0 = arm
    with pytest.raises(ValueError, match="vertical_speed must be within"):
        ThrowCatchController(chain, {"vertical_speed": -1.0})
    with pytest.raises(ValueError, match="close_lead"):
        ThrowCatchController(chain, {"close_lead": 0.3})
    with pytest.raises(ValueError, match=r"kp must have one entry per joint \(6\), got 2"):
        ThrowCatchController(chain, {"kp": [1.0, 2.0]})
    with pytest.raises(ValueError, match="config field kp: invalid length 9"):
        ThrowCatchController(chain, {"kp": [1.0] * 9})
    with pytest.raises(ValueError, match="config field release_position: expected sequence of length 3, got 2"):
        ThrowCatchController(chain, {"release_position": [0.4, 0.0]})
    with pytest.raises(ValueError, match="config field refinement.gain: "):
        ThrowCatchController(chain, {"refinement": {"gain": "high"}})  # type: ignore[typeddict-item]
    with pytest.raises(ValueError, match="config field max_residual_pitch: unknown field `max_residual_pitch`"):
        ThrowCatchController(chain, {"max_residual_pitch": 0.3})  # type: ignore[typeddict-unknown-key]
    controller = ThrowCatchController(chain)
    assert controller.plan() is None and controller.phase == "observing"
    controller.reset(0, q0)
    bad = q0.copy()
    bad[4] = math.nan
    with pytest.raises(ValueError, match=r"q\[4\] must be finite"):
        controller.update(1_000_000, bad, np.zeros(6))
    assert controller.phase == "fault"
    controller.reset(0, q0)
    with pytest.raises(ValueError, match="camera quaternion must have unit norm"):
        controller.update(1_000_000, q0, np.zeros(6), (0, START, [1.0, 1.0, 0.0, 0.0]))
    # A NaN frame reaches the controller, which refuses it and makes its safe stop.
    with pytest.raises(ValueError, match=r"measurement camera\.x must be finite, got NaN"):
        controller.update(2_000_000, q0, np.zeros(6), (0, [math.nan, 0.0, 0.0], LEVEL))
    assert controller.phase == "fault"
    controller.update(3_000_000, q0, np.zeros(6))
    with pytest.raises(ValueError, match="update time must increase"):
        controller.update(3_000_000, q0, np.zeros(6))
    with pytest.raises(ValueError, match="q_start must have shape"):
        controller.preview(np.zeros(3), START, LEVEL)


def test_throw_error_and_the_residual_update() -> None:
    start = (np.array([0.44, 0.0, 0.1]), LEVEL)
    apex = (np.array([0.44, 0.0, 0.33]), LEVEL)
    e = throw_error(start, apex, start, apex)
    assert max(abs(float(e[k])) for k in ("x", "y", "z", "pitch")) < 1e-15  # type: ignore[arg-type]
    short = (np.array([0.443, 0.0, 0.325]), LEVEL)
    e = throw_error(start, short, start, apex)
    assert e["x"] == pytest.approx(-0.003, abs=1e-12) and e["z"] == pytest.approx(0.005, abs=1e-12)
    half = math.radians(2.0) / 2
    turned = (apex[0], np.array([math.cos(half), 0.0, math.sin(half), 0.0]))
    assert throw_error(start, turned, start, apex)["pitch"] == pytest.approx(-math.radians(2.0), abs=1e-12)
    r = refine_residual((0.0, 0.0, 0.0), (-0.003, 0.005, -0.03), gain=0.5)
    assert r == pytest.approx((-0.0015, 0.0025, -0.015))
    assert refine_residual((0.0, 0.0, 0.0), (1.0, -1.0, 1.0), gain=1.0, max_translation=0.01, max_pitch=0.1) == (
        0.01,
        -0.01,
        0.1,
    )
    with pytest.raises(ValueError, match=r"gain must be within \(0, 2\)"):
        refine_residual((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), gain=2.0)
    with pytest.raises(ValueError, match="error.z must be finite"):
        refine_residual((0.0, 0.0, 0.0), (0.0, math.nan, 0.0))
    with pytest.raises(ValueError, match="jaw axis"):
        throw_error(start, apex, start, apex, jaw_axis=(0.0, 0.0, 1.0))


def test_the_config_round_trips_for_the_models_joints(arm) -> None:
    _, chain, _ = arm
    defaults = ThrowCatchController.defaults()
    assert len(defaults["kp"]) == 8  # MAX_DOF entries; a 6-joint model uses the first 6
    config = ThrowCatchController(chain, defaults).config()
    assert config["kp"] == [1600.0] * 6 + [0.0, 0.0]
    assert {k: v for k, v in config.items() if k not in ("kp", "kd")} == {
        k: v for k, v in defaults.items() if k not in ("kp", "kd")
    }


def test_plan_dataclass_holds_every_field(arm) -> None:
    _, chain, q0 = arm
    d = ThrowCatchController(chain).preview(q0, *_object_at(chain, q0))
    assert set(Plan.__dataclass_fields__) <= set(d)
