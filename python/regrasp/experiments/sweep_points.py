"""Running a sweep's points: every point a validated config of one experiment, run on
the ambient executor (the local pool or Dask), resumable, the files of a point the same
whatever order the points run in. Shared by the sensing sweep
(:mod:`.sensing_sweep`) and the robustness sweep (:mod:`.robustness`).

A flat experiment's points run as one campaign (so that the executor sees every trial
at once), their trials re-indexed point after point in one run store; a staged one's
(it overrides ``run``) each as a resumable campaign of its own in ``points/NNN/``,
several at once on Dask.
"""

from __future__ import annotations

import contextvars
import json
import shutil
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Protocol

from regrasp.campaign import CampaignMismatch, RunStore, StoredTrial, TrialSpec, run_campaign
from regrasp.campaign.executors import DaskExecutor, Executor, ambient_executor
from regrasp.core.trial import Scalar
from regrasp.experiments.protocol import CampaignOptions, Experiment, stored_trials

__all__ = ["MAX_CONCURRENT_POINTS", "SweepPoint", "check_sweep_dir", "run_flat", "run_staged", "staged_concurrency"]

#: The most points of a staged experiment run at once (see :func:`staged_concurrency`).
MAX_CONCURRENT_POINTS = 8


class SweepPoint(Protocol):
    """One point of a sweep: its key columns and a label for the progress lines."""

    def key(self) -> dict[str, Scalar]: ...

    def label(self) -> str: ...


Counts = tuple[int, int]
#: What a point counts: ``(successes, trials)`` of a campaign of a config from its stored trials.
Measure = Callable[[Any, Sequence[StoredTrial]], Counts]


def check_sweep_dir(out: Path, identity: Mapping[str, Any], sweep: str) -> None:
    """Makes ``out`` for a new sweep, or checks that it holds this one (its ``config.json``)."""
    path = out / "config.json"
    text = json.dumps(identity, sort_keys=True, indent=2, default=str)
    if path.exists():
        if path.read_text() != text:
            raise CampaignMismatch(
                f"{out} holds another {sweep} sweep (its config.json differs: another grid, seed or "
                "experiments); choose another output directory or delete it"
            )
    else:
        out.mkdir(parents=True, exist_ok=True)
        path.write_text(text)


def run_flat(
    experiment: Experiment,
    configs: Sequence[tuple[SweepPoint, Any]],
    root: Path,
    identity: Mapping[str, Any],
    progress: bool,
    *,
    sweep: str,
    point_keys: Sequence[str],
    measure: Measure,
) -> tuple[Counts, ...]:
    """Every point's trials in one run store, re-indexed point after point; each point's
    ``measure`` (the experiment's headline counts, or its robustness counts)."""
    store = RunStore(
        root,
        config=identity,
        key_columns=(*point_keys, *experiment.key_columns),
        metric_columns=experiment.metric_columns,
        meta={"experiment": experiment.name, "sweep": sweep},
    )
    specs: list[TrialSpec] = []
    ranges: list[tuple[int, int]] = []
    for point, config in configs:
        offset = len(specs)
        for s in experiment.specs(config):
            specs.append(TrialSpec(offset + s.index, {**point.key(), **dict(s.key)}, s.params, s.seed))
        ranges.append((offset, len(specs)))
    run_campaign(specs, type(experiment).trial_fn, store, progress=progress, description=f"{experiment.name} {sweep}")
    stored = stored_trials(store)
    out = []
    for (_, config), (lo, hi) in zip(configs, ranges):
        mine = [t for t in stored if lo <= t.index < hi]
        out.append(measure(config, mine))
    return tuple(out)


def staged_concurrency(executor: Executor | None, points: int) -> int:
    """How many of a staged experiment's points run at once: on Dask, one per two worker
    threads (a stage of a point offers a few trials only, so several points keep a
    cluster busy), at most 8 (each holds a thread and its stage's results in this
    process); on the local pool one (concurrent points would each start a pool)."""
    if not isinstance(executor, DaskExecutor):
        return 1
    return max(1, min(MAX_CONCURRENT_POINTS, points, executor.threads() // 2))


def run_staged(
    experiment: Experiment,
    configs: Sequence[tuple[SweepPoint, Any]],
    root: Path,
    progress: bool,
    say: Callable[[str], None],
    *,
    sweep: str,
    measure: Measure,
) -> tuple[Counts, ...]:
    """Each point's campaign in its own store; the first alone (it makes the
    experiment's ``sweep_shared_files``, copied to the other points' directories), then
    the others, several at once on Dask (:func:`staged_concurrency`). Each point's files
    are its own, so the order in which points run changes nothing in them."""
    first = root / "points" / "000"
    total = len(configs)

    def run_point(k: int) -> Counts:
        point, config = configs[k]
        where = root / "points" / f"{k:03d}"
        store = experiment.store(config, where, meta={"sweep": sweep, **point.key()})
        for name in experiment.sweep_shared_files:
            if k > 0 and (first / name).exists() and not (where / name).exists():
                shutil.copyfile(first / name, where / name)
        experiment.run(config, store, CampaignOptions(progress=False))
        if experiment.complete(config, store):
            store.finalize()  # in index order, whatever order the stages' trials finished in
        store.write_json("summary.json", experiment.summarize(config, store))
        successes, trials = measure(config, stored_trials(store))
        if progress:
            say(f"  {experiment.name} point {k + 1}/{total} ({point.label()}): {successes}/{trials} successful")
        return successes, trials

    results = [run_point(0)]
    at_once = staged_concurrency(ambient_executor(), total - 1)
    if at_once == 1:
        results += [run_point(k) for k in range(1, total)]
    else:
        # Each thread runs in a copy of this context, so that it sees the ambient executor.
        with ThreadPoolExecutor(max_workers=at_once, thread_name_prefix=f"{sweep}-point") as threads:
            futures = [threads.submit(contextvars.copy_context().run, run_point, k) for k in range(1, total)]
            results += [f.result() for f in futures]
    return tuple(results)
