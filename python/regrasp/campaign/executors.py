"""Where a campaign's trials run: a local process pool (the default) or a Dask cluster.

An executor takes the trials a run store does not hold yet and yields each finished
trial once, in any order; the campaign runner (:func:`regrasp.campaign.run_campaign`),
in the client process, writes them to the store. The store stays the only writer and
the one place that decides what is done, whichever executor ran the trials.

Each trial is a pure function of its spec (parameters and seed), so the files do not
depend on the executor, the number of workers or the order in which trials finish.

* :class:`PoolExecutor`: a ``spawn`` process pool on this machine (or this process for
  one worker), a few trials in flight per worker.
* :class:`DaskExecutor`: a Dask distributed client, either of a scheduler given by its
  address (``tcp://host:8786``) or of a :class:`distributed.LocalCluster` it starts.
  Trials travel in batches (:func:`batch_size`); before any trial runs, every worker's
  regrasp, numpy and MuJoCo versions are checked against this process's, and each batch
  carries its worker's versions back, so that a worker of another version is refused
  before any of its results is written.

:func:`open_executor` opens the executor an :class:`ExecutorChoice` names and makes it
the ambient one (:func:`ambient_executor`) for every campaign run inside the ``with``
block, so that an experiment in stages (several :func:`run_campaign` calls) runs every
stage on the same cluster without passing it along.
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import multiprocessing
import os
import sys
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, Literal

from regrasp.campaign.spec import TrialSpec
from regrasp.core.trial import TrialResult

TrialFn = Callable[[Any, int], TrialResult]
ExecutorKind = Literal["pool", "dask"]

__all__ = [
    "DaskExecutor",
    "Executor",
    "ExecutorChoice",
    "ExecutorError",
    "ExecutorUnavailable",
    "PoolExecutor",
    "SchedulerLost",
    "VersionMismatch",
    "ambient_executor",
    "batch_size",
    "default_workers",
    "open_executor",
    "run_trial_safely",
]

#: How to install the Dask executor's dependencies (the package's optional extra).
INSTALL_HINT = 'pip install "regrasp[cluster]"'
#: The largest batch of trials sent as one Dask task (see :func:`batch_size`).
MAX_BATCH = 16
#: Batches kept in flight per worker thread: one running and one queued behind it, so
#: that no worker waits for the client between batches.
IN_FLIGHT_PER_THREAD = 2
#: Seconds to wait for a scheduler to answer before calling it unreachable.
CONNECT_TIMEOUT_S = 10.0
#: Seconds between looks at the client's connection while waiting for a batch.
POLL_S = 1.0
#: Seconds between asking the scheduler how many worker threads it has.
THREADS_REFRESH_S = 2.0


class ExecutorError(RuntimeError):
    """The executor cannot run the campaign; the message says why and what to do."""


class ExecutorUnavailable(ExecutorError):
    """The executor's optional dependencies are not installed."""


class VersionMismatch(ExecutorError):
    """A worker runs another version of regrasp (or numpy, MuJoCo) than the client."""


class SchedulerLost(ExecutorError):
    """The Dask scheduler went away mid-campaign; every stored trial is kept."""


class CommClosedLike(ConnectionError):
    """The Dask client lost its scheduler while waiting (turned into :class:`SchedulerLost`)."""


@dataclass(frozen=True)
class ExecutorChoice:
    """Which executor runs a campaign: ``kind`` ``"pool"`` (the default) or ``"dask"``;
    for Dask, ``scheduler`` is the address of a running scheduler (None: start a
    LocalCluster on this machine with ``workers`` processes) and ``dashboard`` whether
    to serve the LocalCluster's dashboard (off unless asked for)."""

    kind: ExecutorKind = "pool"
    scheduler: str | None = None
    dashboard: bool = False

    def __post_init__(self) -> None:
        if self.kind not in ("pool", "dask"):
            raise ExecutorError(f"executor must be 'pool' or 'dask', got {self.kind!r}")
        if self.kind == "pool" and self.scheduler is not None:
            raise ExecutorError(f"scheduler {self.scheduler!r} needs the Dask executor (--executor dask)")
        if self.kind == "pool" and self.dashboard:
            raise ExecutorError("the dashboard is the Dask executor's (--executor dask)")


def default_workers() -> int:
    """Every core this process may run on."""
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))


def run_trial_safely(trial_fn: TrialFn, spec: TrialSpec) -> TrialResult:
    """One trial; an exception becomes a failed trial naming it (a campaign is not
    stopped by one bad trial), and the campaign's key fills the result's."""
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


