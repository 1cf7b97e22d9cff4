"""One episode: the experiment's own trial function, run in a worker thread with a
:class:`~regrasp.experiments.control_hook.ControlHook` that hands each control tick to
the env and waits for its action.

The hand-off is strict: at any time exactly one of the two threads runs. The worker
runs the trial (physics, sensors, the Rust controller, the recorder) up to a tick's
hook, posts the tick and blocks until the env sends the action; the env blocks while
the worker runs. So an episode is as deterministic as the trial it runs, and the env
may read (and render) the plant whenever it holds the turn. Messages to the env:

* ``Tick(k, t_ns, measurements, computed)``: the trial waits for the action of tick ``k``;
* ``Done(result)``: the trial returned (after the judge), ``result`` its TrialResult;
* ``Failed(error)``: the trial raised ``error``.

:meth:`Episode.abandon` ends a running trial early (a reset, a close): the hook raises
:class:`Abandoned`, a BaseException no trial catches, and the worker ends.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from queue import SimpleQueue
from typing import Any

from regrasp.core.trial import TrialResult
from regrasp.envs.strategy import Action, Strategy

__all__ = ["Abandoned", "Done", "Episode", "Failed", "Tick"]


class Abandoned(BaseException):
    """Raised by the hook in the worker when the env abandons the episode."""


@dataclass(frozen=True)
class Tick:
    k: int
    t_ns: int
    measurements: tuple[Any, ...]
    computed: Any


@dataclass(frozen=True)
class Done:
    result: TrialResult


@dataclass(frozen=True)
class Failed:
    error: BaseException


Message = Tick | Done | Failed
_ABANDON = object()


class Episode:
    """The trial of ``params`` and ``seed`` in a worker thread (module docs); :meth:`start`
    runs it to its first tick."""

    def __init__(self, strategy: Strategy, params: Any, seed: int) -> None:
        self.strategy = strategy
        self.params = params
        self.seed = seed
        self.plant: Any = None
        self._to_env: SimpleQueue[Message] = SimpleQueue()
        self._to_trial: SimpleQueue[object] = SimpleQueue()
        self._thread = threading.Thread(target=self._work, name=f"regrasp-{strategy.experiment}-trial", daemon=True)
        self._waiting = False  # the worker waits for an action
        self.finished = False

    # ----- the env's side ---------------------------------------------------------
    def start(self) -> Message:
        """Starts the trial; returns its first message."""
        self._thread.start()
        return self._receive()

    def send(self, action: Action) -> Message:
        """The action of the tick the trial waits on; returns the next message."""
        if not self._waiting:
            raise RuntimeError("the episode is not waiting for an action")
        self._waiting = False
        self._to_trial.put(action)
        return self._receive()

    def abandon(self, *, wait: bool = True) -> None:
        """Ends the trial where it waits (nothing when it has ended); ``wait``: until
        its thread has ended."""
        if self._waiting:
            self._waiting = False
            self._to_trial.put(_ABANDON)
        if wait and self._thread.is_alive() and self._thread is not threading.current_thread():
            self._thread.join()
        self.finished = True

    def _receive(self) -> Message:
        message = self._to_env.get()
        if isinstance(message, Tick):
            self._waiting = True
        else:
            self._thread.join()
            self.finished = True
        return message

    # ----- the worker's side: the trial and its hook --------------------------------
    def _work(self) -> None:
        try:
            result = self.strategy.run(self.params, self.seed, self)
        except Abandoned:
            return
        except BaseException as error:  # handed to the env's thread, which raises it
            self._to_env.put(Failed(error))
            return
        self._to_env.put(Done(result))

    def attach(self, plant: Any) -> None:
        self.plant = plant

    def act(self, k: int, t_ns: int, measurements: tuple[Any, ...], command: Any) -> Any:
        self._to_env.put(Tick(k, t_ns, measurements, command))
        action = self._to_trial.get()
        if action is _ABANDON:
            raise Abandoned
        return self.strategy.command(action, command)  # type: ignore[arg-type]
