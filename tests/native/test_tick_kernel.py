"""The native lockstep tick (``TickKernel`` + ``MjStepper``, :meth:`Lockstep.run_kernel`;
the scoop's plant stays its Python advance) against the Python tick it replaces: a trial
with a pass-through hook runs the Python path (the hook only forces it), so both must
give the same result, series and metrics bit for bit, recorded trials included."""

from __future__ import annotations

import numpy as np
import pytest

from _throwcatch import trial as throw_trial
from _tick_parity import PassThrough, assert_same
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.inhand.trial import run_trial as run_inhand
from regrasp.experiments.scoop.trial import run_trial as run_scoop
from regrasp.experiments.spin.config import SpinTrial
from regrasp.experiments.spin.trial import run_trial as run_spin
from regrasp.experiments.throwcatch.trial import run_trial as run_throw


def _spin_trials() -> list[SpinTrial]:
    """The experiment's own sample trials (both methods), recorded, cut to 3 s."""
    from regrasp.experiments import registry

    experiment = registry.get("spin")
    specs = experiment.sample_specs(experiment.config_model(), 4)
    return [s.params.model_copy(update={"record": True, "max_duration": 3.0}) for s in specs]


@pytest.mark.parametrize("index", range(4))
def test_a_spin_trial_is_the_same_on_the_native_tick(index: int) -> None:
    params = _spin_trials()[index]
    hook = PassThrough()
    python = run_spin(params, seed=7, hook=hook)
    native = run_spin(params, seed=7)
    assert hook.ticks == len(native.series["t"]) > 100
    assert_same(python, native)
    assert np.isfinite(native.series["f_left"]).all()


def test_a_throw_is_the_same_on_the_native_tick() -> None:
    params = throw_trial()
    hook = PassThrough()
    python = run_throw(params, seed=3, hook=hook)
    native = run_throw(params, seed=3)
    assert hook.ticks == len(native.series["t"]) > 100
    assert_same(python, native)


def _inhand_trials(rule: str) -> list[InHandTrial]:
    """The experiment's own sample trials (its settings and objects) under catch rule ``rule``."""
    from regrasp.experiments import registry

    experiment = registry.get("inhand")
    specs = experiment.sample_specs(experiment.config_model(), 3)
    return [s.params.model_copy(update={"catch_rule": rule}) for s in specs]


@pytest.mark.parametrize("rule", ["vision_timed", "paper", "estimator"])
@pytest.mark.parametrize("index", range(3))
def test_an_inhand_trial_is_the_same_on_the_native_tick(rule: str, index: int) -> None:
    """Every catch rule (the camera's belief, the paper's, the state estimator's replay
    of late frames): the native tick's series (the fingers' forces from their contact
    sensors included) and metrics are the Python tick's."""
    params = _inhand_trials(rule)[index]
    hook = PassThrough()
    python = run_inhand(params, seed=11 + index, hook=hook)
    native = run_inhand(params, seed=11 + index)
    assert hook.ticks == len(native.series["t"]) > 100
    assert_same(python, native)
    assert np.nanmax(native.series["force_left"]) > 0 and np.isfinite(native.series["camera_theta"]).any()


@pytest.mark.parametrize("index", range(3))
def test_a_scoop_is_the_same_on_the_native_tick(index: int) -> None:
    """The experiment's sample scoops (a success and failures among them): the native
    tick's series and metrics (the judge's, which watches the plant between the ticks and
    each tick) are the Python tick's."""
    from regrasp.experiments import registry

    experiment = registry.get("scoop")
    params = experiment.sample_specs(experiment.config_model(), 3)[index].params
    hook = PassThrough()
    python = run_scoop(params, seed=7 + index, hook=hook)
    native = run_scoop(params, seed=7 + index)
    assert hook.ticks == len(native.series["t"]) > 100
    assert_same(python, native)
