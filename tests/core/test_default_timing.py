"""Every experiment's control task runs with a timing by default: a budget of one control
period, the overrun policy ``fault`` with libfranka's rule (20 overruns in a row make a
safe stop) and its controller's compute time per tick (its ``control_timing``).

Each trial is run twice with a recording driver (its Python tick or its native one): with its default config (stopped as its
loop starts: the driver's timing is the experiment's, on), and with a compute time of
twice the period (every tick overruns: the loop holds 19 commands and stops at the 20th).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pytest

from regrasp.core.control_timing import ControlTiming
from regrasp.experiments import registry
from regrasp.experiments.lockstep import Lockstep, LockstepRun


class _Started(Exception):
    """Raised by the recording driver to end a trial as its loop starts."""


def _recording(monkeypatch: pytest.MonkeyPatch, module: Any, *, stop_at_start: bool) -> list[tuple[Lockstep, Any]]:
    """Replaces ``module``'s Lockstep with one that records each driver and its run."""
    seen: list[tuple[Lockstep, Any]] = []

    class Recording(Lockstep):
        def run(self, control: Callable[[int, int], bool], duration_ns: int) -> LockstepRun:
            if stop_at_start:
                seen.append((self, None))
                raise _Started
            result = super().run(control, duration_ns)
            seen.append((self, result))
            return result

        def run_kernel(self, kernel: Any, stepper: Any, duration_ns: int) -> LockstepRun:
            # The native tick (spin, throw-catch): the same timing, the same record.
            if stop_at_start:
                seen.append((self, None))
                raise _Started
            result = super().run_kernel(kernel, stepper, duration_ns)
            seen.append((self, result))
            return result

    monkeypatch.setattr(module, "Lockstep", Recording)
    return seen


def _inhand(timing: dict[str, Any]) -> tuple[Callable[[], object], Any, float]:
    from regrasp.experiments.inhand import campaign, sensing, trial
    from regrasp.experiments.inhand.config import TICK_COMPUTE_S

    config, _ = registry.get("inhand").load_config(None, {"repetitions": 1, **timing})
    spec = campaign.paper_specs(config)[0]
    # Both engines' trials build their driver in sensing.lockstep.
    return lambda: trial.run_trial(spec.params, spec.seed), sensing, TICK_COMPUTE_S


def _throwcatch(timing: dict[str, Any]) -> tuple[Callable[[], object], Any, float]:
    from regrasp.experiments.throwcatch import trial as module
    from regrasp.experiments.throwcatch.config import TICK_COMPUTE_S
    from regrasp.experiments.throwcatch.vision import ZERO

    config, _ = registry.get("throwcatch").load_config(None, timing)
    trial = config.trial(config.objects[0], residual=ZERO, randomize_grasp=False, model_parameters=None, model="true")
    return lambda: module.run_trial(trial, 3), module, TICK_COMPUTE_S


def _scoop(timing: dict[str, Any]) -> tuple[Callable[[], object], Any, float]:
    from regrasp.experiments.scoop import trial as module
    from regrasp.experiments.scoop.config import TICK_COMPUTE_S, ScoopTrial

    config = ScoopTrial(alpha_deg=40.0, d=0.005, **timing)
    return lambda: module.run_trial(config, 1), module, TICK_COMPUTE_S


def _fourfinger(timing: dict[str, Any]) -> tuple[Callable[[], object], Any, float]:
    from regrasp.experiments.fourfinger import trial as module
    from regrasp.experiments.fourfinger.config import TICK_COMPUTE_S, FourFingerConfig

    params = module.FourFingerTrial.of(FourFingerConfig(**timing), "hold")
    return lambda: module.run_trial(params, 1), module, TICK_COMPUTE_S


def _spin(timing: dict[str, Any]) -> tuple[Callable[[], object], Any, float]:
    from regrasp.experiments.spin import campaign
    from regrasp.experiments.spin import trial as module
    from regrasp.experiments.spin.config import TICK_COMPUTE_S, SpinConfig

    config = SpinConfig(gaiting=True, targets_deg=[90.0], trials=1, **timing)
    # The finger-gaiting baseline needs no learned profile.
    spec = next(s for s in campaign.specs(config, {}) if s.params.method == "gaiting")
    return lambda: module.run_trial(spec.params, spec.seed), module, TICK_COMPUTE_S


EXPERIMENTS = {"inhand": _inhand, "throwcatch": _throwcatch, "scoop": _scoop, "fourfinger": _fourfinger, "spin": _spin}


@pytest.mark.parametrize("name", list(EXPERIMENTS))
def test_the_default_timing_is_on(monkeypatch: pytest.MonkeyPatch, name: str) -> None:
    run, module, compute_s = EXPERIMENTS[name]({})
    seen = _recording(monkeypatch, module, stop_at_start=True)
    with pytest.raises(_Started):
        run()
    ((driver, _),) = seen
    timing = driver.timing
    assert timing is not None
    assert timing.budget_ns == driver.control_period_ns
    assert (timing.policy, timing.max_consecutive_overruns, timing.fault) == ("fault", 20, None)
    assert timing.virtual_compute == round(compute_s * 1e9)
    # Under the budget: the compute time is a real controller's, well within its period.
    assert 0 < timing.virtual_compute < driver.control_period_ns


@pytest.mark.parametrize("name", list(EXPERIMENTS))
def test_a_compute_time_above_the_budget_faults_the_trial_after_20_ticks(
    monkeypatch: pytest.MonkeyPatch, name: str
) -> None:
    probe, module, _ = EXPERIMENTS[name]({})
    seen = _recording(monkeypatch, module, stop_at_start=True)
    with pytest.raises(_Started):
        probe()
    period_s = seen[0][0].control_period_ns * 1e-9
    timing = ControlTiming(compute=2 * period_s).model_dump()
    run, module, _ = EXPERIMENTS[name]({"control_timing": timing})
    seen = _recording(monkeypatch, module, stop_at_start=False)
    run()
    ((_, result),) = seen
    assert (result.stop, result.ticks, result.overruns, result.held) == ("fault", 20, 20, 20)
