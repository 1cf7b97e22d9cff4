"""Runs a campaign's trials on an executor (:mod:`regrasp.campaign.executors`): the local
process pool by default, or a Dask cluster.

Each trial is a pure function of its spec (parameters and seed), so results do not
depend on the executor, the number of workers or the order in which trials finish; the
store, in this process, records each as it arrives (on the writer thread,
:mod:`regrasp.campaign.writer`, while the next trial runs) and is the one place that
decides what is done: a rerun skips the trials it holds, and a trial is never written
twice.
"""

from __future__ import annotations

from collections.abc import Sequence

from regrasp.campaign.executors import (
    Executor,
    PoolExecutor,
    TrialFn,
    ambient_executor,
    default_workers,
    run_trial_safely,
)
from regrasp.campaign.spec import TrialSpec
from regrasp.campaign.store import RunStore
from regrasp.campaign.writer import TrialWriter

__all__ = ["TrialFn", "default_workers", "run_campaign", "run_trial_safely"]


def run_campaign(
    specs: Sequence[TrialSpec],
    trial_fn: TrialFn,
    store: RunStore,
    *,
    workers: int | None = None,
    progress: bool = True,
    description: str = "trials",
    executor: Executor | None = None,
) -> int:
    """Runs every trial of ``specs`` that ``store`` does not hold yet; returns how many ran.

    ``executor`` runs them (default: the ambient one of
    :func:`~regrasp.campaign.executors.open_executor`, else a local pool of ``workers``
    processes; ``workers=1`` runs in this process). ``trial_fn`` must be a module-level
    function (pool workers import it by name).
    """
    indices = [s.index for s in specs]
    if len(set(indices)) != len(indices):
        raise ValueError("trial indices must be unique")
    if workers is not None and workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    done = set(store.stored())
    todo = [s for s in specs if s.index not in done]
    executor = executor or ambient_executor() or PoolExecutor(workers)
    bar = _Progress(len(specs), len(specs) - len(todo), description, enabled=progress)
    writer = TrialWriter(store)  # writes each trial while the next one runs
    try:
        for spec, result in executor.results(trial_fn, todo):
            if spec.index in done:
                continue  # an executor that ran a trial twice (a worker lost after finishing it)
            writer.append(spec.index, spec.seed, result)
            done.add(spec.index)
            bar.advance()
    finally:
        bar.close()
        writer.close()  # every finished trial is on disk before this returns or raises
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
