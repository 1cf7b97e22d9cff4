"""A deterministic multi-rate real-time loop: the Rust scheduler of ``regrasp_rtloop``.

:class:`Loop` runs tasks (Python callables) at exact rates in integer nanoseconds, in
lockstep with a plant on a simulated clock (``mode="sim"``) or against CLOCK_MONOTONIC
(``mode="wall"``). Each task has a compute budget and a policy for overruns; the loop
keeps statistics per task and an FNV-1a hash of its event trace, equal on every run of
the same schedule and inputs. :class:`DelayLine` makes a measurement sampled at ``t``
visible at ``t + latency``, with a stale-data watchdog.

Time
    Loop time is integer nanoseconds from the loop's instant 0. Release ``k`` of a task
    is at ``offset_ns + floor(k * 1e9 / rate_hz)`` (or ``offset_ns + k * period_ns``):
    over one second a 700 Hz task runs exactly 700 times, never drifting.

One instant
    The next event instant ``t`` is the earliest release of any task. The clock waits
    for it, then ``plant(t_prev_ns, t_ns)`` advances the plant from the previous instant
    (``t_prev_ns == t_ns`` only at the loop's first instant), then the tasks due at ``t``
    run in ascending ``order``, ties in the order they were added.

What a callback gets
    ``callback(t_ns, period_ns)``: ``t_ns`` is the task's release instant (its scheduled
    time, not the measured wake-up); ``period_ns`` is ``t_ns`` minus the release instant
    of the task's previous run that actually executed -- the nominal schedule interval
    (exact integers: 1428571 or 1428572 ns at 700 Hz, summing to the elapsed time),
    larger only after skipped runs or missed releases; for the first run it is the period
    rounded to the nearest ns. It is the ``dt`` to integrate over, deterministic in both
    modes; measured timings are in :meth:`Loop.stats`. The callback's return value is the
    task's command (:meth:`Loop.command`), unless the loop holds the last one.

Budgets and policies
    A run whose compute time exceeds ``budget_ns`` is an overrun (compute time is the
    virtual one in sim mode, 0 when none is given; measured in wall mode). Policies:
    ``"record"`` counts it; ``"hold"`` drops the late command and keeps the previous one;
    ``"skip"`` skips the task's next release; ``"fault"`` holds the last command and makes
    a safe stop after ``max_consecutive_overruns`` overruns in a row (20 by default:
    libfranka's rule for missed 1 ms cycles). A run that starts at or after its task's
    next release missed its period: a *late wake-up*, counted apart from overruns; the
    releases that passed meanwhile are dropped (``missed_releases``), not run in a burst.

Faults
    A safe stop ends the run (``run()`` returns ``stop == "fault"``), calls ``on_fault``
    and leaves the loop faulted: it will not run again (:class:`LoopFaulted`). Causes:
    N consecutive overruns, a callback raising :class:`TaskFault` (or its subclass
    :class:`StaleData`, which a delay line's watchdog raises), a clock failure. A callback
    raising any other exception also makes a safe stop, and the exception propagates from
    ``run()``. Raising :class:`StopLoop` ends the run cleanly after the current instant.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Literal, TypedDict

import numpy as np
import numpy.typing as npt

from regrasp import _native
from regrasp._native import DelayLine, LoopFaulted, StaleData, StopLoop, TaskFault

if TYPE_CHECKING:
    from regrasp._native import _RealtimeRequest, _TaskConfig

__all__ = [
    "DelayLine",
    "Distribution",
    "FaultInfo",
    "Loop",
    "LoopFaulted",
    "LoopStats",
    "Mode",
    "Policy",
    "RunResult",
    "StaleData",
    "StopLoop",
    "TaskFault",
    "TaskStats",
    "reference_loop",
]

Mode = Literal["sim", "wall"]
Policy = Literal["record", "hold", "skip", "fault"]
TaskCallback = Callable[[int, int], object]
"""``callback(t_ns, period_ns) -> command`` (see the module documentation)."""
PlantCallback = Callable[[int, int], object]
"""``plant(t_prev_ns, t_ns)``: advance the plant to ``t_ns``; the return value is ignored."""
VirtualCompute = int | Callable[[int, int], int]
"""Nanoseconds charged to every run, or ``f(run, t_ns) -> ns`` for run number ``run``."""


class Distribution(TypedDict):
    """A distribution of durations in ns; quantiles to within 0.1 % (HDR histogram)."""

    count: int
    min: int
    p50: int
    p99: int
    p999: int
    max: int
    mean: float
    saturated: int
    """Values above 10 s, counted at 10 s in the histogram."""
    hist_lo_ns: npt.NDArray[np.uint64]
    """Lowest value of each non-empty histogram bucket (ascending)."""
    hist_hi_ns: npt.NDArray[np.uint64]
    hist_count: npt.NDArray[np.uint64]


class TaskStats(TypedDict):
    rate_hz: float
    period_ns: int
    """The period rounded to the nearest ns (the schedule itself is exact)."""
    offset_ns: int
    order: int
    budget_ns: int | None
    policy: Policy
    runs: int
    skipped: int
    """Releases skipped under ``policy="skip"``."""
    missed_releases: int
    """Releases dropped because the task could not start before its next release."""
    overruns: int
    late_wakeups: int
    held: int
    """Runs whose command was dropped and the previous one held."""
    faults: int
    max_consecutive_overruns: int
    compute_ns: Distribution
    """Compute time per run: virtual in sim mode (deterministic), measured in wall mode."""
    latency_ns: Distribution
    """Start of each run minus its release instant (wake-up latency of the task)."""
    host_compute_ns: Distribution
    """Host time per run, measured also in sim mode (with ``measure_host_compute``)."""


class FaultInfo(TypedDict, total=False):
    kind: Literal["overruns", "task", "plant", "clock"]
    task: str | None
    t_ns: int
    message: str
    count: int
    limit: int


class LoopStats(TypedDict):
    mode: Mode
    now_ns: int
    instants: int
    trace_hash: int
    """FNV-1a 64 of every event: equal hashes, equal runs."""
    trace_events: int
    fault: FaultInfo | None
    realtime: dict[str, str] | None
    """Wall mode: what became of SCHED_FIFO, CPU affinity and mlockall ("granted", ...)."""
    wakeup_ns: Distribution
    """Wall mode: the loop's own wake-up latency per instant, before plant and tasks."""
    tasks: dict[str, TaskStats]


