"""The one injection point of a trial's control tick: a :class:`ControlHook` that sees
what the controller was given and may replace the command it computed.

Every strategy's ``run_trial(params, seed, *, hook=None)`` builds its plant, sensors and
Rust controller as always and, with a hook,

* calls ``hook.attach(plant)`` once, after the plant is placed and before the first tick
  (the hook may read the plant's ground truth and render it between its calls, never
  change it);
* at every control tick ``k`` at loop time ``t_ns``, after the controller has computed
  its command (or refused the tick, when the trial keeps its last command), calls
  ``hook.act(k, t_ns, measurements, command)`` and sends what it returns to the
  actuators instead: ``measurements`` is the tuple of the controller's inputs of that
  tick (the update's arguments after ``t_ns``, in their order: sensor readings only),
  ``command`` the command as the trial handles it.

Everything else stays as it was: the controller keeps running on the same readings
(its phase is recorded, and a trial that ends by its phase or plan ends by the same
rule), the recorder and the judge read ground truth, and without a hook the trial is
the experiment's, byte for byte. :mod:`regrasp.envs` is the hook's user: it hands each
tick to a Gymnasium ``step`` and returns the action as the command.
"""

from __future__ import annotations

from typing import Any, Protocol

__all__ = ["ControlHook"]


class ControlHook(Protocol):
    """What a trial calls when it is given a hook (module docs)."""

    def attach(self, plant: Any) -> None:
        """The trial's plant, placed, before the first control tick."""

    def act(self, k: int, t_ns: int, measurements: tuple[Any, ...], command: Any) -> Any:
        """The command that acts from tick ``k`` (at ``t_ns``), given the controller's
        inputs ``measurements`` and its ``command`` (same type as ``command``)."""
