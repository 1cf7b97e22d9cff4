"""The judge on hand-made ground-truth series: it decides from the plant's state alone."""

from __future__ import annotations

import numpy as np
import pytest

from regrasp.experiments.inhand.config import PAPER_OBJECTS, PAPER_SETTINGS, InHandTrial
from regrasp.experiments.inhand.judge import judge

TRIAL = InHandTrial(object=PAPER_OBJECTS[0], setting=PAPER_SETTINGS[0])
T = np.arange(-0.02, 0.4, 0.001)


def series(
    final_angle_deg: float = 90.0, caught_at: float = 0.12, force: float = 3.0, released_at: float = 0.02
) -> dict[str, np.ndarray]:
    """The cube turning linearly to ``final_angle_deg`` at ``caught_at``; the fingers
    press it (``force`` each) until ``released_at`` and from ``caught_at`` on. The
    controller's phase is recorded as a lie (always 0): the judge must not read it."""
    theta = np.radians(np.clip(T / caught_at, 0, 1) * final_angle_deg)
    omega = np.gradient(theta, T)
    held = (released_at > T) | (caught_at <= T)
    return {
        "t": T,
        "x": np.full_like(T, 0.104),
        "y": np.zeros_like(T),
        "z": np.full_like(T, 0.0251),
        "theta": theta,
        "omega": omega,
        "speed": np.zeros_like(T),
        "force_left": np.where(held, force, 0.0),
        "force_right": np.where(held, force, 0.0),
        "phase": np.zeros_like(T),
    }


def test_a_clean_catch_succeeds_with_its_completion_time() -> None:
    v = judge(series(), TRIAL)
    assert v.success and v.failure is None
    assert v["completion_s"] == pytest.approx(0.12, abs=1e-9)
    assert v["final_angle_deg"] == pytest.approx(90.0)


@pytest.mark.parametrize("angle", [75.0, 105.0])
def test_caught_at_the_wrong_angle_is_a_catching_failure(angle: float) -> None:
    v = judge(series(final_angle_deg=angle), TRIAL)
    assert not v.success and v.failure == "catching"


def test_tolerance_is_inclusive_and_configurable() -> None:
    assert judge(series(final_angle_deg=99.0), TRIAL).success
    strict = TRIAL.model_copy(update={"judge": TRIAL.judge.model_copy(update={"angle_tolerance_deg": 5.0})})
    assert not judge(series(final_angle_deg=99.0), strict).success


def test_one_finger_off_the_cube_is_not_held() -> None:
    s = series()
    s["force_right"] = np.zeros_like(T)
    assert judge(s, TRIAL).failure == "catching"


def test_never_released_is_a_rotating_failure_and_short_spin_a_releasing_one() -> None:
    """From the fingers' forces: held throughout but not turned (never let go) is
    ``rotating``; let go, turned to 60 deg only and never caught, ``releasing``."""
    s = series(final_angle_deg=30.0, caught_at=1.0, released_at=1.0)
    assert judge(s, TRIAL).failure == "rotating"
    s = series(final_angle_deg=60.0, caught_at=0.3, released_at=0.02)
    s["force_left"][T >= 0.02] = 0.0
    s["force_right"][T >= 0.02] = 0.0
    assert judge(s, TRIAL).failure == "releasing"
    # A flicker of both contacts shorter than LET_GO_S during the rotation is no let-go.
    s = series(final_angle_deg=30.0, caught_at=1.0, released_at=1.0)
    flicker = (T >= 0.005) & (T < 0.009)
    s["force_left"][flicker] = s["force_right"][flicker] = 0.0
    assert judge(s, TRIAL).failure == "rotating"
    # Let go off the table (the cube tipped as the fingers left): rotating.
    s = series(final_angle_deg=90.0, caught_at=0.12, released_at=0.02)
    s["z"][(T >= 0.02) & (T < 0.05)] = 0.05
    s["omega"][-1] = 2.0
    assert judge(s, TRIAL).failure == "rotating"


def test_a_cube_still_spinning_at_the_end_fails() -> None:
    s = series()
    s["omega"] = np.full_like(T, 2.0)  # 115 deg/s
    assert not judge(s, TRIAL).success


def test_a_tipped_or_out_of_reach_cube_fails() -> None:
    s = series()
    s["z"] = np.full_like(T, 0.04)
    assert not judge(s, TRIAL).success
    s = series()
    s["x"] = np.full_like(T, 0.25)
    assert not judge(s, TRIAL).success
