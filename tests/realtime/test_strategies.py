"""A short trial of throw-catch, spin and four-finger on the wall clock end to end: plant
server, controller host (each strategy's codec), the plug-in's own judge on the plant's
ground truth, every timing column filled, the controller's commands back in the record.
Nothing here asks the trial to succeed: a loaded machine may stall either process (the
figures say so); what must hold whatever the load is checked."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from regrasp.experiments import registry
from regrasp.experiments.realtime_campaign import (
    TIMING_COLUMNS,
    HostOptions,
    RealtimeParams,
    finite,
    host_binary,
    run_realtime_trial,
    start_host,
    wait_for,
)
from regrasp.experiments.realtime_wire import PlantLink

try:
    host_binary()
except FileNotFoundError as e:  # pragma: no cover - the binary is built by cargo, not pip
    pytest.skip(str(e), allow_module_level=True)


def _first_trial(name: str) -> tuple[Any, Any]:
    """The experiment and the first trial of its quick campaign on development seed 150
    (a staged campaign's first sample trial)."""
    experiment = registry.get(name)
    config, _ = experiment.load_config(None, {**experiment.quick, "seed": 150})
    specs = experiment.sample_specs(config, 1) if experiment.is_staged() else experiment.specs(config)
    return experiment, specs[0]


def _check_timing(m: dict[str, Any], steps: int) -> None:
    """The host's releases covered (nearly) every plant step, each run or counted missed,
    unless a safe stop ended the loop (a stalled plant's silence, or the controller's
    refusal), counted too."""
    assert set(TIMING_COLUMNS) <= set(m)
    assert 0 < int(m["ticks"]) <= steps
    if int(m["safe_stops"]) == 0:
        assert int(m["ticks"]) + int(m["missed_releases"]) >= 0.9 * steps
    else:
        assert m["safe_stop_kind"] in ("stale", "task", "overruns")
    assert float(m["wake_p50_us"]) > 0 and float(m["compute_p50_us"]) > 0
    assert float(m["age_p50_us"]) > 0


@pytest.mark.slow
@pytest.mark.parametrize("name", ["throwcatch", "spin", "fourfinger"])
def test_a_trial_runs_on_the_wall_clock_and_is_judged_from_ground_truth(name: str) -> None:
    experiment, spec = _first_trial(name)
    host = HostOptions(fifo=0, plant_fifo=0)  # no SCHED_FIFO in a test
    result = run_realtime_trial(RealtimeParams(name, spec.params, host), spec.seed)
    m = dict(result.metrics)
    # The row holds every column the plug-in's campaign stores, and the timing columns.
    assert set(experiment.metric_columns) <= set(m)
    steps = len(result.series["t"])
    _check_timing(m, steps)
    # The verdict is the judge's on the recorded ground truth (where the judge reads only
    # the series; the spin's also reads the plant's contacts at the end).
    verdict = experiment.judge_series(spec.params, result.series)
    if verdict is not None:
        assert verdict.success == result.success
    # The controller's commands came back through the transport into the record.
    if name == "fourfinger":
        torque = np.column_stack([result.series[f"tau{j}"] for j in range(13)])
        grasping = np.asarray(result.series["href0_0"], dtype=float)
        assert np.abs(torque).max() > 0 and np.isfinite(grasping).any()
    else:
        phases = np.asarray(result.series["phase"], dtype=float)
        assert np.isfinite(phases).any()
        # Past the first phase, unless a safe stop came first (a stall in the first phase).
        assert np.nanmax(phases) >= 1 or int(m["safe_stops"]) == 1


@pytest.mark.parametrize("name", ["throwcatch", "spin", "fourfinger"])
def test_the_host_takes_the_plugins_config_and_speaks_its_message_size(name: str, tmp_path: Path) -> None:
    """The host builds the controller from the plug-in's native config (a config it
    refuses exits before the hello) and says hello in a message of the plug-in's size
    (a datagram of another size would not decode)."""
    experiment, spec = _first_trial(name)
    support = experiment.realtime
    assert support is not None
    trial = support.trial(spec.params, spec.seed)
    config = tmp_path / "controller.json"
    config.write_text(json.dumps(finite(trial.native_config()), allow_nan=False))
    link = PlantLink(0, late_ns=trial.period_ns, payload_len=support.payload_len)
    host = start_host(support.strategy, config, link.port, tmp_path / "host.json", HostOptions(fifo=0), trial.period_ns)
    try:
        wait_for(host, link)
        assert link.host is not None
    finally:
        host.kill()
        host.wait()
        link.close()
