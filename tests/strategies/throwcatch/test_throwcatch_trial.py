"""One throw and catch end to end: bit-identical on rerun, different for another seed;
the camera gives estimates only while the object is (nearly) still, at the start and
near the apex; the controller's start estimate is the camera's, not the simulator's;
a throw the arm cannot make is refused before the arm moves; and a converged throw is
caught with the desired grasp change."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from _throwcatch import converged_residual, trial
from regrasp.core.trial import TrialResult
from regrasp.experiments.throwcatch.config import ThrowSection
from regrasp.experiments.throwcatch.trial import run_trial


def _m(result: TrialResult) -> dict[str, Any]:
    """The metrics, typed as the mixed scalars they are."""
    return dict(result.metrics)


@pytest.fixture(scope="module")
def first_throw() -> TrialResult:
    return run_trial(trial(1), 3)


def test_reruns_are_bit_identical_and_seeds_differ(first_throw: TrialResult) -> None:
    again = run_trial(trial(1), 3)
    assert first_throw.series.keys() == again.series.keys()
    for k in first_throw.series:
        assert np.array_equal(first_throw.series[k], again.series[k], equal_nan=True), k
    assert first_throw.metrics == again.metrics
    other = run_trial(trial(1), 4)
    assert not np.array_equal(other.series["frame_x"], first_throw.series["frame_x"])


def test_the_camera_sees_the_object_only_while_it_is_nearly_still(first_throw: TrialResult) -> None:
    s = first_throw.series
    speed = np.linalg.norm(np.stack([s["object_vx"], s["object_vy"], s["object_vz"]]), axis=0)
    k = np.searchsorted(s["t"], s["frame_t"] - 1e-9)
    assert speed[k].max() < 0.2, speed[k].max()
    flying = (s["frame_t"] > _m(first_throw)["release_s"] + 0.03) & (s["frame_t"] < _m(first_throw)["apex_s"] - 0.03)
    assert not flying.any(), s["frame_t"][flying]
    # About 30 frames a second while at rest.
    rest = s["frame_t"] < _m(first_throw)["throw_start_s"]
    assert abs(rest.sum() - 30 * _m(first_throw)["throw_start_s"]) <= 2


def test_the_controller_plans_from_the_cameras_noisy_start(first_throw: TrialResult) -> None:
    s = first_throw.series
    k0 = np.searchsorted(s["t"], _m(first_throw)["throw_start_s"])
    truth = np.array([s[f"object_{a}"][k0] for a in "xyz"])
    planned = np.array([s[f"plan_object_{a}"][0] for a in "xyz"])
    # The planned start is the mean of three noisy frames (1 mm each): close, not equal.
    assert 1e-6 < np.abs(planned - truth).max() < 0.004, planned - truth
    noiseless = run_trial(
        trial(1, camera=trial(1).camera.model_copy(update={"position_noise": 0.0, "rotation_noise_deg": 0.0})), 3
    )
    s2 = noiseless.series
    k0 = np.searchsorted(s2["t"], _m(noiseless)["throw_start_s"])
    truth = np.array([s2[f"object_{a}"][k0] for a in "xyz"])
    planned = np.array([s2[f"plan_object_{a}"][0] for a in "xyz"])
    # Without noise it is the true pose the frames saw (the object settles a little more).
    assert np.abs(planned - truth).max() < 3e-4


def test_the_first_throw_misses_and_is_classed(first_throw: TrialResult) -> None:
    m = _m(first_throw)
    assert not first_throw.success and first_throw.failure in {"drift_x", "short_z", "over_z", "rotation"}
    assert m["fault"] == "" and m["held"] is True
    # What the camera saw and what happened agree in sign and roughly in size (throw frame).
    assert np.sign(m["vision_epitch"]) == -np.sign(m["flight_err_pitch_deg"])
    assert abs(np.degrees(m["vision_epitch"]) + m["flight_err_pitch_deg"]) < 1.5


def test_an_impossible_throw_is_refused_before_the_arm_moves() -> None:
    result = run_trial(trial(0, throw=ThrowSection(vertical_speed=3.5)), 1)
    assert not result.success and result.failure == "plan"
    assert "PlanInfeasible" in str(result.metrics["fault"]) or "N m at joint index" in str(result.metrics["fault"])
    s = result.series
    assert np.nanmax(np.abs(s["q_shoulder"] - s["q_shoulder"][0])) < 0.01


def test_a_converged_throw_is_caught_with_the_grasp_change() -> None:
    result = run_trial(trial(1, converged_residual(1)), 21)
    assert result.success, (result.failure, result.metrics)
    m = _m(result)
    assert abs(m["grasp_err_x"]) < 0.004 and abs(m["grasp_err_z"]) < 0.004 and abs(m["grasp_err_pitch_deg"]) < 2.5
