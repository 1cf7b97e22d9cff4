"""A control task's timing: its budget, its overrun policy and the virtual compute time
of each tick (rtloop's ``virtual_compute_ns``), for
:class:`~regrasp.experiments.lockstep.Lockstep`: the experiment's default
(:class:`~regrasp.core.control_timing.ControlTiming`), overridden in its span by a
``[faults.timing]`` fault."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from regrasp.core.control_timing import ControlTiming
from regrasp.faults.spec import TimingFault
from regrasp.rtloop import Policy

__all__ = ["TickTiming"]


@dataclass(frozen=True)
class TickTiming:
    """The control task's ``budget_ns``, ``policy`` and ``max_consecutive_overruns``
    (see :meth:`regrasp.rtloop.Loop.add_task`); every tick computes for
    ``tick_compute_ns``, but those released in the span of ``fault`` (if any) for the
    fault's compute time."""

    budget_ns: int
    policy: Policy
    max_consecutive_overruns: int
    tick_compute_ns: int
    fault: TimingFault | None = None

    @classmethod
    def of(cls, default: ControlTiming, control_period_ns: int, fault: TimingFault | None = None) -> TickTiming:
        """The timing of a control task of period ``control_period_ns``: ``default``,
        with ``fault``'s budget and policy when a timing fault is configured."""
        compute_ns = round(default.compute * 1e9)
        if fault is None:
            budget = default.budget_ns(control_period_ns)
            return cls(budget, default.policy, default.max_consecutive_overruns, compute_ns)
        budget = default.budget_ns(control_period_ns) if fault.budget is None else round(fault.budget * 1e9)
        return cls(budget, fault.policy, fault.max_consecutive_overruns, compute_ns, fault)

    @property
    def virtual_compute(self) -> int | Callable[[int, int], int]:
        """What :meth:`regrasp.rtloop.Loop.add_task` takes as ``virtual_compute_ns``: the
        tick's compute time, or a function of the tick when a fault changes it."""
        return self.tick_compute_ns if self.fault is None else self.compute_ns

    def compute_ns(self, _run: int, t_ns: int) -> int:
        """The virtual compute time of the tick released at ``t_ns``."""
        if self.fault is not None and self.fault.contains(t_ns):
            return round(self.fault.compute * 1e9)
        return self.tick_compute_ns
