"""The throw-and-catch plant and camera: the jaws hold the object against gravity and
let it go in free fall when they open; the pose camera's noise is what its config says,
motion blur loses fast objects, and its frames are repeatable from a seed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from regrasp.models import ComputedTorque
from regrasp.plants import vx300s
from regrasp.plants.throw_scene import ObjectBody, ThrowScene
from regrasp.sensors.pose_camera import SpatialPoseEstimator

LEVEL = np.array([1.0, 0.0, 0.0, 0.0])


def _held_scene(body: ObjectBody) -> tuple[ThrowScene, ComputedTorque, np.ndarray]:
    scene = ThrowScene(body)
    chain = scene.chain(scene.contact_opening)
    q0 = chain.ik([0.44, 0.0, 0.10], np.eye(3), [0.0, 0.3, 0.9, 0.0, -1.2, 0.0])
    scene.place(q0, (np.zeros(3), LEVEL))
    law = ComputedTorque(chain, [1600.0] * 6, [80.0] * 6, vx300s.TORQUE_LIMITS)
    return scene, law, q0


def _hold(scene: ThrowScene, law: ComputedTorque, q0: np.ndarray, steps: int, gripper: float | None = None) -> None:
    zero = np.zeros(6)
    for _ in range(steps):
        s = scene.arm_state()
        scene.step(law.update(s.q, s.qd, q0, zero, zero), gripper)


def _in_gripper(scene: ThrowScene) -> np.ndarray:
    p, r = scene.pinch_pose()
    return r.T @ (scene.object_pose()[0] - p)


@pytest.mark.parametrize("body", [ObjectBody((0.04, 0.04, 0.04), 0.08), ObjectBody((0.03, 0.05, 0.08), 0.2)])
def test_the_jaws_hold_the_object_then_let_it_fly(body: ObjectBody) -> None:
    scene, law, q0 = _held_scene(body)
    placed = _in_gripper(scene)
    np.testing.assert_allclose(placed, 0.0, atol=1e-12)
    _hold(scene, law, q0, 100)
    settled = _in_gripper(scene)
    _hold(scene, law, q0, 400)
    held = _in_gripper(scene)
    forces = scene.pad_forces()
    # Held: both pads press, and after settling (the soft pads take a few mm) it stays put.
    assert min(forces) > 5.0, forces
    assert np.abs(settled).max() < 0.005, settled
    assert np.abs(held - settled).max() < 5e-4, (settled, held)
    assert scene.object_contacts_other_than_pads() == 0
    # Opened: once the pads leave it, the object falls freely at g.
    _hold(scene, law, q0, 30, gripper=vx300s.GRIPPER_OPEN)
    assert max(scene.pad_forces()) == 0.0
    z0, v0 = scene.object_pose()[0][2], scene.object_velocity()[0][2]
    _hold(scene, law, q0, 50, gripper=vx300s.GRIPPER_OPEN)
    z1 = scene.object_pose()[0][2]
    # Semi-implicit Euler in free fall: z_n = z_0 + v_0 n h - g h^2 n (n + 1) / 2, exactly.
    n, h = 50, scene.timestep
    assert z1 == pytest.approx(z0 + v0 * n * h - 9.81 * h * h * n * (n + 1) / 2, abs=1e-9)


def test_the_pad_forces_and_other_contacts_are_mujocos_contacts_scanned() -> None:
    """The contact sensors' pad forces and count of other contacts against a scan of
    MuJoCo's contacts (``mj_contactForce`` of each object-pad contact, in contact order)
    while the jaws hold the object and after they drop it on the floor."""
    import mujoco

    scene, law, q0 = _held_scene(ObjectBody((0.04, 0.04, 0.04), 0.08))
    m, d = scene.model, scene.data
    obj, pads = m.geom("object").id, [m.geom(g).id for g in ("left_finger_pad", "right_finger_pad")]
    wrench, seen = np.zeros(6), {"pads": 0, "others": 0}
    for k in range(700):
        _hold(scene, law, q0, 1, gripper=vx300s.GRIPPER_OPEN if k >= 300 else None)
        expected, others = [0.0, 0.0], 0
        for i in range(d.ncon):
            g1, g2 = int(d.contact[i].geom1), int(d.contact[i].geom2)
            if obj not in (g1, g2):
                continue
            other = g2 if g1 == obj else g1
            if other not in pads:
                others += 1
                continue
            mujoco.mj_contactForce(m, d, i, wrench)
            expected[pads.index(other)] += abs(float(wrench[0]))
        left, right, counted = scene.object_contacts()
        assert (left, right) == pytest.approx(tuple(expected), rel=1e-12, abs=1e-12)
        assert counted == others
        seen["pads"] += int(min(expected) > 1.0)
        seen["others"] += int(others > 0)
    assert seen["pads"] > 100 and seen["others"] > 10  # held, then on the floor


def test_objects_that_do_not_fit_the_jaws_are_refused() -> None:
    with pytest.raises(ValueError, match="does not fit the jaws"):
        ThrowScene(ObjectBody((0.04, 0.09, 0.04), 0.1))
    with pytest.raises(ValueError, match="mass must be > 0"):
        ObjectBody((0.04, 0.04, 0.04), -0.1)


def _angle(q: np.ndarray) -> float:
    return 2.0 * math.acos(min(1.0, abs(float(q[0]))))


def test_camera_noise_at_rest_matches_its_config() -> None:
    camera = SpatialPoseEstimator(
        position_noise=0.001,
        rotation_noise=math.radians(0.5),
        exposure=0.01,
        max_blur=0.002,
        rng=np.random.default_rng(3),
    )
    p = np.array([0.4, 0.0, 0.1])
    frames = [camera.estimate(np.concatenate((p, LEVEL)), np.zeros(6)) for _ in range(4000)]
    assert all(f is not None for f in frames)
    positions = np.array([f[:3] for f in frames if f is not None])
    angles = np.array([_angle(f[3:]) for f in frames if f is not None])
    np.testing.assert_allclose(positions.std(axis=0), 0.001, rtol=0.06)
    np.testing.assert_allclose(positions.mean(axis=0), p, atol=1e-4)
    # Three Gaussian components of 0.5 deg: the angle is Maxwell distributed, RMS sqrt(3) sigma.
    assert math.sqrt(float((angles**2).mean())) == pytest.approx(math.sqrt(3) * math.radians(0.5), rel=0.06)


def test_motion_blur_loses_fast_objects_and_widens_the_noise() -> None:
    def spread(speed: float) -> tuple[int, float]:
        camera = SpatialPoseEstimator(
            position_noise=0.001, rotation_noise=0.0, exposure=0.01, max_blur=0.002, rng=np.random.default_rng(4)
        )
        v = np.array([0.0, 0.0, speed])
        frames = [
            camera.estimate(np.concatenate((np.zeros(3), LEVEL)), np.concatenate((v, np.zeros(3)))) for _ in range(2000)
        ]
        kept = np.array([f[:3] for f in frames if f is not None])
        return len(kept), float(kept.std()) if len(kept) else math.nan

    assert spread(0.5)[0] == 0  # 5 mm of smear: no estimate, as during the flight
    n, sigma = spread(0.15)  # 1.5 mm of smear near the apex
    assert n == 2000 and sigma == pytest.approx(0.001 + 0.5 * 0.0015, rel=0.06)


def test_camera_frames_are_repeatable_and_refuse_bad_settings() -> None:
    def frames(seed: int) -> np.ndarray:
        camera = SpatialPoseEstimator(
            position_noise=0.001, rotation_noise=0.01, exposure=0.01, max_blur=0.002, rng=np.random.default_rng(seed)
        )
        fs = [camera.estimate(np.concatenate((np.zeros(3), LEVEL)), None) for _ in range(10)]
        return np.array([f for f in fs if f is not None])

    np.testing.assert_array_equal(frames(7), frames(7))
    assert not np.array_equal(frames(7), frames(8))
    with pytest.raises(ValueError, match="position_noise must be finite and >= 0"):
        SpatialPoseEstimator(position_noise=-1.0, rotation_noise=0.0, exposure=0.01, max_blur=0.002)
    with pytest.raises(ValueError, match="max_blur must be finite and > 0"):
        SpatialPoseEstimator(position_noise=0.0, rotation_noise=0.0, exposure=0.01, max_blur=0.0)
