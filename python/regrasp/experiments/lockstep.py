"""The lockstep driver every trial runs on: plant <-> sensors <-> controller on a
:class:`regrasp.rtloop.Loop` in sim mode, with one :class:`Recorder`.

A trial builds its plant, its sensors and its controller, and hands the driver

* ``advance(t_prev_ns, t_ns)``: steps the plant's physics over ``[t_prev_ns, t_ns)``
  holding the last command (a zero-order hold);
* sensor tasks (:meth:`Lockstep.add_sensor`): ``sample(t_ns)`` at the sensor's own rate
  and phase, e.g. a camera exposing a frame;
* the control tick (:meth:`Lockstep.run`): ``control(k, t_ns)`` at the control period.

Order at one instant ``t`` (the loop's rule, fixed here):

1. ``advance(t_prev, t)``: the plant reaches ``t`` (``t_prev == t`` at the first instant);
2. the sensor tasks due at ``t``, in the order they were added: they read the plant's
   ground truth at ``t`` and queue measurements (visible after their latency);
3. the control tick, if due at ``t``: the controller reads the measurements visible at
   ``t`` (encoders read then, the newest camera estimate whose latency has passed) and
   computes its command, which the trial hands to its actuator (:meth:`Lockstep.actuator`);
   the trial records row ``k`` of the recorder.

When commands act: a command written at tick ``t`` acts on the plant from ``t`` until
the next tick's command replaces it (the physics of ``[t, t + period)`` runs with it);
a trial that models the bus's transfer delays its commands by whole control periods
(the actuator's ``delay_ticks``, a :class:`regrasp.experiments.actuation.CommandDelay`).
What the controller may see: only what its sensors deliver (``regrasp.sensors``), never
the plant's state; the recorder and the judge read ground truth, the controller never
reads the recorder.

Timing (:class:`~regrasp.faults.timing.TickTiming`): every trial's control task runs with
a compute budget (its control period by default), the overrun policy ``fault`` with
libfranka's rule (20 overruns in a row make a safe stop) and a virtual compute time per
tick (the criterion median of its controller's tick), from the experiment's
``control_timing`` (:mod:`regrasp.core.control_timing`), overridden in its span by
``[faults.timing]``. Its commands then go through the loop: a trial writes them with the
writer :meth:`Lockstep.actuator` gives, the tick publishes it, and the plant receives the
command the loop published (the late one dropped under ``hold``/``fault``) before the
physics that follows the tick; 20 overruns in a row under ``fault`` make the loop's safe
stop, which ends the run (:attr:`LockstepRun.stop` ``== "fault"``). The command of the
tick that ends the run (``control`` returned True) is written too, unless it overran.
Without timing (``timing=None``: tests only) the writer is the trial's own.

When a command acts, with timing (the rule): the virtual compute time decides only
whether a tick overran, never when its command acts. A tick that computes within its
budget publishes its command at its own instant ``t`` (rtloop charges the compute time
to the simulated processor, but the plant is advanced to each release instant), and the
one period a real loop's command takes to reach the drives is the actuator's
``delay_ticks`` (:class:`~regrasp.experiments.actuation.CommandDelay`) alone: a compute
time within the budget is part of that period (the command is ready for the next bus
cycle), so it is not counted twice. The delay line comes *after* the loop's publication:
at every tick the command the loop published (the tick's own, or under ``hold``/``fault``
after an overrun the previous one, held) enters the line, and the one that comes out
acts over ``[t, t + period)``. So the command computed at tick ``k`` acts from tick
``k + delay_ticks`` when it was in time; when tick ``k`` overran, it never acts and the
command of tick ``k - 1`` acts one period longer, as a drive that misses a cycle holds
its last command.

The native path (:meth:`Lockstep.run_kernel`): the same loop, the same order and the
same timing rule, with the control tick a :class:`regrasp._native.TickKernel` (the
encoders' sensor bank with their noise drawn before the run, the camera's delay line
read, the Rust controller's update, the command through the publication and the delay
line into MuJoCo's ``ctrl``, the record's row: one native call a tick, no Python) and
the plant MuJoCo stepped from Rust (:func:`regrasp.plants.physics.native_stepper`).
The tick's command is sent into the delay line when the loop has judged the tick,
rather than at the next instant's ``advance``: no physics runs in between, so the plant
receives the same command before the same physics. Sensor tasks stay Python callables at
their own rates.

A trial runs the native path only where nothing watches its ticks from Python: without
a hook, a per-tick callback or sensor faults, and outside :func:`python_tick` (a
caller that watches every tick in Python, a video's re-run, asks for the Python tick
with it; :func:`native_tick_allowed` says whether it may run natively).

``control`` returns True to end the trial after this instant. The driver counts the
ticks, and measures the host time spent in physics (:func:`regrasp.plants.physics.step`)
during the run (:attr:`LockstepRun.physics_ns`, never part of a result).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from regrasp import _native, rtloop
from regrasp.experiments.actuation import CommandDelay
from regrasp.plants.physics import count, physics_ns

if TYPE_CHECKING:
    from regrasp.faults.timing import TickTiming

__all__ = ["Lockstep", "LockstepRun", "Recorder", "native_tick_allowed", "python_tick"]

Array = npt.NDArray[np.float64]
Advance = Callable[[int, int], None]
"""``advance(t_prev_ns, t_ns)``: steps the plant to ``t_ns``."""
Control = Callable[[int, int], bool]
"""``control(k, t_ns) -> stop``: control tick ``k`` (0, 1, ...) at ``t_ns``."""
Sample = Callable[[int], object]
"""``sample(t_ns)``: a sensor's sample at its release instant."""


