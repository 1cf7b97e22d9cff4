"""The four-finger hand's grasp mechanics and plant against independent oracles:
numpy's resultant for J_oᵀ B_g = 0 and J_oᵀ F_m = T on random grasps, exact recovery for
eq. 22 and the grasping/manipulating split, MuJoCo's own contact forces
(``mj_contactForce``, in MuJoCo's contact frame) for the friction cone and for the
fingertip F/T readings, and the plant's stated figures."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from regrasp import _native
from regrasp.experiments.fourfinger.config import FourFingerConfig
from regrasp.experiments.fourfinger.trial import CONTROL_PERIOD_NS, FourFingerTrial, build
from regrasp.models import chain_from_mjcf
from regrasp.plants.four_finger_hand import FINGER_NAMES, HandParameters, PipeParameters, finger_ik, pipe_inertia


def _random_grasp(rng: np.random.Generator) -> np.ndarray:
    while True:
        p = rng.uniform(-0.1, 0.1, (3, 3))
        if 0.5 * np.linalg.norm(np.cross(p[1] - p[0], p[2] - p[0])) > 1e-4:
            return p


def _resultant(points: np.ndarray, forces: np.ndarray) -> np.ndarray:
    f = forces.reshape(3, 3)
    return np.concatenate([f.sum(axis=0), np.cross(points, f).sum(axis=0)])


def test_grasping_forces_have_no_resultant_and_manipulating_forces_give_t_on_random_grasps() -> None:
    rng = np.random.default_rng(7)
    for _ in range(200):
        p = _random_grasp(rng)
        g = _native.ThreeContactGrasp(p)
        jo, bg = g.grasp_map(), g.grasping_basis()
        assert np.abs(jo.T @ bg).max() < 1e-12
        for k in range(3):  # numpy's own resultant of each grasping force
            assert np.abs(_resultant(p, bg[:, k])).max() < 1e-12
        t = rng.uniform(-5, 5, 6)
        w = rng.uniform(0.2, 3.0, 3)
        fm = g.manipulating_forces(w, t)
        np.testing.assert_allclose(_resultant(p, fm), t, atol=1e-8 * (1 + np.abs(t).max()))
        np.testing.assert_allclose(jo.T @ fm, t, atol=1e-8 * (1 + np.abs(t).max()))


def test_the_split_and_eq22_recover_known_components_exactly() -> None:
    rng = np.random.default_rng(8)
    for _ in range(100):
        p = _random_grasp(rng)
        g = _native.ThreeContactGrasp(p)
        w = rng.uniform(0.2, 3.0, 3)
        hg, hm = rng.uniform(0, 3, 3), rng.uniform(-3, 3, 6)
        jo = g.grasp_map()
        forces = g.grasping_basis() @ hg + (np.repeat(w, 3)[:, None] * jo) @ hm
        hg2, hm2 = g.decompose(w, forces)
        np.testing.assert_allclose(hg2, hg, atol=1e-8)
        np.testing.assert_allclose(hm2, hm, atol=1e-8)
        e = rng.normal(size=(3, 3))
        e /= np.linalg.norm(e, axis=1, keepdims=True)
        if abs(np.linalg.det(e)) < 0.1:
            continue
        abc = rng.uniform(-5, 5, 3)
        np.testing.assert_allclose(_native.grasp_decompose_along(abc @ e, e), abc, atol=1e-10)


def test_bad_grasp_inputs_name_the_quantity() -> None:
    with pytest.raises(ValueError, match="degenerate grasp: the contacts' triangle has area"):
        _native.ThreeContactGrasp([[0, 0, 0], [0.01, 0, 0], [0.02, 0, 0]])
    with pytest.raises(ValueError, match=r"\[e_14 e_13 e_12\] is singular"):
        _native.grasp_decompose_along([1, 2, 3], [[1, 0, 0], [0, 1, 0], [1, 1, 0]])
    with pytest.raises(ValueError, match="contact force"):
        _native.grasp_friction_angle([0, 0, 0], [0, 0, 1])


def test_the_pipe_and_the_drives_have_the_stated_figures() -> None:
    p = PipeParameters()
    # 218.2 g of PVC (1400 kg/m^3), 70 mm across, 135 mm long: a 5.7 mm wall.
    assert 1e3 * (p.diameter / 2 - p.inner_radius) == pytest.approx(5.7, abs=0.05)
    ro, ri = p.diameter / 2, p.inner_radius
    assert p.density * math.pi * (ro**2 - ri**2) * p.length == pytest.approx(p.mass, rel=1e-12)
    across, _, axis = pipe_inertia(p)
    assert axis == pytest.approx(p.mass * (ro**2 + ri**2) / 2)
    assert across == pytest.approx(p.mass * (3 * (ro**2 + ri**2) + p.length**2) / 12)
    h = HandParameters()
    assert h.armature == pytest.approx(3e-7 * 80**2, rel=0.05)
    assert h.torque_limit == pytest.approx(3 * 1.4 / (3000 * 2 * math.pi / 60) * 80 * 0.7, rel=0.01)


def test_an_unreachable_contact_is_refused_naming_the_finger() -> None:
    with pytest.raises(ValueError, match=r"contact of finger 3 \(middle\) is unreachable"):
        finger_ik(HandParameters(), 2, np.array([0.3, 0.0, 0.03]))


def _held_grasp(ticks: int):  # type: ignore[no-untyped-def]
    """The lift trial's plant and controller run for `ticks` control ticks past the
    fixture's release, yielding after each tick."""
    config = FourFingerConfig()
    b = build(FourFingerTrial.of(config, "hold"), 0)
    release = int(config.release_time * 1e9 / CONTROL_PERIOD_NS)
    for k in range(release + ticks):
        if k == release:
            b.plant.release()
        t = k * CONTROL_PERIOD_NS
        joints = b.encoders.read(t, b.plant.joints())
        tips = b.forces.read(t, b.plant.ft_forces()).reshape(4, 3)
        b.plant.step(b.controller.update(t, joints, tips), 2)
        if k >= release:
            yield b


