"""The judge of the throw-and-catch paper's throw and catch, on the ground truth of a real caught throw
and on copies of it doctored after the release: a drift in x, a short throw, a rotation
about y (Fig. 4's classes), an object dropped after a good flight, a catch with the wrong
grasp, and a throw that never launched the object; and the instants it finds in the
ground truth against the recorded trajectory."""

from __future__ import annotations

import math

import numpy as np
import pytest

from _throwcatch import converged_residual, trial
from regrasp.experiments.throwcatch.judge import GRAVITY, Flight, judge, quat_to_matrix
from regrasp.experiments.throwcatch.trial import run_trial


@pytest.fixture(scope="module")
def caught():
    t = trial(0, converged_residual(0))
    result = run_trial(t, 5)
    assert result.success, result.metrics
    return t, dict(result.series), Flight.of(result.series, t.throw.throw_duration), result


def _after(s: dict[str, np.ndarray], t_s: float) -> np.ndarray:
    return s["t"] >= t_s - 1e-12


def test_the_real_catch_passes_and_its_numbers_are_the_trials(caught) -> None:
    t, s, instants, result = caught
    v = judge(s, t)
    assert v.success and v.failure is None and v["held"]
    for k, value in v.metrics().items():
        assert result.metrics[k] == value or (
            isinstance(value, float) and math.isnan(value) and math.isnan(result.metrics[k])
        )  # type: ignore[arg-type]
    assert (
        abs(v["grasp_err_x"]) < t.judge.position_tolerance
        and abs(v["grasp_err_pitch_deg"]) < t.judge.angle_tolerance_deg
    )


def _doctored(caught, change) -> object:
    t, s, instants, _ = caught
    s = {k: v.copy() for k, v in s.items()}
    change(s, instants)
    return judge(s, t)


def test_a_drift_in_x_is_drift_x(caught) -> None:
    def drift(s, i):
        s["object_x"][i.release :] += 0.006

    v = _doctored(caught, drift)
    assert not v.success and v.failure == "drift_x"
    assert v["flight_err_x"] == pytest.approx(judge(caught[1], caught[0])["flight_err_x"] + 0.006, abs=1e-9)


def test_a_short_throw_is_short_z(caught) -> None:
    def short(s, i):
        s["object_z"][i.release :] -= 0.010

    v = _doctored(caught, short)
    assert v.failure == "short_z" and v["flight_err_z"] < -0.004


def test_a_turned_object_is_rotation(caught) -> None:
    half = math.radians(4.0) / 2
    turn = np.array(
        [[math.cos(2 * half), 0, math.sin(2 * half)], [0, 1, 0], [-math.sin(2 * half), 0, math.cos(2 * half)]]
    )

    def rotate(s, i):
        for k in range(i.release, len(s["t"])):
            r = turn @ quat_to_matrix(np.array([s[f"object_{a}"][k] for a in ("qw", "qx", "qy", "qz")]))
            w = math.sqrt(max(1e-300, 1 + np.trace(r))) / 2
            q = np.array(
                [w, (r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w)]
            )
            for a, value in zip(("qw", "qx", "qy", "qz"), q):
                s[f"object_{a}"][k] = value

    v = _doctored(caught, rotate)
    assert v.failure == "rotation" and abs(v["flight_err_pitch_deg"]) > 3.0


def test_a_good_flight_then_a_drop_is_dropped(caught) -> None:
    def drop(s, i):
        s["force_left"][-1] = 0.0

    v = _doctored(caught, drop)
    assert not v["held"] and v.failure == "dropped"


def test_held_with_the_wrong_grasp_is_grasp(caught) -> None:
    def slip(s, i):
        late = _after(s, i.apex_s + 0.1)
        s["object_z"][late] += 0.006 * np.sign(judge(caught[1], caught[0])["grasp_err_z"])

    v = _doctored(caught, slip)
    assert v["held"] and v.failure == "grasp" and abs(v["grasp_err_z"]) > 0.004


def test_no_launch_is_plan(caught) -> None:
    """An object that never flew free of the pads (they press on it throughout) was
    never thrown, whatever the controller did."""
    t, s, _, _ = caught
    s = {**s, "force_left": np.full_like(s["t"], 5.0), "force_right": np.full_like(s["t"], 5.0)}
    v = judge(s, t)
    assert not v.success and v.failure == "plan" and math.isnan(v["release_s"])


def test_the_instants_are_the_ground_truths(caught) -> None:
    """The release is the first tick the object touches nothing; the apex is where the
    free flight's recorded vertical velocity crosses zero (a least-squares line through
    every free tick's v_z, extrapolated when the jaws catch it before its apex)."""
    t, s, flight, result = caught
    touching = (s["force_left"] > 0) | (s["force_right"] > 0) | (s["other_contacts"] > 0)
    assert touching[flight.release - 1] and not touching[flight.release : flight.last_free + 1].any()
    assert touching[flight.last_free + 1]  # caught: the pads touch it again
    free = slice(flight.release, flight.last_free + 1)
    slope, intercept = np.polyfit(s["t"][free], s["object_vz"][free], 1)
    assert slope == pytest.approx(-GRAVITY, rel=1e-3)  # a free fall
    assert flight.apex_s == pytest.approx(-intercept / slope, abs=1e-4)
    assert result.metrics["apex_s"] == flight.apex_s and result.metrics["release_s"] == s["t"][flight.release]
    # The grasp before the throw is read the config's throw duration before the release.
    time = s["t"]
    assert time[flight.start] <= time[flight.release] - t.throw.throw_duration + 1e-9 < time[flight.start + 1]
