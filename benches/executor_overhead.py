"""The same 120-trial campaign (the in-hand paper's 3 cubes x 4 settings x 10 repetitions)
on the local process pool and on a Dask LocalCluster of as many worker processes, in one
run, and what Dask costs per trial.

    python benches/executor_overhead.py [--workers 2] [--repeats 3]

Measured, in turns (pool, Dask, pool, Dask, ...) so that a noisy machine slows both alike,
medians over ``--repeats``:

* ``pool_s``: the campaign on a fresh ``spawn`` pool (what ``regrasp run`` pays: the
  pool starts and imports the package for each campaign);
* ``dask_s``: the campaign on a running LocalCluster (what a user with a cluster pays;
  ``dask_start_s`` is the cluster's start-up, paid once per command with ``--executor
  dask`` alone); ``ratio`` = dask_s / pool_s (target <= 1.1);
* ``compute_s``: the 120 trials one after the other in this process (the work itself);
* ``overhead_ms_per_trial``: the per-trial scheduling overhead: the wall time per trial of
  the same 120 trials (same specs, same run store) with a trial function that returns at
  once, on the running LocalCluster (submitting, serialising, sending, the worker's
  version tag, receiving and storing each row; ``pool_overhead_ms_per_trial`` the same on
  the pool, with its start-up);
* ``worker_time_not_in_trials_ms_per_trial``: ``(dask_s * workers - compute_s) / trials``,
  the worker time per trial not spent in the trial as measured in-process; on a loaded
  machine it mostly measures the load (the pool's figure is beside it);
* ``worker_peak_rss_mb``: the largest peak resident memory of a Dask worker process over
  the run (target < 400 MB), with every worker's in ``worker_peak_rss_mb_each``.

The files of every run are compared: the pool's and Dask's trials.csv are the same bytes.
The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from regrasp.campaign import run_campaign
from regrasp.campaign.executors import DaskExecutor, Executor, PoolExecutor, TrialFn
from regrasp.core.trial import TrialResult
from regrasp.experiments import registry


def noop_trial(params: Any, seed: int) -> TrialResult:
    """A trial that does nothing: what remains of a campaign is its scheduling."""
    return TrialResult(key={}, success=True)


def _campaign(executor: Executor, root: Path, trial_fn: TrialFn | None = None) -> tuple[float, bytes]:
    inhand = registry.get("inhand")
    config, _ = inhand.load_config(None, {"repetitions": 10})
    store = inhand.store(config, root)
    start = time.perf_counter()
    run_campaign(inhand.specs(config), trial_fn or type(inhand).trial_fn, store, progress=False, executor=executor)
    wall = time.perf_counter() - start
    return wall, (root / "trials.csv").read_bytes()


def main() -> None:
    import distributed

    parser = argparse.ArgumentParser()
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    w = args.workers
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        compute_s, reference = _campaign(PoolExecutor(1), tmp / "serial")
        n = reference.count(b"\n") - 1
        start = time.perf_counter()
        cluster = distributed.LocalCluster(
            n_workers=w,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            scheduler_kwargs={"dashboard_address": ":0"},
            silence_logs=40,
        )
        client = distributed.Client(cluster, set_as_default=False)
        client.wait_for_workers(w)
        dask = DaskExecutor(client)
        dask_start_s = time.perf_counter() - start
        pool_runs, dask_runs, pool_noop, dask_noop = [], [], [], []
        try:
            for k in range(args.repeats):
                wall, csv = _campaign(PoolExecutor(w), tmp / f"pool{k}")
                assert csv == reference, "the pool's trials.csv differs from the in-process run's"
                pool_runs.append(wall)
                wall, csv = _campaign(dask, tmp / f"dask{k}")
                assert csv == reference, "Dask's trials.csv differs from the in-process run's"
                dask_runs.append(wall)
                pool_noop.append(_campaign(PoolExecutor(w), tmp / f"pool-noop{k}", noop_trial)[0])
                dask_noop.append(_campaign(dask, tmp / f"dask-noop{k}", noop_trial)[0])
                print(
                    f"repeat {k + 1}: pool {pool_runs[-1]:.2f} s, dask {dask_runs[-1]:.2f} s; no-op trials: "
                    f"pool {pool_noop[-1]:.2f} s, dask {dask_noop[-1]:.2f} s"
                )
            rss = dask.peak_rss_mb()
        finally:
            client.close()
            cluster.close()
    pool_s, dask_s = statistics.median(pool_runs), statistics.median(dask_runs)
    result = {
        "trials": n,
        "workers": w,
        "repeats": args.repeats,
        "compute_s": round(compute_s, 3),
        "pool_s": round(pool_s, 3),
        "dask_s": round(dask_s, 3),
        "ratio": round(dask_s / pool_s, 3),
        "dask_start_s": round(dask_start_s, 3),
        "overhead_ms_per_trial": round(1e3 * statistics.median(dask_noop) / n, 2),
        "pool_overhead_ms_per_trial": round(1e3 * statistics.median(pool_noop) / n, 2),
        "worker_time_not_in_trials_ms_per_trial": round(1e3 * (dask_s * w - compute_s) / n, 2),
        "pool_worker_time_not_in_trials_ms_per_trial": round(1e3 * (pool_s * w - compute_s) / n, 2),
        "worker_peak_rss_mb": round(max(rss.values()), 1),
        "worker_peak_rss_mb_each": {k: round(v, 1) for k, v in sorted(rss.items())},
        "pool_runs_s": [round(x, 3) for x in pool_runs],
        "dask_runs_s": [round(x, 3) for x in dask_runs],
        "identical_trials_csv": True,
    }
    print(
        f"{n} trials, {w} workers: pool {pool_s:.2f} s, Dask {dask_s:.2f} s (ratio {dask_s / pool_s:.3f}; cluster "
        f"start {dask_start_s:.2f} s), in-process {compute_s:.2f} s; Dask overhead "
        f"{result['overhead_ms_per_trial']} ms a trial (pool {result['pool_overhead_ms_per_trial']}); worker peak "
        f"RSS {result['worker_peak_rss_mb']} MB"
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