def test_held_grasp_is_inside_the_friction_cone_by_mujocos_contact_forces() -> None:
    limit = math.atan(0.686)
    seen = 0
    for b in _held_grasp(150):
        m, d = b.plant.model, b.plant.data
        wrench = np.zeros(6)
        for i in range(d.ncon):
            con = d.contact[i]
            mujoco.mj_contactForce(m, d, i, wrench)
            # MuJoCo's contact frame: normal first, then the two tangents.
            mujoco_angle = math.atan2(math.hypot(wrench[1], wrench[2]), wrench[0])
            f_world = con.frame.reshape(3, 3).T @ wrench[:3]
            pipe_is_geom2 = int(con.geom2) == b.plant.pipe_geom
            on_pipe = f_world if pipe_is_geom2 else -f_world
            normal_into_pipe = con.frame[:3] if pipe_is_geom2 else -con.frame[:3]
            ours = _native.grasp_friction_angle(on_pipe, normal_into_pipe)
            assert ours == pytest.approx(mujoco_angle, abs=1e-9)
            assert ours < limit
            seen += 1
    assert seen >= 3 * 150


def test_fingertip_sensors_read_the_contact_forces() -> None:
    *_, held = _held_grasp(100)
    plant = held.plant
    truth = plant.contact_forces()  # from mj_contactForce
    reading = plant.tip_forces()
    world = np.array([plant.data.site_xmat[s].reshape(3, 3) @ reading[k] for k, s in enumerate(plant.sites)])
    assert np.linalg.norm(truth, axis=1)[[0, 1, 3]].min() > 1.0  # the grasp pushes
    # Tared for the tip's weight, at rest the sensor reads the contact force (the tips'
    # accelerations are tiny while holding).
    np.testing.assert_allclose(world, truth, atol=2e-3)


