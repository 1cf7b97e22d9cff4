"""One in-hand trial on the wall clock end to end: plant server, controller host, the
plug-in's own judge on the plant's ground truth, and every timing column filled."""

from __future__ import annotations

import numpy as np
import pytest

from regrasp.experiments import registry
from regrasp.experiments.realtime_campaign import (
    TIMING_COLUMNS,
    HostOptions,
    RealtimeParams,
    host_binary,
    run_realtime_trial,
)

try:
    host_binary()
except FileNotFoundError as e:  # pragma: no cover - the binary is built by cargo, not pip
    pytest.skip(str(e), allow_module_level=True)


@pytest.mark.slow
def test_an_inhand_trial_runs_on_the_wall_clock_and_is_judged_from_ground_truth() -> None:
    inhand = registry.get("inhand")
    config, _ = inhand.load_config(None, {"repetitions": 1, "seed": 150})
    spec = inhand.specs(config)[0]
    result = run_realtime_trial(RealtimeParams("inhand", spec.params, HostOptions(fifo=0, plant_fifo=0)), spec.seed)
    assert set(TIMING_COLUMNS) <= set(result.metrics)
    steps = len(result.series["t"])
    assert steps == 421  # 20 ms of grasping and 0.4 s after it, a step a millisecond
    m = result.metrics
    # The host's releases covered (nearly) every step of the plant's trial on its own
    # clock, each run or counted missed (this test asks for no SCHED_FIFO: a loaded
    # machine delays it), unless a stalled plant made its watchdog stop it, counted too.
    assert 0 < int(m["ticks"]) <= steps
    if int(m["safe_stops"]) == 0:
        assert int(m["ticks"]) + int(m["missed_releases"]) >= 0.9 * steps
    else:
        assert m["safe_stop_kind"] == "stale" and float(m["plant_worst_lag_us"]) > 20_000
    assert float(m["wake_p50_us"]) > 0 and 0 < float(m["compute_p50_us"]) < 1000
    assert float(m["age_p50_us"]) > 0
    # The verdict is the judge's on the recorded ground truth.
    verdict = inhand.judge_series(spec.params, result.series)
    assert verdict is not None and verdict.success == result.success
    # The controller's phases came back through its commands (past grasping: a safe stop
    # under load may end the trial with its phase reset, so the furthest one counts).
    phases = np.asarray(result.series["phase"], dtype=float)
    assert np.isfinite(phases).any()
    # Past grasping, unless the safe stop came inside it (a stall of the plant in its first 20 ms).
    assert np.nanmax(phases) >= 1 or int(m["safe_stops"]) == 1
