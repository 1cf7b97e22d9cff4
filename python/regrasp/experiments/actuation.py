"""When a command acts: the one actuation delay every trial applies.

A real controller reads its sensors at a tick, computes, and its command reaches the
drives at a later bus cycle: on a 1 kHz EtherCAT- or Dynamixel-style bus, the next one.
:class:`CommandDelay` models that as a whole number of control periods: the command
computed at tick ``k`` is written into the plant at tick ``k + ticks`` (and held, as the
lockstep driver's zero-order hold does, until the next one replaces it). Until the first
command has come through, the plant holds ``initial`` (what the drives had before the
controller started: zero torque, or the plant's own hold command).

With ``ticks = 1`` and encoders read one period late, a command acts two control periods
after the joint angles it came from were sampled; ``ticks = 0`` is the ideal of a command
that acts at the instant of its measurement (the lockstep driver's behaviour without it).
"""

from __future__ import annotations

from collections import deque
from typing import Generic, TypeVar

__all__ = ["CommandDelay"]

C = TypeVar("C")


class CommandDelay(Generic[C]):
    """A command line of ``ticks`` control periods (module docs).

    Args:
        ticks: control periods between computing a command and its acting (>= 0).
        initial: what the plant holds until the first command comes through.
    """

    def __init__(self, ticks: int, initial: C) -> None:
        if isinstance(ticks, bool) or not isinstance(ticks, int) or ticks < 0:
            raise ValueError(f"command delay ticks must be an int >= 0, got {ticks!r}")
        self.ticks = ticks
        self._line: deque[C] = deque([initial] * ticks)

    def push(self, command: C) -> C:
        """Queues the command computed at this tick; returns the one to write into the
        plant now (computed ``ticks`` ticks ago, or ``initial``)."""
        if self.ticks == 0:
            return command
        self._line.append(command)
        return self._line.popleft()