class RunResult(TypedDict):
    stop: Literal["duration", "finished", "fault"]
    task: str | None
    """The task that finished or faulted (None for the plant, the clock or the duration)."""
    end_ns: int
    """Loop time the next run resumes from."""
    instants: int
    fault: FaultInfo | None


def _check_ns(name: str, value: object, *, allow_none: bool = False) -> None:
    if value is None and allow_none:
        return
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an int (ns), got {value!r}")
    if value < 0:
        raise ValueError(f"{name} must be >= 0 ns, got {value}")


class Loop:
    """A deterministic multi-rate loop of Python tasks (see the module documentation).

    Args:
        mode: ``"sim"``: a simulated clock in lockstep with the plant, virtual compute
            times, bit-identical runs. ``"wall"``: CLOCK_MONOTONIC absolute deadlines
            (``clock_nanosleep`` with ``TIMER_ABSTIME``), the GIL released while waiting.
        max_tasks: capacity, preallocated.
        trace_capacity: keep the first this many events for :meth:`trace` (the hash covers
            every event regardless).
        measure_host_compute: also time each Python run on the host in sim mode.
        spin_ns: wall mode: sleep until this long before each deadline, then busy-wait.
        fifo_priority, cpu, lock_memory: wall mode: request SCHED_FIFO at this priority,
            pinning to this CPU, ``mlockall`` for the thread running the loop, during each
            run (restored afterwards). A refusal is reported in ``stats()["realtime"]``
            and as a :class:`RuntimeWarning`, or raised with ``strict_realtime=True``.
    """

    def __init__(
        self,
        mode: Mode = "sim",
        *,
        max_tasks: int = 16,
        trace_capacity: int = 0,
        measure_host_compute: bool = True,
        spin_ns: int = 0,
        fifo_priority: int | None = None,
        cpu: int | None = None,
        lock_memory: bool = False,
        strict_realtime: bool = False,
    ) -> None:
        if mode not in ("sim", "wall"):
            raise ValueError(f"mode must be 'sim' or 'wall', got {mode!r}")
        _check_ns("spin_ns", spin_ns)
        if max_tasks < 1:
            raise ValueError(f"max_tasks must be >= 1, got {max_tasks}")
        if trace_capacity < 0:
            raise ValueError(f"trace_capacity must be >= 0, got {trace_capacity}")
        if mode == "sim":
            wall_only = {
                "spin_ns": spin_ns != 0,
                "fifo_priority": fifo_priority is not None,
                "cpu": cpu is not None,
                "lock_memory": lock_memory,
                "strict_realtime": strict_realtime,
            }
            given = [name for name, set_ in wall_only.items() if set_]
            if given:
                raise ValueError(f"{', '.join(given)} apply to mode='wall' only")
        if cpu is not None and cpu < 0:
            raise ValueError(f"cpu must be >= 0, got {cpu}")
        self._native = _native.RtLoop(
            mode,
            {"max_tasks": max_tasks, "trace_capacity": trace_capacity, "measure_host_compute": measure_host_compute},
            {
                "spin_ns": spin_ns,
                "realtime": {"fifo_priority": fifo_priority, "cpu": cpu, "lock_memory": lock_memory},
                "strict": strict_realtime,
            },
        )
        self._index: dict[str, int] = {}
        # The native loop publishes commands into this list, readable while it runs.
        self._commands: list[object] = self._native.commands
        self._running = False
        self._warned: set[str] = set()
        self._strict = strict_realtime
        self._mode: Mode = mode

    @property
    def mode(self) -> Mode:
        return self._mode

    @property
    def now_ns(self) -> int:
        """Loop time the next run resumes from."""
        self._idle("now_ns")
        return self._native.now_ns

    @property
    def tasks(self) -> list[str]:
        """Task names, in the order added."""
        return list(self._index)

    @property
    def trace_hash(self) -> int:
        """FNV-1a 64 of every event so far (see :meth:`trace`)."""
        self._idle("trace_hash")
        return self._native.trace_hash

    @property
    def fault(self) -> FaultInfo | None:
        """The safe stop the loop made, or None."""
        self._idle("fault")
        return self._native.fault  # type: ignore[return-value]

    def add_task(
        self,
        name: str,
        *,
        callback: TaskCallback,
        rate_hz: float | None = None,
        period_ns: int | None = None,
        offset_ns: int = 0,
        order: int = 0,
        budget_ns: int | None = None,
        policy: Policy = "record",
        max_consecutive_overruns: int = 20,
        virtual_compute_ns: VirtualCompute | None = None,
    ) -> None:
        """Adds a task released at ``rate_hz`` (a whole number of micro-hertz: 1000, 700,
        30, 12.5) or every ``period_ns``, from ``offset_ns`` (its phase).

        Tasks due at the same instant run in ascending ``order``, ties in the order added.
        ``budget_ns`` is the compute budget of one run (needed by every policy but
        ``"record"``); ``max_consecutive_overruns`` is the limit of ``policy="fault"``.
        ``virtual_compute_ns`` (sim mode only) charges each run that compute time, an int
        or ``f(run, t_ns) -> ns``: deterministic fault injection.
        """
        if self._running:
            raise RuntimeError("add_task() cannot be called while run() is in progress")
        if not isinstance(name, str) or not name:
            raise ValueError(f"name must be a non-empty str, got {name!r}")
        if not callable(callback):
            raise TypeError(f"callback of task {name!r} must be callable")
        if rate_hz is not None and (isinstance(rate_hz, bool) or not isinstance(rate_hz, (int, float))):
            raise TypeError(f"rate_hz must be a number (Hz), got {rate_hz!r}")
        _check_ns("period_ns", period_ns, allow_none=True)
        _check_ns("offset_ns", offset_ns)
        _check_ns("budget_ns", budget_ns, allow_none=True)
        # An int is charged to every run (in the task's config); a callable says per run.
        every_run: int | None = None
        per_run: Callable[[int, int], int] | None = None
        if isinstance(virtual_compute_ns, (int, np.integer)) and not isinstance(virtual_compute_ns, bool):
            _check_ns("virtual_compute_ns", virtual_compute_ns)
            every_run = int(virtual_compute_ns)
        elif callable(virtual_compute_ns):
            per_run = virtual_compute_ns
        elif virtual_compute_ns is not None:
            raise TypeError(
                f"virtual_compute_ns of task {name!r} must be an int >= 0 or a callable (run, t_ns) -> int, "
                f"got {virtual_compute_ns!r}"
            )
        if virtual_compute_ns is not None and self._mode == "wall":
            raise ValueError(
                f"task {name!r} has a virtual compute time, which only a simulated clock can honour "
                "(virtual_compute_ns is for sim mode)"
            )
        if isinstance(max_consecutive_overruns, bool) or not isinstance(max_consecutive_overruns, int):
            raise TypeError(f"max_consecutive_overruns must be an int, got {max_consecutive_overruns!r}")
        if max_consecutive_overruns < 1:
            raise ValueError(f"max_consecutive_overruns must be >= 1, got {max_consecutive_overruns}")
        config: _TaskConfig = {
            "name": name,
            "rate_hz": None if rate_hz is None else float(rate_hz),
            "period_ns": period_ns,
            "offset_ns": offset_ns,
            "order": order,
            "budget_ns": budget_ns,
            "policy": policy,
            "max_consecutive_overruns": max_consecutive_overruns,
            "virtual_compute_ns": every_run,
        }
        index = self._native.add_task(config, callback, per_run)
        self._index[name] = index

    def add_watchdog(
        self,
        name: str,
        line: DelayLine,
        *,
        rate_hz: float | None = None,
        period_ns: int | None = None,
        offset_ns: int = 0,
        order: int = -1000,
    ) -> None:
        """Adds a task that checks ``line``'s stale-data watchdog at its rate (before the
        other tasks of an instant, by default): stale data makes a safe stop."""
        if line.limit_ns is None:
            raise ValueError(f"watchdog {name!r}: the delay line has no limit_ns")

        def check(t_ns: int, _period_ns: int) -> None:
            line.check(t_ns)

        self.add_task(name, callback=check, rate_hz=rate_hz, period_ns=period_ns, offset_ns=offset_ns, order=order)

    def run(
        self,
        duration_ns: int,
        plant: PlantCallback | None = None,
        *,
        on_fault: Callable[[FaultInfo], object] | None = None,
    ) -> RunResult:
        """Runs the tasks due in ``[now_ns, now_ns + duration_ns)``, calling
        ``plant(t_prev_ns, t_ns)`` before each instant's tasks and ``on_fault(fault)`` at
        a safe stop. Runs resume where the previous one ended."""
        _check_ns("duration_ns", duration_ns)
        if self._running:
            raise RuntimeError("run() cannot be called from inside a run (a task or plant callback)")
        self._running = True
        try:
            result = self._native.run(duration_ns, plant, on_fault=on_fault)
        finally:
            self._running = False
            self._report_realtime()
        return result  # type: ignore[return-value]

    def _report_realtime(self) -> None:
        status = self._native.realtime_status()
        if self._strict:
            return  # a refusal was raised as an error
        for what, text in (status or {}).items():
            if text.startswith("refused") and what not in self._warned:
                self._warned.add(what)
                warnings.warn(f"rtloop wall mode: {what} {text}", RuntimeWarning, stacklevel=3)

    def _idle(self, what: str) -> None:
        if self._running:
            raise RuntimeError(f"{what}() cannot be called while run() is in progress")  # the native loop is busy

    def stats(self) -> LoopStats:
        """Statistics per task and of the loop (see :class:`LoopStats`)."""
        self._idle("stats")
        return _with_histogram_arrays(self._native.stats())  # type: ignore[return-value]

    def trace(self) -> dict[str, npt.NDArray[np.integer]]:
        """The kept trace events as arrays: ``kind`` (0 run, 1 skip, 2 fault), ``flags``
        (1 overrun, 2 late, 4 held, 8 skip next, 16 finish, 32 fault), ``task``,
        ``missed``, ``release_ns``, ``start_ns``, ``compute_ns``. The trace hash is FNV-1a
        64 over, per event, the little-endian u64 words
        ``kind | flags << 8 | task << 16 | missed << 32``, ``release_ns``, ``start_ns``,
        ``compute_ns``."""
        self._idle("trace")
        return self._native.trace()

    def command(self, name: str) -> object:
        """The task's published command (its last applied return value), None before the
        first. Callable from the plant while the loop runs."""
        try:
            return self._commands[self._index[name]]
        except KeyError:
            raise KeyError(f"no task named {name!r}; tasks: {self.tasks}") from None

    def __repr__(self) -> str:
        running = ", running" if self._running else f", now_ns={self._native.now_ns}"
        return f"Loop(mode={self.mode!r}, tasks={self.tasks}{running})"