_PYTHON_TICK: ContextVar[bool] = ContextVar("python_tick", default=False)


@contextmanager
def python_tick() -> Iterator[None]:
    """While inside, trials run their control tick in Python (module docs): for a caller
    that watches every tick through :meth:`Lockstep.run` or the Python physics step."""
    token = _PYTHON_TICK.set(True)
    try:
        yield
    finally:
        _PYTHON_TICK.reset(token)


def native_tick_allowed() -> bool:
    """Whether a trial may run the native tick here (outside :func:`python_tick`)."""
    return not _PYTHON_TICK.get()


class Recorder:
    """Per-tick series of one trial, preallocated: ``capacity`` rows of one float each
    per name, NaN until written. A trial writes row ``k`` of tick ``k`` (:attr:`rows`,
    or a whole row at once with :meth:`write`); :meth:`series` gives the first ``n``
    rows as one contiguous array per name."""

    def __init__(self, names: Sequence[str], capacity: int) -> None:
        if len(set(names)) != len(names):
            raise ValueError(f"series names must be unique, got {list(names)}")
        if capacity < 1:
            raise ValueError(f"capacity must be >= 1, got {capacity}")
        self.names = tuple(names)
        self.rows: Array = np.full((capacity, len(self.names)), np.nan)
        self._index = {name: i for i, name in enumerate(self.names)}

    @property
    def capacity(self) -> int:
        return int(self.rows.shape[0])

    def column(self, name: str) -> int:
        """The column of series ``name``."""
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"no series named {name!r}; series: {list(self.names)}") from None

    def columns(self, first: str, count: int) -> slice:
        """The ``count`` adjacent columns from series ``first`` (a vector's components)."""
        start = self.column(first)
        if start + count > len(self.names):
            raise ValueError(f"{count} columns from {first!r} run past the last series")
        return slice(start, start + count)

    def write(self, k: int, values: Sequence[float] | Array) -> None:
        """Row ``k``: one value per series, in the order of :attr:`names`."""
        self.rows[k] = values

    def series(self, n: int) -> dict[str, Array]:
        """The first ``n`` rows, one array per series."""
        if not 0 <= n <= self.capacity:
            raise ValueError(f"n must be in [0, {self.capacity}], got {n}")
        block = np.ascontiguousarray(self.rows[:n].T)
        return {name: block[i] for i, name in enumerate(self.names)}


@dataclass(frozen=True)
class LockstepRun:
    """What a run of the driver did: ``ticks`` control ticks, ending at loop time
    ``end_ns``, ``stop`` as the loop reports it; ``physics_ns`` of host time in physics;
    with a timing fault, the control task's ``overruns`` and ``held`` commands."""

    ticks: int
    end_ns: int
    stop: str
    physics_ns: int
    overruns: int = 0
    held: int = 0


