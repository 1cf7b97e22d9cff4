"""A plant on the wall clock (``regrasp plant serve NAME``, and each trial of ``regrasp
run NAME --realtime``): one trial's MuJoCo plant and sensors stepped at wall-clock pace,
each step's sample published to the controller host (:mod:`.realtime_wire`), the newest
command applied as it arrives, the ground truth kept for the judge.

At step ``k`` (plant time ``t = k * period``, due at wall time ``origin + t``):

1. wait until it is due, and measure how late the step started (the plant's own pacing,
   so that a slow plant is never mistaken for a slow controller);
2. apply the newest command that arrived (its zero-order hold acts from ``t``);
3. sample the sensors at ``t`` (their own models: rates, latencies, noise, as in the
   lockstep loop) and publish the sample, stamped with ``t`` and its wall-clock instant;
4. record row ``k`` (ground truth, the command in force);
5. step the physics over ``[t, t + period)`` under that command (the camera exposed at
   its own instants inside), ahead of the wall clock, ready for step ``k + 1``.

So a command computed from sample ``k`` acts from step ``k + 1`` on when it arrives
within the period (the transport and the host's tick phase are the loop's command delay,
the lockstep loop's ``command_delay_steps = 1``); a later one acts later, and the sample
it answered was older: the host reports that age.

A strategy provides a :class:`RealtimeTrial` for one trial (its plug-in's
``realtime`` attribute, :class:`RealtimeSupport`)."""

from __future__ import annotations

import gc
import os
import time
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager, suppress
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from regrasp.core.trial import TrialResult
from regrasp.experiments.realtime_wire import END, PAYLOAD_LEN, SAFE_STOP, Message, PlantLink

__all__ = [
    "SAFE_STOP_GRACE_NS",
    "Pacing",
    "RealtimeSupport",
    "RealtimeTrial",
    "SensorReleases",
    "realtime_process",
    "serve",
]

Array = npt.NDArray[np.float64]

#: After a safe stop of the host, a trial whose drives then rest runs on this long (ns)
#: for the record, then ends (throw-catch's refusal grace in the lockstep loop).
SAFE_STOP_GRACE_NS = 200_000_000


class RealtimeTrial(Protocol):
    """One trial's plant, sensors and record, stepped by :func:`serve`."""

    period_ns: int
    steps: int

    def native_config(self) -> Mapping[str, Any]:
        """The controller's config mapping (the serde form the host reads)."""
        ...

    def apply(self, command: Array | None, safe_stop: bool) -> None:
        """The newest command's payload (None: none arrived yet); ``safe_stop``: the host
        stopped safely, the drives bring the robot to rest."""
        ...

    def measure(self, k: int, t_ns: int, payload: Array) -> None:
        """The sensors at ``t_ns`` into ``payload`` (the strategy's sample layout)."""
        ...

    def record(self, k: int, t_ns: int, command: Array | None) -> None:
        """Row ``k``: ground truth at ``t_ns`` and the command in force."""
        ...

    def advance(self, t_ns: int, t_next_ns: int) -> None:
        """The physics over ``[t_ns, t_next_ns)``, the sensors due inside it sampled."""
        ...

    def finished(self) -> bool:
        """Whether the trial is over before its ``steps`` (the newest command said so)."""
        ...

    def result(self, steps: int, host: Mapping[str, Any]) -> TrialResult:
        """The judge's verdict from the first ``steps`` rows of ground truth, with the
        host's report (its controller's diagnostics)."""
        ...


@dataclass(frozen=True)
class RealtimeSupport:
    """What a plug-in gives the real-time path: the host's ``--strategy`` name, the
    module-level ``trial(params, seed)`` that builds one :class:`RealtimeTrial`, and its
    messages' payload length (f64; the host's codec's ``PAYLOAD_LEN``)."""

    strategy: str
    trial: Callable[[Any, int], RealtimeTrial]
    payload_len: int = PAYLOAD_LEN


class SensorReleases:
    """The release instants of a sensor task at ``rate_hz`` from ``offset_ns``, as
    rtloop schedules them in the lockstep loop (release ``j`` at ``offset_ns +
    floor(j * 1e15 / micro_hz)``, the rate a whole number of micro-hertz): a plant that
    steps its physics to each one and samples the sensor there gives it the lockstep
    loop's instants."""

    def __init__(self, rate_hz: float, offset_ns: int = 0) -> None:
        self._micro_hz = round(rate_hz * 1_000_000)
        if self._micro_hz <= 0:
            raise ValueError(f"rate_hz must be positive, got {rate_hz}")
        self._offset = int(offset_ns)
        self._next = 0

    def next_ns(self) -> int:
        """The next release not yet taken."""
        return self._offset + self._next * 10**15 // self._micro_hz

    def take(self) -> int:
        """The next release, taken."""
        t = self.next_ns()
        self._next += 1
        return t


