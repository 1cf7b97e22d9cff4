"""The Rust in-hand controller through its binding: eq. 13 in its references, the phase
machine, and bad input. Oracles: the numpy transcription of the paper's equations and
the paper's numbers, not the controller itself."""

from __future__ import annotations

import math

import numpy as np
import pytest

from regrasp._native import InHandController
from regrasp.experiments.inhand.config import ControllerSection
from regrasp.kinematics import PlanarFinger
from regrasp.reference import rolling_contact as ref

D = 0.0502
_FINGER = {"l1": 0.0635, "l2": 0.0365, "tip_radius": 0.0085, "base_offset": 0.045, "side": "left"}
CUBE = (0.104, 0.0)
MS = 1_000_000


def grasp_joints(cog=CUBE, grasp_x=0.086, size=D) -> np.ndarray:
    q = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        tip = (grasp_x, cog[1] + sign * (size / 2 + 0.0085))
        q.extend(PlanarFinger.paper(side).tip_center_ik(tip))
    return np.array(q)


def test_defaults_are_the_papers_and_agree_with_the_experiment_config() -> None:
    d = InHandController.paper(D)
    assert math.degrees(d["release_theta_f"]) == pytest.approx(65.0)
    assert math.degrees(d["catch_theta_obj"]) == pytest.approx(70.0)
    assert np.degrees(d["release_left"]) == pytest.approx((-85.0, -85.0))
    native = ControllerSection().native_kwargs()
    servo = native.pop("servo")
    assert isinstance(servo, dict)
    # Refitted for the realistic loop's 2 ms delay (declared in the in-hand experiment's
    # calibration); the Rust defaults keep the ideal loop's values.
    refitted = {
        "kp": (8.0, 3.0),
        "kd": (0.08, 0.05),
        "velocity_filter_hz": (300.0, 1000.0),
        "catch_lead_time": (0.01, 0.005),
        "squeeze": (0.004, 0.008),
    }
    for name, value in servo.items():
        if name in refitted:
            assert (d["servo"][name], value) == pytest.approx(refitted[name]), name
            continue
        assert d["servo"][name] == pytest.approx(value), name
    for name, value in native.items():
        if name in refitted:
            assert (d[name], value) == pytest.approx(refitted[name]), name
            continue
        if name == "catch_trigger":
            # The experiment times the catch from vision; the Rust default is the paper's rule.
            assert (d[name], value) == ("angle", "predicted")
            continue
        if name == "extrapolate_vision":
            # Likewise: the paper uses its frames as they come.
            assert (d[name], value) == (False, True)
            continue
        assert d[name] == pytest.approx(value), name


def test_grasp_then_rotate_with_eq13_from_vision_and_encoders() -> None:
    c = InHandController({"object_size": D})
    q = grasp_joints()
    c.reset(0, q)
    assert c.phase == "grasping"
    camera = (0, CUBE[0], CUBE[1], 0.0)
    t = 0
    for _ in range(22):  # 20 ms of grasping, then into rotating
        c.update(t, q, camera)
        t += MS
    assert c.phase == "rotating"
    before = c.reference.copy()
    c.update(t, q, camera)
    rate = (c.reference - before) / 1e-3
    # Eq. 13 for each finger, from the numpy transcription of the paper.
    omega = InHandController.paper(D)["omega"]
    for n, sl in ((0, slice(0, 2)), (1, slice(2, 4))):
        expected = ref.rolling_ik(
            0.0635, 0.0365, 0.0085, 0.045, n, *q[sl], 0.0, np.array(CUBE), np.array([0, 0, omega])
        )
        np.testing.assert_allclose(rate[sl], expected[:2], rtol=1e-6)


def test_release_when_theta_f_passes_65_deg_and_catch_at_70_deg_with_the_paper_rule() -> None:
    c = InHandController({"object_size": D, "catch_trigger": "angle"})
    q = grasp_joints()
    c.reset(0, q)
    t = 0
    for _ in range(22):
        c.update(t, q, (t, *CUBE, 0.0))
        t += MS
    assert c.phase == "rotating"
    # Make the right finger's theta_F exceed 65 deg: theta_F = t1 + t2 + theta_obj + 90 deg.
    right = PlanarFinger.paper("right")
    theta_obj = math.radians(66.0) - q[2] - q[3] - math.pi / 2
    assert math.degrees(right.theta_f(q[2], q[3], theta_obj)) == pytest.approx(66.0)
    c.update(t, q, (t, *CUBE, theta_obj))
    assert c.phase == "releasing"
    # The camera knows the angle modulo 90 deg, in (-45, 45]: 69 deg arrives as -21 deg.
    for angle in (40.0, 55.0, 69.0):
        t += MS
        wrapped = math.radians(angle - 90.0 * round(angle / 90.0))
        c.update(t, q, (t, *CUBE, wrapped))
        assert math.degrees(c.theta_obj) == pytest.approx(angle)
        assert c.phase == "releasing"
    t += MS
    c.update(t, q, (t, *CUBE, math.radians(71.0 - 90.0)))
    assert math.degrees(c.theta_obj) == pytest.approx(71.0)
    assert c.phase == "catching"


