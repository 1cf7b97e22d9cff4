"""The spin's controllers against independent oracles: eq. 9's feedforward against a
finite-difference Jacobian, eq. 10's catch time on a disk turning at a known constant
rate (closed form), and one trial of each method in the plant judged from ground truth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from regrasp import _native
from regrasp.experiments.spin.trial import SpinTrial, run_trial
from regrasp.plants.spin_disk import SPIN_HAND, SpinDiskPlant
from regrasp.plants.two_finger_hand import HandParameters


def _numerical_jacobian(hand: _native.SpinHand, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    j = np.zeros((4, 4))
    for k in range(4):
        dq = np.zeros(4)
        dq[k] = h
        j[:, k] = ((hand.tip_centers(q + dq) - hand.tip_centers(q - dq)) / (2 * h)).reshape(4)
    return j


def test_the_plants_fingers_are_the_in_hand_finger_scaled_by_3_and_the_controllers_kinematics() -> None:
    in_hand = HandParameters()
    for field in ("l1", "l2", "tip_radius"):
        assert getattr(SPIN_HAND, field) == pytest.approx(3 * getattr(in_hand, field), rel=1e-12)
    # MuJoCo's tip geoms against the Rust kinematics the controller plans with.
    hand, plant = _native.SpinHand(), SpinDiskPlant()
    rng = np.random.default_rng(1)
    for _ in range(10):
        q = rng.uniform(-1.0, 1.0, 4)
        plant.place(q, 0.0)
        np.testing.assert_allclose(plant.tip_centers(), hand.tip_centers(q), atol=1e-9)


def test_the_tip_force_sensors_truth_is_mujocos_contact_force_on_the_disk() -> None:
    """The tips' forces from the contact sensors against ``mj_contactForce`` of every
    tip-disk contact, rotated into the world and summed per tip (on the disk), while the
    fingers press the disk; a tip off the disk reads zero."""
    import mujoco

    hand, plant = _native.SpinHand(), SpinDiskPlant()
    plant.place(hand.pose(hand.contact_radius - 0.002, 0.0), 0.0)
    m, d = plant.model, plant.data
    wrench, pressed = np.zeros(6), 0
    for k in range(200):
        plant.set_torques(np.array([0.3, 0.1, -0.3, -0.1]) if k < 150 else np.array([-0.5, 0.0, 0.5, 0.0]))
        plant.advance(k * 500_000, (k + 1) * 500_000)
        expected = np.zeros((2, 2))
        for i in range(d.ncon):
            con = d.contact[i]
            g1, g2 = int(con.geom1), int(con.geom2)
            tip = [plant.model.geom(t).id for t in ("left_tip", "right_tip")]
            other = g1 if g2 == plant.model.geom("disk").id else g2
            mujoco.mj_contactForce(m, d, i, wrench)
            world = con.frame.reshape(3, 3).T @ wrench[:3]
            expected[tip.index(other)] += (world if other == g1 else -world)[:2]
        np.testing.assert_allclose(plant.tip_forces(), expected, rtol=1e-12, atol=1e-12)
        pressed += int(np.all(np.linalg.norm(expected, axis=1) > 0.1))
    assert pressed > 50  # both tips pressed for a while
    assert np.all(plant.tip_forces() == 0.0)  # opened: off the disk


def test_eq9_feedforward_is_the_numerical_jacobian_transpose_times_the_force() -> None:
    hand = _native.SpinHand()
    centre = np.array([hand.geometry()["disk_x"], 0.0])
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = hand.pose(hand.contact_radius + rng.uniform(-0.005, 0.01), rng.uniform(-0.4, 0.4)) + rng.normal(0, 0.02, 4)
        tangential, normal = rng.uniform(-3, 3, 2), float(rng.uniform(0, 5))
        tips = hand.tip_centers(q)
        force = np.zeros(4)
        for i in range(2):
            u = (tips[i] - centre) / np.linalg.norm(tips[i] - centre)
            clockwise = np.array([u[1], -u[0]])  # u turned by -90 deg
            force[2 * i : 2 * i + 2] = tangential[i] * clockwise - normal * u
        expected = _numerical_jacobian(hand, q).T @ force
        np.testing.assert_allclose(hand.feedforward(q, tangential, normal), expected, atol=1e-7)
        np.testing.assert_allclose(hand.jacobian(q), _numerical_jacobian(hand, q), atol=1e-7)


def _controller(timing: str, target_deg: float, closing_time: float) -> _native.SpinController:
    config = dict(_native.SpinController.defaults())
    config.update(target=math.radians(target_deg), closing_time=closing_time, camera_period=0.08, timing=timing)
    return _native.SpinController(config)


def _catch_time(controller: _native.SpinController, omega: float, start: float, phi0: float) -> float | None:
    """Drives the controller with the fingers open and a disk seen at 12.5 Hz turning at
    `omega` from `start` (s), its first frame at angle `phi0`, no latency, no noise."""
    q = controller.poses()[0]
    frame = None
    for k in range(6000):
        t_ns = k * 1_000_000
        if t_ns % 80_000_000 == 0:
            angle = phi0 + omega * max(0.0, t_ns * 1e-9 - start)
            frame = (t_ns, math.remainder(angle, 2 * math.pi))
        controller.update(t_ns, q, frame)
        if controller.catch_time is not None:
            return controller.catch_time
    return None


@pytest.mark.parametrize("target_deg", [90.0, 120.0, 180.0, 300.0])
def test_eq10_extrapolated_catch_at_a_known_constant_rate(target_deg: float) -> None:
    omega, t_a, start, phi0 = 2.5, 0.05, 0.3, 2.9  # phi0 near pi: the frames wrap
    fired = _catch_time(_controller("extrapolated", target_deg, t_a), omega, start, phi0)
    # Closed form: the disk reaches phi_d - omega T_a at start + phi_d / omega - T_a; the
    # first 1 kHz tick at or after it fires.
    expected = start + math.radians(target_deg) / omega - t_a
    assert fired is not None
    assert expected - 1e-9 <= fired < expected + 1e-3 + 1e-9


@pytest.mark.parametrize("target_deg", [90.0, 180.0])
def test_eq10_frame_rule_fires_at_the_first_frame_past_the_threshold(target_deg: float) -> None:
    omega, t_a, t_v, start = 2.5, 0.05, 0.08, 0.3
    fired = _catch_time(_controller("frame", target_deg, t_a), omega, start, 0.0)
    # Closed form: the first frame (every 80 ms) with omega (t - start) >= phi_d - omega (T_v + T_a).
    threshold = start + math.radians(target_deg) / omega - t_v - t_a
    expected = math.ceil(round(threshold / t_v, 9)) * t_v
    assert fired == pytest.approx(expected, abs=1e-9)


def _params(method: str, target: float, controller: dict[str, object], max_duration: float) -> SpinTrial:
    return SpinTrial(
        method=method,
        target_deg=target,
        controller=controller,
        fps=12.5,
        latency=0.02,
        camera_noise_deg=0.2,
        encoder_noise_counts=0.5,
        friction=(0.9, 1.2),
        bearing_damping=(0.003, 0.006),
        initial_angle_deg=(-180.0, 180.0),
        max_duration=max_duration,
        hold_time=1.0,
        tolerance_deg=5.0,
        record=True,
    )


def test_one_gait_to_90_deg_turns_at_most_25_deg_a_step_and_holds_the_disk() -> None:
    from regrasp.experiments.spin.config import SpinConfig

    controller = SpinConfig().gaiting_controller(90.0)
    result = run_trial(_params("gaiting", 90.0, controller, 60.0), seed=5)
    assert result.success and result.metrics["held"]
    assert abs(float(result.metrics["error_deg"])) < 1.0
    s = result.series
    turning = s["phase"] == _native.GaitingController.PHASES.index("turn")
    starts = np.flatnonzero(np.diff(turning.astype(int)) == 1) + 1
    ends = np.flatnonzero(np.diff(turning.astype(int)) == -1) + 1
    turns = s["disk_deg"][ends] - s["disk_deg"][starts[: len(ends)]]
    assert len(turns) >= 4 and np.all(np.abs(turns) <= 25.0 + 1.5), turns