def reference_loop(
    period_ns: int,
    count: int,
    *,
    fifo_priority: int | None = None,
    cpu: int | None = None,
    lock_memory: bool = False,
) -> tuple[npt.NDArray[np.uint64], dict[str, str]]:
    """The minimal loop the jitter benchmark compares with: a plain
    ``clock_nanosleep(TIMER_ABSTIME)`` loop in Rust for ``count`` periods of ``period_ns``.
    Returns each wake-up's lateness in ns (deadlines that passed while it was late are
    dropped, as the scheduler drops missed releases, so there may be fewer than
    ``count``) and what became of the real-time settings."""
    _check_ns("period_ns", period_ns)
    if count < 0:
        raise ValueError(f"count must be >= 0, got {count}")
    request: _RealtimeRequest = {"fifo_priority": fifo_priority, "cpu": cpu, "lock_memory": lock_memory}
    return _native.rtloop_reference_loop(period_ns, count, request)


def _with_histogram_arrays(stats: dict[str, Any]) -> dict[str, Any]:
    """`stats` with each distribution's histogram as numpy arrays (the native module
    gives lists)."""

    def arrays(d: dict[str, Any]) -> dict[str, Any]:
        for key in ("hist_lo_ns", "hist_hi_ns", "hist_count"):
            d[key] = np.asarray(d[key], dtype=np.uint64)
        return d

    arrays(stats["wakeup_ns"])
    for task in stats["tasks"].values():
        for key in ("compute_ns", "latency_ns", "host_compute_ns"):
            arrays(task[key])
    return stats