class Executor(ABC):
    """Runs trials and yields each finished one once, in any order."""

    name: str

    @abstractmethod
    def results(self, trial_fn: TrialFn, specs: Sequence[TrialSpec]) -> Iterator[tuple[TrialSpec, TrialResult]]:
        """Runs every spec of ``specs``; yields ``(spec, result)`` as trials finish."""

    def describe(self) -> str:
        """One line naming where the trials run."""
        return self.name


class PoolExecutor(Executor):
    """A ``spawn`` process pool of ``workers`` processes (None: every core), opened per
    call; one worker (or one trial) runs in this process."""

    name = "pool"

    def __init__(self, workers: int | None = None) -> None:
        workers = default_workers() if workers is None else workers
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers

    def describe(self) -> str:
        return f"local process pool, {self.workers} workers"

    def results(self, trial_fn: TrialFn, specs: Sequence[TrialSpec]) -> Iterator[tuple[TrialSpec, TrialResult]]:
        if self.workers == 1 or len(specs) <= 1:
            for spec in specs:
                yield spec, run_trial_safely(trial_fn, spec)
            return
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=min(self.workers, len(specs)), mp_context=ctx) as pool:
            pending: dict[Future[TrialResult], TrialSpec] = {}
            queue = list(specs)
            queue.reverse()  # popped from the end, in index order
            # A few trials in flight per worker, not the whole campaign at once, so that
            # an interrupted campaign has little to lose.
            while queue or pending:
                while queue and len(pending) < 2 * self.workers:
                    spec = queue.pop()
                    pending[pool.submit(run_trial_safely, trial_fn, spec)] = spec
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in finished:
                    yield pending.pop(future), future.result()


# ----- Dask --------------------------------------------------------------------------
def batch_size(remaining: int, threads: int) -> int:
    """Trials in the next Dask batch: guided self-scheduling, ``ceil(remaining / (4 *
    threads))`` bounded to ``[1, MAX_BATCH]``.

    Why: one Dask task costs about a millisecond of scheduling and a round trip, against
    0.05-0.5 s for one trial here, so batches of several trials keep that under 1 %
    early on; batches shrink as the campaign nears its end, down to one trial, so that
    no worker is left with a long batch while the others idle (the tail costs at most one
    trial's time); and at most ``MAX_BATCH`` trials are lost with a killed worker or an
    interrupted client (they run again, once)."""
    if remaining <= 0:
        return 0
    return max(1, min(MAX_BATCH, math.ceil(remaining / (4 * max(1, threads)))))


def worker_versions() -> dict[str, str]:
    """The versions that decide a trial's bits: regrasp, numpy and MuJoCo (run on a
    worker by the version check; ``regrasp.__version__`` is read at call time)."""
    import mujoco
    import numpy

    import regrasp

    return {"regrasp": str(regrasp.__version__), "numpy": numpy.__version__, "mujoco": mujoco.__version__}


def worker_peak_rss_mb() -> float:
    """This process's peak resident memory (MB), for the benchmarks."""
    import resource

    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return float(peak) / (1024.0 * 1024.0 if sys.platform == "darwin" else 1024.0)


BatchResult = tuple[str, dict[str, str], list[tuple[int, TrialResult]]]


def run_batch(trial_fn: TrialFn, specs: Sequence[TrialSpec]) -> BatchResult:
    """A Dask task: a batch of trials on one worker, with the worker's address and versions."""
    from distributed import get_worker

    try:
        address = str(get_worker().address)
    except ValueError:  # not on a worker (called directly)
        address = "this process"
    return address, worker_versions(), [(spec.index, run_trial_safely(trial_fn, spec)) for spec in specs]


def _check_versions(mine: Mapping[str, str], theirs: Mapping[str, str], worker: str) -> None:
    differ = {k: (theirs.get(k), v) for k, v in mine.items() if theirs.get(k) != v}
    if differ:
        what = ", ".join(f"{k} {w} (this process: {c})" for k, (w, c) in differ.items())
        raise VersionMismatch(
            f"Dask worker {worker} runs {what}; every worker must run the client's versions, or the "
            f"results would not be the same bits: install regrasp {mine['regrasp']} on it (none of its results is written)"
        )


def _ship_by_value(trial_fn: TrialFn) -> None:
    """A trial function outside the package (a plug-in of the user's, a test's) travels
    to the workers by value, with its module's configs; the package's own functions go
    by reference (every worker has regrasp installed)."""
    module = getattr(trial_fn, "__module__", "") or ""
    if module == "__main__" or module == "regrasp" or module.startswith("regrasp."):
        return  # cloudpickle ships __main__ by value already
    import cloudpickle

    if module in sys.modules:
        cloudpickle.register_pickle_by_value(sys.modules[module])


