"""Judges read ground truth only: each experiment's verdict is unchanged when what the
controller recorded (its phase, beliefs, commands, collision flag, plan, the camera's
estimates) is replaced with garbage."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import pytest

from regrasp import _native
from regrasp.core.verdict import Verdict
from regrasp.experiments import registry
from regrasp.experiments.inhand import campaign as inhand_campaign
from regrasp.experiments.inhand.config import IDEAL_LOOP
from regrasp.experiments.inhand.judge import judge as inhand_judge
from regrasp.experiments.inhand.trial import run_trial as inhand_trial
from regrasp.experiments.lockstep import python_tick
from regrasp.experiments.throwcatch.judge import judge as throwcatch_judge
from regrasp.experiments.throwcatch.trial import run_trial as throwcatch_trial
from regrasp.experiments.throwcatch.vision import ZERO


def _same(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    def eq(x: Any, y: Any) -> bool:
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            return True
        return bool(x == y)

    return a.keys() == b.keys() and all(eq(a[k], b[k]) for k in a)


def _garbage(series: dict[str, np.ndarray], names: list[str], seed: int) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    out = dict(series)
    for name in names:
        out[name] = rng.uniform(-1e3, 1e3, size=series[name].shape)
    return out


def _assert_verdicts_equal(a: Verdict, b: Verdict) -> None:
    assert (a.success, a.failure) == (b.success, b.failure)
    assert _same(a.measured, b.measured)


# ----- in-hand ----------------------------------------------------------------------------
INHAND_CONTROLLER_COLUMNS = [
    "phase",
    "belief_theta",
    "camera_x",
    "camera_y",
    "camera_theta",
    "tau_left1",
    "tau_left2",
    "tau_right1",
    "tau_right2",
]


@pytest.mark.parametrize(
    ("controller", "expected"),
    [
        ({}, None),  # the default: a success
        ({"catch_trigger": "angle", "catch_theta_obj_deg": 88.0}, "catching"),  # caught past 90 + 10 deg
        ({"omega": 3.0}, "releasing"),  # too slow a spin-up: it never turns on to 70 deg
    ],
)
def test_inhand_verdict_ignores_what_the_controller_recorded(controller: dict[str, Any], expected: str | None) -> None:
    # The ideal loop, whose trials fail in these known ways (the realistic loop's catch
    # tolerates the late angle trigger).
    ideal: dict[str, Any] = dict(IDEAL_LOOP)
    overrides = {**ideal, "repetitions": 1, "controller": {**ideal["controller"], **controller}}
    config, _ = registry.get("inhand").load_config(None, overrides)
    spec = inhand_campaign.paper_specs(config)[0]
    result = inhand_trial(spec.params, spec.seed)
    assert result.failure == expected
    truth = inhand_judge(result.series, spec.params)
    for seed in range(3):
        doctored = _garbage(result.series, INHAND_CONTROLLER_COLUMNS, seed)
        _assert_verdicts_equal(inhand_judge(doctored, spec.params), truth)
    # The controller's phase stuck at 0 (never released) and at 4 (holding) change nothing either.
    for phase in (0.0, 4.0):
        doctored = {**result.series, "phase": np.full_like(result.series["phase"], phase)}
        _assert_verdicts_equal(inhand_judge(doctored, spec.params), truth)


def test_inhand_failure_classes_follow_the_ground_truth() -> None:
    """The same trial, its cube's record doctored: held throughout (never let go) is
    ``rotating`` whatever the controller's phase says."""
    config, _ = registry.get("inhand").load_config(None, {"repetitions": 1, "controller": {"omega": 3.0}})
    spec = inhand_campaign.paper_specs(config)[0]
    series = inhand_trial(spec.params, spec.seed).series
    held = {**series, "force_left": np.full_like(series["t"], 5.0), "force_right": np.full_like(series["t"], 5.0)}
    assert inhand_judge(held, spec.params).failure == "rotating"


# ----- throw and catch ----------------------------------------------------------------------
def test_throwcatch_verdict_ignores_what_the_controller_recorded() -> None:
    """The judge finds the release, the flight and the apex in the ground truth (the
    config's throw duration says when the throw began): the controller's phase, jaw
    command, reference, torques, plan and camera frames do not enter the verdict."""
    config, _ = registry.get("throwcatch").load_config(None, {})
    trial = config.trial(config.objects[0], residual=ZERO, randomize_grasp=False, model_parameters=None, model="true")
    result = throwcatch_trial(trial, 3)
    truth = throwcatch_judge(result.series, trial)
    assert (truth.success, truth.failure) == (result.success, result.failure)
    recorded = [
        "phase",
        "gripper_command",
        *(k for k in result.series if k.startswith(("plan_", "frame_", "q_ref_", "torque_"))),
    ]
    assert {"plan_t", "frame_t", "q_ref_waist", "torque_waist"} <= set(recorded)
    for seed in range(3):
        doctored = _garbage(result.series, recorded, seed)
        _assert_verdicts_equal(throwcatch_judge(doctored, trial), truth)
    # The controller's phase stuck at observing (0) or holding (4) changes nothing either.
    for phase in (0.0, 4.0):
        doctored = {**result.series, "phase": np.full_like(result.series["phase"], phase)}
        _assert_verdicts_equal(throwcatch_judge(doctored, trial), truth)


# ----- scoop ------------------------------------------------------------------------------
_REAL_SCOOP_CONTROLLER = _native.ScoopController


class _LyingController:
    """The scoop controller with its collision flag replaced by garbage: it commands the
    same, but reports a collision it never saw (or none)."""

    def __init__(self, plan: Any, collision: tuple[float, int] | None) -> None:
        self._inner = _REAL_SCOOP_CONTROLLER(plan)
        self._collision = collision

    def update(self, t_ns: int, reading: Any) -> Any:
        return self._inner.update(t_ns, reading)

    @property
    def collision(self) -> tuple[float, int] | None:
        return self._collision


@pytest.mark.parametrize("lie", [None, (-7.0, 99)])
def test_scoop_verdict_ignores_the_controllers_collision_flag(monkeypatch: pytest.MonkeyPatch, lie: Any) -> None:
    from regrasp.experiments.scoop import trial as scoop_trial
    from regrasp.experiments.scoop.config import ScoopTrial

    config = ScoopTrial(alpha_deg=40.0, d=0.005)
    truth = scoop_trial.run_trial(config, 1)
    monkeypatch.setattr(scoop_trial._native, "ScoopController", lambda plan: _LyingController(plan, lie))
    # A Python stand-in for the controller: the Python tick (the native one ticks the Rust type).
    with python_tick():
        lied = scoop_trial.run_trial(config, 1)
    assert (lied.success, lied.failure) == (truth.success, truth.failure)
    judged = [k for k in truth.metrics if k not in ("collision_time", "collision_joint")]
    assert _same({k: lied.metrics[k] for k in judged}, {k: truth.metrics[k] for k in judged})