def test_singular_configuration_holds_the_finger_instead_of_a_wild_command() -> None:
    # The joints jump to the singular configuration in one tick: above max_joint_rate the
    # controller would hold them on their prediction, so the bound is lifted here.
    c = InHandController({"object_size": D, "max_joint_rate": 1e6})
    left = PlanarFinger.paper("left")
    q = grasp_joints()
    c.reset(0, q)
    t = 0
    for _ in range(22):
        c.update(t, q, (t, *CUBE, 0.0))
        t += MS
    # Put the left finger exactly on its singular theta2 for theta_F = -80 deg, at an
    # object angle (12 deg) below the release (right theta_F 55 deg < 65 deg).
    tf = math.radians(-80.0)
    q_sing = q.copy()
    q_sing[0] = math.radians(10.0)
    q_sing[1] = left.singular_theta2(tf)
    theta_obj = tf - q_sing[0] - q_sing[1] + math.pi / 2
    assert abs(math.degrees(theta_obj)) < 45.0
    assert math.degrees(PlanarFinger.paper("right").theta_f(q[2], q[3], theta_obj)) < 65.0
    assert abs(left.rolling_det(q_sing[0], q_sing[1], theta_obj)) < 1e-12
    for angle in np.linspace(0.0, theta_obj, 5)[1:-1]:  # turn the camera's view gradually
        c.update(t, q, (t, *CUBE, float(angle)))
        t += MS
    before = c.reference.copy()
    torque = c.update(t, q_sing, (t, *CUBE, theta_obj))
    assert np.all(np.isfinite(torque)) and np.all(np.abs(torque) <= 2.0)
    assert c.reference[:2] == pytest.approx(before[:2])
    assert c.diagnostics()["singular_ticks"] >= 1


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(servo={"kp": -1.0}), "kp must be finite and > 0, got -1"),
        (dict(omega=float("nan")), "omega must be finite"),
        (dict(squeeze=0.5), "squeeze must be within [0, 0.01] m, got 0.5"),
        (dict(catch_trigger="later"), "catch_trigger: unknown variant `later`, expected `angle` or `predicted`"),
        (dict(omegaa=1.0), "unknown field `omegaa`"),
        (dict(servo={"kp": 1.0, "gain": 2.0}), "config field servo.gain: unknown field `gain`"),
        (dict(omega="fast"), "config field omega: "),
        (dict(release_left=[1.0]), "config field release_left: expected sequence of length 2, got 1"),
        (dict(left={"l1": 0.06}), "config field left: missing field `l2`"),
        (dict(left={**_FINGER, "l1": -0.06}), "config field left: l1 must be > 0, got -0.06"),
    ],
)
def test_bad_config_names_the_field(kwargs, message) -> None:
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        InHandController({"object_size": D, **kwargs})


def test_object_size_has_no_default_and_the_config_round_trips() -> None:
    with pytest.raises(ValueError, match="object_size must be finite and > 0, got NaN"):
        InHandController({})
    config = InHandController.paper(D)
    config["omega"] = 12.0
    c = InHandController(config)
    assert c.config() == config
    assert c.config()["left"] == {**_FINGER, "side": "left", "singular_tolerance": 1e-4}


def test_bad_measurements_fault_safely() -> None:
    c = InHandController({"object_size": D})
    q = grasp_joints()
    c.reset(0, q)
    c.update(0, q, None)
    bad = q.copy()
    bad[2] = float("nan")
    with pytest.raises(ValueError, match="measurement right.theta1 must be finite, got NaN"):
        c.update(MS, bad, None)
    assert c.phase == "fault"
    with pytest.raises(ValueError, match="update time must increase"):
        c.update(MS, q, None)
    with pytest.raises(ValueError, match=r"joints must have shape \(4,\), got \(3,\)"):
        c.update(3 * MS, q[:3], None)
    # Faulted, it holds on the encoders alone: a bad camera frame no longer stops the hold.
    torque = c.update(4 * MS, q, (0, 0.1, 0.0, float("inf")))
    assert c.phase == "fault" and np.isfinite(torque).all()
    fresh = InHandController({"object_size": D})
    fresh.reset(0, q)
    with pytest.raises(ValueError, match="camera.theta must be finite"):
        fresh.update(MS, q, (0, 0.1, 0.0, float("inf")))
    assert fresh.phase == "fault"
