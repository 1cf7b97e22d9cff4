"""Runs a campaign's trials on a pool of worker processes.

Each trial is a pure function of its spec (parameters and seed), so results do not
depend on the number of workers or the order in which trials finish; the store records
each as it finishes, and a rerun skips the trials it already holds.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

from regrasp.campaign.spec import TrialSpec
from regrasp.campaign.store import RunStore
from regrasp.experiments.trial import TrialResult

TrialFn = Callable[[Any, int], TrialResult]


def _run(trial_fn: TrialFn, spec: TrialSpec) -> TrialResult:
    try:
        result = trial_fn(spec.params, spec.seed)
    except Exception as e:
        message = f"error: {type(e).__name__}: {e}".replace("\n", " ")[:300]
        return TrialResult(key=dict(spec.key), success=False, failure=message)
    # The campaign's key names the trial; the experiment's own key fills any gaps.
    return TrialResult(
        key={**dict(result.key), **dict(spec.key)},
        success=result.success,
        metrics=result.metrics,
        failure=result.failure,
        series=result.series,
    )


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))


def run_campaign(
    specs: Sequence[TrialSpec],
    trial_fn: TrialFn,
    store: RunStore,
    *,
    workers: int | None = None,
    progress: bool = True,
    description: str = "trials",
) -> int:
    """Runs every trial of ``specs`` that ``store`` does not hold yet; returns how many ran.

    ``trial_fn`` must be a module-level function (workers import it by name).
    ``workers=1`` runs in this process.
    """
    indices = [s.index for s in specs]
    if len(set(indices)) != len(indices):
        raise ValueError("trial indices must be unique")
    done = set(store.stored())
    todo = [s for s in specs if s.index not in done]
    workers = default_workers() if workers is None else workers
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    bar = _Progress(len(specs), len(specs) - len(todo), description, enabled=progress)
    try:
        if workers == 1 or len(todo) <= 1:
            for spec in todo:
                store.append(spec.index, spec.seed, _run(trial_fn, spec))
                bar.advance()
        else:
            ctx = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=min(workers, len(todo)), mp_context=ctx) as pool:
                pending: dict[Future[TrialResult], TrialSpec] = {}
                queue = list(todo)
                # Keep a few trials in flight per worker, not the whole campaign at once,
                # so that an interrupted campaign has little to lose.
                while queue or pending:
                    while queue and len(pending) < 2 * workers:
                        spec = queue.pop(0)
                        pending[pool.submit(_run, trial_fn, spec)] = spec
                    finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                    for future in finished:
                        spec = pending.pop(future)
                        store.append(spec.index, spec.seed, future.result())
                        bar.advance()
    finally:
        bar.close()
    if len(store.stored()) == len(specs):
        store.finalize()
    return len(todo)


class _Progress:
    def __init__(self, total: int, completed: int, description: str, *, enabled: bool) -> None:
        self._bar = None
        if enabled and total:
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn, TimeRemainingColumn

            self._bar = Progress(
                "[progress.description]{task.description}",
                BarColumn(),
                MofNCompleteColumn(),
                TimeElapsedColumn(),
                TimeRemainingColumn(),
                transient=False,
            )
            self._bar.start()
            self._task = self._bar.add_task(description, total=total, completed=completed)

    def advance(self) -> None:
        if self._bar is not None:
            self._bar.advance(self._task)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.stop()
