"""The four-finger trial on the native lockstep tick (``TickKernel`` with the encoders'
and the F/T sensors' banks, ``MjStepper``, the fixture's release as a loop event)
against the Python tick it replaces: a pass-through hook forces the Python path, so both
must give the same result, series and metrics bit for bit."""

from __future__ import annotations

import pytest

from _tick_parity import PassThrough, assert_same
from regrasp.experiments.fourfinger.config import FourFingerConfig, FourFingerTrial
from regrasp.experiments.fourfinger.trial import run_trial


def _short(**plant: float) -> FourFingerConfig:
    """The experiment's config with a short shift and lift (a quick trial), the F/T
    sensors' noise and latency as configured, the plant moved by ``plant``."""
    return FourFingerConfig.model_validate(
        {
            "regrasp": {"t0": 1.0, "tf": 1.4},
            "vibration_window": 0.5,
            "lift": {"start": 0.6, "duration": 0.5, "hold": 0.2},
            "plant": plant,
        }
    )


CASES = {
    "smooth, randomised": lambda: FourFingerTrial.of(_short(), "smooth", randomise=True),
    "instantaneous": lambda: FourFingerTrial.of(_short(), "instantaneous"),
    "lift, weaker motors": lambda: FourFingerTrial.of(_short(actuator_scale=0.8), "hold"),
}


@pytest.mark.parametrize("case", CASES)
def test_a_four_finger_trial_is_the_same_on_the_native_tick(case: str) -> None:
    params = CASES[case]()
    hook = PassThrough()
    python = run_trial(params, seed=11, hook=hook)
    native = run_trial(params, seed=11)
    assert hook.ticks == len(native.series["t"]) == round(params.duration / 2e-3) > 400
    assert_same(python, native)