def test_the_controller_adds_the_tip_weight_back_to_the_raw_readings() -> None:
    """The F/T sensors read the finger's force on the tip body (the push less the tip's
    weight); told the tip's mass, the controller measures each tip's push from these raw
    readings and its own kinematics as the contact force MuJoCo reports
    (``mj_contactForce``), and as ``tip_forces`` (the weight added by the true
    orientation) rotated into the world; without the tip mass it is off by the weight."""
    *_, held = _held_grasp(100)
    plant = held.plant
    raw = plant.ft_forces().reshape(4, 3)
    world = np.array([plant.data.site_xmat[s].reshape(3, 3) @ plant.tip_forces()[k] for k, s in enumerate(plant.sites)])
    weight = HandParameters().tip_mass * plant.model.opt.gravity
    pushes = {}
    for name, tip_mass in (("compensated", HandParameters().tip_mass), ("naive", 0.0)):
        config = {**held.controller.config(), "tip_mass": tip_mass}
        chains = [chain_from_mjcf(plant.model, "world", f"{f}_ft") for f in FINGER_NAMES]
        controller = _native.FourFingerController(config, chains)
        controller.reset(0, plant.joints(), raw)
        controller.update(CONTROL_PERIOD_NS, plant.joints(), raw)
        last = controller.last()
        assert last is not None
        pushes[name] = last["measured_push"]
    np.testing.assert_allclose(pushes["compensated"], world, atol=1e-9)
    np.testing.assert_allclose(pushes["naive"], world - weight, atol=1e-9)
    # At rest the compensated push is the contact force (the tips barely accelerate).
    np.testing.assert_allclose(pushes["compensated"], plant.contact_forces(), atol=2e-3)


def test_the_contact_state_is_mujocos_contact_forces_and_point_velocities() -> None:
    """The per-tick contact state (read from MuJoCo's constraint rows) against MuJoCo's
    per-contact functions: ``mj_contactForce`` for the force and ``mj_objectVelocity`` of
    the two bodies for the tangential sliding speed of their material points."""
    seen = 0
    for b in _held_grasp(60):
        plant = b.plant
        m, d = plant.model, plant.data
        forces, points, slip = plant.contact_state()
        expected_forces, expected_slip = np.zeros((4, 3)), np.zeros(4)
        wrench, tip_vel, pipe_vel = np.zeros(6), np.zeros(6), np.zeros(6)
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, plant.pipe_body, pipe_vel, 0)
        for i in range(d.ncon):
            con = d.contact[i]
            other = int(con.geom1) if int(con.geom2) == plant.pipe_geom else int(con.geom2)
            k = plant.tip_geoms.index(other)
            mujoco.mj_contactForce(m, d, i, wrench)
            f_world = con.frame.reshape(3, 3).T @ wrench[:3]
            expected_forces[k] += f_world if int(con.geom2) == plant.pipe_geom else -f_world
            mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, plant.tip_bodies[k], tip_vel, 0)
            p = con.pos

            def at(vel: np.ndarray, body: int, p: np.ndarray = p, d: mujoco.MjData = d) -> np.ndarray:
                return vel[3:] + np.cross(vel[:3], p - d.xpos[body])

            rel = at(tip_vel, plant.tip_bodies[k]) - at(pipe_vel, plant.pipe_body)
            n = con.frame[:3]
            expected_slip[k] = np.linalg.norm(rel - n * (rel @ n))
            np.testing.assert_array_equal(points[k], con.pos)
            seen += 1
        np.testing.assert_allclose(forces, expected_forces, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(slip, expected_slip, rtol=1e-9, atol=1e-12)
    assert seen >= 3 * 60


def test_the_judges_friction_angles_are_the_native_angle() -> None:
    from regrasp.experiments.fourfinger import judge

    rng = np.random.default_rng(3)
    n = 200
    series = {"t": np.arange(n) * 2e-3}
    for a in "xyz":
        series[f"pipe_{a}"] = rng.normal(0, 1e-3, n)
    for k in range(4):
        for a in "xyz":
            series[f"f{k}_{a}"] = rng.normal(0, 2, n)
            series[f"cp{k}_{a}"] = rng.normal(0, 0.04, n)
        series[f"cp{k}_x"][rng.random(n) < 0.2] = np.nan  # tips off the pipe
    series["f0_x"][:5], series["f0_y"][:5], series["f0_z"][:5] = 0.01, 0.0, 0.0  # below 0.05 N
    angles = judge.friction_angles(series)
    for k in range(4):
        for i in range(n):
            f = np.array([series[f"f{k}_{a}"][i] for a in "xyz"])
            p = np.array([series[f"cp{k}_{a}"][i] - series[f"pipe_{a}"][i] for a in "xyz"])
            if not np.isfinite(p[0]) or np.linalg.norm(f) < 0.05:
                assert math.isnan(angles[i, k])
            else:
                native = _native.grasp_friction_angle(f, -np.array([p[0], p[1], 0.0]))
                assert angles[i, k] == pytest.approx(native, abs=1e-14)
