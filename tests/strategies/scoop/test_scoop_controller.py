"""The native scoop controller and plan from Python: shapes, phases and errors that name
the argument."""

from __future__ import annotations

import math

import numpy as np
import pytest

from regrasp import _native


def test_a_tick_returns_torques_arm_reference_and_phase() -> None:
    plan = _native.ScoopPlan()
    ctl = _native.ScoopController(plan)
    q = plan.approach()
    torque, z, v, phase = ctl.update(0, q)
    assert torque.shape == (4,) and torque.dtype == np.float64
    assert (z, v, phase) == (0.0, -0.38, "approach")
    # A deflection above the threshold on two samples fires the reflex.
    hit = q + np.array([0.0, 0.05, 0.0, 0.0])
    ctl.update(1_000_000, hit)
    torque, _, _, phase = ctl.update(2_000_000, hit)
    assert phase == "strike" and ctl.phase == "strike"
    t, joint, signal, value, threshold = ctl.collision
    assert (t, joint, signal) == (0.002, 1, "encoder_deviation")
    assert value == pytest.approx(0.05) and threshold == 0.015
    stiffness, damping = ctl.gains()
    assert stiffness.shape == damping.shape == (4,)
    ctl.reset()
    assert ctl.phase == "approach" and ctl.collision is None


def test_plan_accessors_agree_with_the_digits() -> None:
    plan = _native.ScoopPlan({"alpha": math.radians(40.0), "d": 0.005})
    q = plan.approach()
    np.testing.assert_allclose(plan.thumb().tip(q[0], q[1]), plan.thumb_touchdown(), atol=1e-12)
    np.testing.assert_allclose(plan.finger().tip(q[2], q[3]), plan.finger_touchdown(), atol=1e-12)
    assert plan.config()["alpha"] == math.radians(40.0)
    lo, hi = plan.d_range()
    assert lo <= 0.005 <= hi


@pytest.mark.parametrize(
    ("encoders", "kind", "words"),
    [
        ([0.0, 0.0, 0.0], ValueError, "encoders must have shape (4,), got (3,)"),
        (np.zeros((2, 2)), ValueError, "encoders must have shape (4,)"),
        ("abcd", TypeError, "encoders must be a sequence of 4 floats"),
        ([0.0, math.nan, 0.0, 0.0], ValueError, "encoder position[1] must be finite, got NaN"),
    ],
)
def test_bad_encoder_readings_name_the_argument(encoders: object, kind: type, words: str) -> None:
    ctl = _native.ScoopController(_native.ScoopPlan())
    with pytest.raises(kind) as info:
        ctl.update(0, encoders)  # type: ignore[arg-type]
    assert words in str(info.value)


def test_time_must_increase() -> None:
    plan = _native.ScoopPlan()
    ctl = _native.ScoopController(plan)
    ctl.update(0, plan.approach())
    with pytest.raises(ValueError, match="time t must increase"):
        ctl.update(0, plan.approach())


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(strike_gains={"finger": 50.0, "thumb": -1.0}), "strike_gains.thumb must be >= 0, got -1"),
        (dict(approach_gains={"finger": -5.0, "thumb": 20.0}), "approach_gains.finger must be >= 0, got -5"),
        (dict(torque_limit=-1.0), "torque_limit must be > 0, got -1"),
        (dict(alpha=2.0), "alpha must be in (0, pi/2) rad, got 2"),
        (dict(finger_park=[0.1]), "config field finger_park: expected sequence of length 2, got 1"),
        (dict(alpha_deg=55.0), "config field alpha_deg: unknown field `alpha_deg`"),
        (dict(approach_gains={"finger": 20.0}), "config field approach_gains: missing field `thumb`"),
        (dict(debounce=-1), "config field debounce: "),
    ],
)
def test_bad_plans_name_the_parameter(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError) as info:
        _native.ScoopPlan(kwargs)  # type: ignore[arg-type]
    assert str(info.value).startswith(message), str(info.value)


def test_the_config_round_trips_and_defaults_are_the_plans() -> None:
    defaults = _native.ScoopPlan.defaults()
    assert _native.ScoopPlan().config() == defaults
    assert defaults["strike_gains"] == {"finger": 50.0, "thumb": 100.0}  # the paper's (50, 100)
    assert math.degrees(defaults["alpha"]) == pytest.approx(55.0)
    plan = _native.ScoopPlan({**defaults, "d": 0.01})
    assert plan.config() == {**defaults, "d": 0.01}


def test_five_bar_inverse_kinematics_from_python() -> None:
    digit = _native.FiveBarDigit((-0.015, 0.0), 0.075, 0.015)
    q = digit.tip_ik(digit.tip(2.0, 0.9), "negative")
    np.testing.assert_allclose(q, [2.0, 0.9], atol=1e-9)
    with pytest.raises(ValueError, match="out of reach"):
        digit.tip_ik((0.5, 0.0), "negative")
    with pytest.raises(ValueError, match="elbow must be"):
        digit.tip_ik((0.0, -0.1), "up")
    with pytest.raises(ValueError, match="link length must be > 0"):
        _native.FiveBarDigit((0.0, 0.0), -0.075, 0.015)