@dataclass(frozen=True)
class Pacing:
    """How the plant kept to the wall clock: steps run, steps that started more than a
    period late, the worst and 99th-percentile start lag, and the host time a step's
    work (sensors, record, physics) took at the median and worst."""

    steps: int
    steps_late: int
    lag_p99_ns: int
    worst_lag_ns: int
    work_p50_ns: int
    work_max_ns: int
    safe_stop_seen: bool

    def columns(self) -> dict[str, float | int]:
        return {
            "plant_steps_late": self.steps_late,
            "plant_lag_p99_us": self.lag_p99_ns * 1e-3,
            "plant_worst_lag_us": self.worst_lag_ns * 1e-3,
            "plant_work_p50_us": self.work_p50_ns * 1e-3,
            "plant_work_max_us": self.work_max_ns * 1e-3,
        }


@contextmanager
def realtime_process(fifo: int, cpu: int | None) -> Iterator[dict[str, str]]:
    """The plant server's own scheduling for the run: no garbage collection, SCHED_FIFO at ``fifo`` (0: not
    asked; below the host's, so the controller preempts it) and pinned to ``cpu``
    (None: not pinned), each said granted or refused with the system's reason (a
    refusal leaves the process as it was: its lag then shows in :class:`Pacing`); put
    back as it was afterwards."""
    status: dict[str, str] = {}
    policy, param = os.sched_getscheduler(0), os.sched_getparam(0)
    affinity = os.sched_getaffinity(0)
    # No garbage collection pauses inside the run (a trial's objects are few and freed
    # by reference counting; the collector runs again after it).
    collecting = gc.isenabled()
    gc.disable()
    try:
        if fifo > 0:
            try:
                os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(fifo))
                status["plant_fifo"] = "granted"
            except OSError as e:
                status["plant_fifo"] = f"refused: {e.strerror}"
        if cpu is not None:
            try:
                os.sched_setaffinity(0, {cpu})
                status["plant_cpu"] = "granted"
            except OSError as e:
                status["plant_cpu"] = f"refused: {e.strerror}"
        yield status
    finally:
        if collecting:
            gc.enable()
        with suppress(OSError):
            os.sched_setscheduler(0, policy, param)
        os.sched_setaffinity(0, affinity)


def _sleep_until(deadline_ns: int) -> None:
    remaining = deadline_ns - time.monotonic_ns()
    if remaining > 0:
        time.sleep(remaining * 1e-9)


def serve(trial: RealtimeTrial, link: PlantLink, *, start_delay_ns: int = 5_000_000) -> Pacing:
    """Runs ``trial`` at wall-clock pace against the host ``link`` talks to (module
    docs), from ``start_delay_ns`` after now, until its ``steps`` or until it is
    ``finished()``; the last sample carries ``END``."""
    period, n = trial.period_ns, trial.steps
    lags = np.empty(n, dtype=np.int64)
    work = np.empty(n, dtype=np.int64)
    payload = np.zeros(link.payload_len)
    command: Array | None = None
    origin = time.monotonic_ns() + start_delay_ns
    ran = n
    for k in range(n):
        t = k * period
        due = origin + t
        _sleep_until(due)
        started = time.monotonic_ns()
        lags[k] = started - due
        newest: Message | None = link.newest_command()
        if newest is not None:
            command = newest.payload
            trial.apply(command, bool(newest.flags & SAFE_STOP))
        trial.measure(k, t, payload)
        last = k == n - 1 or trial.finished()
        link.publish(t, due, payload, END if last else 0)
        trial.record(k, t, command)
        work[k] = time.monotonic_ns() - started
        if last:
            ran = k + 1
            break
        trial.advance(t, t + period)
        work[k] = time.monotonic_ns() - started
    lags, work = lags[:ran], work[:ran]
    for _ in range(3):  # the end, again, in case the last sample is lost
        link.publish(ran * period, origin + ran * period, payload, END)
    return Pacing(
        steps=ran,
        steps_late=int(np.count_nonzero(lags > period)),
        lag_p99_ns=int(np.percentile(lags, 99)),
        worst_lag_ns=int(lags.max()),
        work_p50_ns=int(np.median(work)),
        work_max_ns=int(work.max()),
        safe_stop_seen=link.safe_stop_seen,
    )