def _scheduler_gone(client: Any) -> bool:
    return str(getattr(client, "status", "running")) not in ("running", "connecting", "newly-created")


class DaskExecutor(Executor):
    """Runs trials on the workers of a Dask ``client`` in batches (:func:`batch_size`);
    ``address`` names the scheduler in messages. The versions of every worker are
    checked when it is created (:class:`VersionMismatch`)."""

    name = "dask"
    #: Seconds it took to reach the scheduler (or start the LocalCluster) and check it.
    started_s: float = 0.0

    def __init__(self, client: Any, *, address: str | None = None) -> None:
        self.client = client
        self.address = address or str(client.scheduler.address)
        self._mine = worker_versions()
        self._threads: tuple[float, int] | None = None
        self.check_workers()

    def threads(self) -> int:
        """Worker threads the scheduler knows of (at least 1), asked at most every
        ``THREADS_REFRESH_S`` (workers may join or leave a cluster mid-campaign)."""
        now = time.monotonic()
        if self._threads is None or now - self._threads[0] > THREADS_REFRESH_S:
            workers = self.client.scheduler_info(n_workers=-1).get("workers", {})
            self._threads = (now, max(1, sum(int(w.get("nthreads", 1)) for w in workers.values())))
        return self._threads[1]

    def describe(self) -> str:
        workers = self.client.scheduler_info(n_workers=-1).get("workers", {})
        return f"Dask scheduler {self.address}, {len(workers)} workers ({self.threads()} threads)"

    def check_workers(self) -> None:
        """Refuses the cluster if a worker runs other versions, before any trial runs."""
        try:
            found = self.client.run(worker_versions)
        except Exception as e:  # the scheduler went away between connecting and now
            raise SchedulerLost(f"the Dask scheduler at {self.address} stopped answering: {e}") from None
        for worker, versions in sorted(found.items()):
            _check_versions(self._mine, versions, worker)

    def peak_rss_mb(self) -> dict[str, float]:
        """Each worker's peak resident memory so far (MB)."""
        return {str(k): float(v) for k, v in self.client.run(worker_peak_rss_mb).items()}

    def results(self, trial_fn: TrialFn, specs: Sequence[TrialSpec]) -> Iterator[tuple[TrialSpec, TrialResult]]:
        import distributed

        dask_wait: Callable[..., tuple[set[Any], set[Any]]] = distributed.wait
        if not specs:
            return
        _ship_by_value(trial_fn)
        by_index = {s.index: s for s in specs}
        queue = list(specs)
        queue.reverse()  # popped from the end, in index order
        pending: dict[Any, list[int]] = {}
        done = 0
        try:
            while queue or pending:
                threads = self.threads()
                while queue and len(pending) < IN_FLIGHT_PER_THREAD * threads:
                    batch = [queue.pop() for _ in range(min(len(queue), batch_size(len(queue), threads)))]
                    # pure=False: a rerun of the same trials is a new task, never a cached one.
                    future = self.client.submit(run_batch, trial_fn, batch, pure=False)
                    pending[future] = [s.index for s in batch]
                finished = self._wait(dask_wait, list(pending))
                for future in finished:
                    indices = pending.pop(future)
                    worker, versions, results = self._result(future, indices)
                    _check_versions(self._mine, versions, worker)
                    for index, result in results:
                        done += 1
                        yield by_index[index], result
        except ExecutorError:
            self._cancel(pending)
            raise
        except (GeneratorExit, KeyboardInterrupt):  # the consumer stopped early (Ctrl-C)
            self._cancel(pending)
            raise
        except Exception as e:
            self._cancel(pending)
            if _scheduler_gone(self.client) or _is_comm_error(e):
                raise SchedulerLost(
                    f"lost the Dask scheduler at {self.address} after {done} of {len(specs)} trials of this "
                    f"stage ({type(e).__name__}: {e}); every finished trial is stored: rerun the same command "
                    "to resume"
                ) from None
            raise

    def _wait(self, dask_wait: Callable[..., tuple[set[Any], set[Any]]], futures: list[Any]) -> set[Any]:
        """The finished futures of ``futures``, once one is; a lost scheduler (the client
        gave up reconnecting) raises :class:`SchedulerLost` rather than waiting forever."""
        while True:
            with self.client.as_current():
                try:
                    finished, _ = dask_wait(futures, timeout=POLL_S, return_when="FIRST_COMPLETED")
                    return finished
                except TimeoutError:
                    pass
            if _scheduler_gone(self.client):
                raise CommClosedLike(f"the client's connection is {self.client.status}")

    def _result(self, future: Any, indices: list[int]) -> BatchResult:
        from distributed import KilledWorker

        try:
            result: BatchResult = future.result()
        except KilledWorker as e:
            raise ExecutorError(
                f"trials {indices[0]}..{indices[-1]} killed every Dask worker that ran them ({e}); none of them is "
                "stored: rerun to resume, or run one of them with --workers 1 to see why"
            ) from None
        except Exception as e:
            if _scheduler_gone(self.client) or _is_comm_error(e):
                raise
            # Not a trial's own error (those are failed trials): the batch could not run,
            # e.g. a worker that cannot import the trial function's module.
            raise ExecutorError(
                f"a Dask worker could not run trials {indices[0]}..{indices[-1]}: {type(e).__name__}: {e}"
            ) from None
        return result

    def _cancel(self, pending: Mapping[Any, list[int]]) -> None:
        # The scheduler may be gone already; nothing is lost either way.
        if pending:
            with contextlib.suppress(Exception):
                self.client.cancel(list(pending))