@dataclass(frozen=True)
class _Sensor:
    name: str
    sample: Sample
    rate_hz: float | None
    period_ns: int | None
    offset_ns: int


class Lockstep:
    """One trial's loop (module docs): ``advance`` steps the plant, sensors sample at
    their rates, ``control`` runs every ``control_period_ns``."""

    def __init__(self, advance: Advance, *, control_period_ns: int, timing: TickTiming | None = None) -> None:
        if isinstance(control_period_ns, bool) or not isinstance(control_period_ns, int) or control_period_ns <= 0:
            raise ValueError(f"control_period_ns must be an int > 0, got {control_period_ns!r}")
        self._advance = advance
        self.control_period_ns = control_period_ns
        self._sensors: list[_Sensor] = []
        self.timing = timing
        self._write: Callable[..., object] | None = None
        self._pending: tuple[Any, ...] | None = None
        self._line: CommandDelay[tuple[Any, ...] | None] = CommandDelay(0, None)

    def actuator(self, write: Callable[..., object], *, delay_ticks: int = 0) -> Callable[..., None]:
        """The writer of the control tick's command (its arguments are ``write``'s). With
        timing, it hands the command to the loop, and ``write`` gets the command the loop
        publishes (or holds), ``delay_ticks`` control periods later
        (:class:`~regrasp.experiments.actuation.CommandDelay`: the bus's transfer), before
        the physics of that instant (module docs); until the first command comes through
        the plant keeps what it held. Without timing: ``write`` itself, through the same
        delay."""
        self._line = CommandDelay(delay_ticks, None)
        if self.timing is None:
            if delay_ticks == 0:
                return write  # type: ignore[return-value]
            line = self._line

            def delayed(*command: Any) -> None:
                out = line.push(command)
                if out is not None:
                    write(*out)

            return delayed
        self._write = write

        def pend(*command: Any) -> None:
            self._pending = command

        return pend

    def _send(self, command: tuple[Any, ...] | None) -> None:
        """``command`` (the loop's published one, None before the first) into the delay
        line; the plant gets the one that comes out."""
        out = self._line.push(command)
        if out is not None and self._write is not None:
            self._write(*out)

    def add_sensor(
        self,
        name: str,
        sample: Sample,
        *,
        rate_hz: float | None = None,
        period_ns: int | None = None,
        offset_ns: int = 0,
    ) -> None:
        """A sensor task: ``sample(t_ns)`` at ``rate_hz`` (or every ``period_ns``) from
        ``offset_ns``, before the control tick at equal instants."""
        if name == "control" or any(s.name == name for s in self._sensors):
            raise ValueError(f"a task named {name!r} exists already")
        if (rate_hz is None) == (period_ns is None):
            raise ValueError(f"sensor {name!r}: give exactly one of rate_hz and period_ns")
        self._sensors.append(_Sensor(name, sample, rate_hz, period_ns, offset_ns))

    def add_event(self, name: str, action: Callable[[], object], at_ns: int) -> None:
        """``action()`` once, at loop time ``at_ns`` (>= 0), as a sensor task of that
        instant: after the plant reached it and before the control tick, so it acts on the
        physics that follows (a fixture that lets go, say)."""
        if isinstance(at_ns, bool) or not isinstance(at_ns, int) or at_ns < 0:
            raise ValueError(f"event {name!r}: at_ns must be an int >= 0, got {at_ns!r}")
        done = [False]

        def once(_t_ns: int) -> None:
            if not done[0]:
                done[0] = True
                action()

        # One instant: the next would come three days of loop time later (and is skipped).
        self.add_sensor(name, once, period_ns=2**48, offset_ns=at_ns)

    def run(self, control: Control, duration_ns: int) -> LockstepRun:
        """Runs the loop over ``[0, duration_ns)`` or until ``control`` returns True."""
        loop = self._loop_with_sensors()
        ticks = [0]
        last: list[tuple[int, tuple[Any, ...] | None]] = []

        def tick(t_ns: int, _period_ns: int) -> object:
            k = ticks[0]
            ticks[0] = k + 1
            self._pending = None
            if control(k, t_ns):
                last.append((t_ns, self._pending))
                raise rtloop.StopLoop
            return self._pending  # the command the loop publishes (or drops, when late)

        timing = self.timing
        if timing is None:
            loop.add_task("control", callback=tick, period_ns=self.control_period_ns, order=1)
            advance = self._advance
        else:
            _add_timed_control(loop, tick, self.control_period_ns, timing)
            advance = self._published_then(self._advance, loop, ticks)
        start = physics_ns()
        result = loop.run(duration_ns, plant=advance)
        spent = physics_ns() - start
        if timing is not None and last:
            # The tick that ended the run raised StopLoop, so the loop never published
            # its command: a real loop would still send it, unless it came too late.
            t_last, command = last[0]
            late = timing.compute_ns(ticks[0] - 1, t_last) > timing.budget_ns
            held = late and timing.policy in ("hold", "fault")
            self._send(loop.command("control") if held or command is None else command)  # type: ignore[arg-type]
        if timing is None:
            return LockstepRun(ticks[0], int(result["end_ns"]), str(result["stop"]), spent)
        control_stats = loop.stats()["tasks"]["control"]
        return LockstepRun(
            ticks[0],
            int(result["end_ns"]),
            str(result["stop"]),
            spent,
            overruns=int(control_stats["overruns"]),
            held=int(control_stats["held"]),
        )

    def run_kernel(self, kernel: Any, stepper: Any, duration_ns: int) -> LockstepRun:
        """Runs the loop over ``[0, duration_ns)`` with the native control tick ``kernel``
        (a :class:`regrasp._native.TickKernel`, which owns the actuation and its delay
        line: :meth:`actuator` is not used) and the native plant ``stepper`` (a
        :class:`regrasp._native.MjStepper`; or, for a plant that must be watched between
        its physics steps, the Python ``advance`` of the trial, which then steps the
        commands the kernel wrote), until the kernel's stop rule ends it (module docs).
        Needs a timing."""
        timing = self.timing
        if timing is None:
            raise ValueError("the native tick needs a timing (a TickTiming)")
        loop = self._loop_with_sensors()
        _add_timed_control(loop, kernel, self.control_period_ns, timing)
        start = physics_ns()
        result = loop.run(duration_ns, plant=stepper)
        if isinstance(stepper, _native.MjStepper):
            count(stepper.physics_ns)  # (a Python advance counts its own steps)
        spent = physics_ns() - start
        control_stats = loop.stats()["tasks"]["control"]
        return LockstepRun(
            int(kernel.ticks),
            int(result["end_ns"]),
            str(result["stop"]),
            spent,
            overruns=int(control_stats["overruns"]),
            held=int(control_stats["held"]),
        )

    def _loop_with_sensors(self) -> rtloop.Loop:
        """A sim loop with the sensor tasks added (order 0: before the control tick)."""
        loop = rtloop.Loop("sim", measure_host_compute=False)
        for sensor in self._sensors:
            sample = sensor.sample

            def task(t_ns: int, _period_ns: int, sample: Sample = sample) -> None:
                sample(t_ns)

            loop.add_task(
                sensor.name,
                callback=task,
                rate_hz=sensor.rate_hz,
                period_ns=sensor.period_ns,
                offset_ns=sensor.offset_ns,
                order=0,
            )
        return loop

    def _published_then(self, advance: Advance, loop: rtloop.Loop, ticks: list[int]) -> Advance:
        """``advance`` after sending the command the loop published (or held) at the
        last tick, once per tick (the delay line moves on by one period each tick)."""
        if self._write is None:
            raise RuntimeError("a Lockstep with timing needs the trial to write its commands with actuator()")
        sent = [0]

        def plant(t_prev_ns: int, t_ns: int) -> None:
            if ticks[0] != sent[0]:
                sent[0] = ticks[0]
                self._send(loop.command("control"))  # type: ignore[arg-type]
            advance(t_prev_ns, t_ns)

        return plant


def _add_timed_control(loop: rtloop.Loop, callback: Any, period_ns: int, timing: TickTiming) -> None:
    """The control task (order 1: after the sensors) with the trial's budget, overrun
    policy and virtual compute time: one rule for the Python and the native tick."""
    loop.add_task(
        "control",
        callback=callback,
        period_ns=period_ns,
        order=1,
        budget_ns=timing.budget_ns,
        policy=timing.policy,
        max_consecutive_overruns=timing.max_consecutive_overruns,
        virtual_compute_ns=timing.virtual_compute,
    )