def _is_comm_error(e: BaseException) -> bool:
    from distributed.comm.core import CommClosedError

    # Futures the client cancels when it gives up on the scheduler raise one of these.
    return isinstance(e, CommClosedError | OSError | TimeoutError) or type(e).__name__ in (
        "CancelledError",
        "FutureCancelledError",
        "FuturesCancelledError",
    )


def _import_distributed() -> Any:
    try:
        import distributed
    except ImportError:
        raise ExecutorUnavailable(
            f"the Dask executor needs Dask distributed, which is not installed: {INSTALL_HINT}"
        ) from None
    return distributed


@contextmanager
def _dask_client(choice: ExecutorChoice, workers: int | None) -> Iterator[tuple[Any, str]]:
    distributed = _import_distributed()
    if choice.scheduler is not None:
        try:
            client = distributed.Client(choice.scheduler, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as e:
            raise ExecutorError(
                f"cannot reach the Dask scheduler at {choice.scheduler!r} within {CONNECT_TIMEOUT_S:g} s "
                f"({type(e).__name__}: {e}); start one with `dask scheduler` and point --scheduler at the "
                "address it prints (tcp://host:8786)"
            ) from None
        try:
            yield client, choice.scheduler
        finally:
            client.close()
        return
    n = default_workers() if workers is None else workers
    if n < 1:
        raise ValueError(f"workers must be >= 1, got {n}")
    if choice.dashboard:
        import importlib.util

        if importlib.util.find_spec("bokeh") is None:  # the dashboard's one extra dependency
            raise ExecutorUnavailable("the Dask dashboard needs bokeh: pip install bokeh")
    # One thread per worker process: a trial holds the GIL in its Python loop, so threads
    # would only share one core.
    cluster = distributed.LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        dashboard_address=":8787" if choice.dashboard else None,
        # Without the dashboard the scheduler still serves its health routes: on a free
        # port, not the dashboard's 8787 (which another cluster may hold).
        scheduler_kwargs={} if choice.dashboard else {"dashboard_address": ":0"},
        silence_logs=40,  # errors only: workers restarted after a crash are expected
    )
    try:
        client = distributed.Client(cluster, set_as_default=False)
        try:
            client.wait_for_workers(n, timeout=60)
            yield client, str(cluster.scheduler_address)
        finally:
            client.close()
    finally:
        cluster.close()


_AMBIENT: contextvars.ContextVar[Executor | None] = contextvars.ContextVar("regrasp_executor", default=None)


def ambient_executor() -> Executor | None:
    """The executor :func:`open_executor` made current, if any."""
    return _AMBIENT.get()


@contextmanager
def use_executor(executor: Executor) -> Iterator[Executor]:
    """Makes ``executor`` the ambient one inside the ``with`` block."""
    token = _AMBIENT.set(executor)
    try:
        yield executor
    finally:
        _AMBIENT.reset(token)


@contextmanager
def open_executor(choice: ExecutorChoice | None = None, workers: int | None = None) -> Iterator[Executor]:
    """Opens the executor ``choice`` names (default: the pool) with ``workers`` workers
    (pool processes, or LocalCluster worker processes; ignored for a scheduler's own
    workers) and makes it the ambient one for the block. Raises :class:`ExecutorError`
    (an unreachable scheduler, a worker of another version, Dask not installed) before
    any trial runs."""
    choice = choice or ExecutorChoice()
    if choice.kind == "pool":
        with use_executor(PoolExecutor(workers)) as executor:
            yield executor
        return
    started = time.perf_counter()
    with _dask_client(choice, workers) as (client, address):
        executor = DaskExecutor(client, address=address)
        executor.started_s = time.perf_counter() - started
        if choice.dashboard:
            print(f"Dask dashboard: {client.dashboard_link}")
        with use_executor(executor):
            yield executor
