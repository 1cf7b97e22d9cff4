"""A control task's timing under a timing fault: its budget, its overrun policy and the
virtual compute time of each tick (rtloop's ``virtual_compute_ns``), for
:class:`~regrasp.experiments.lockstep.Lockstep`."""

from __future__ import annotations

from dataclasses import dataclass

from regrasp.faults.spec import TimingFault
from regrasp.rtloop import Policy

__all__ = ["TickTiming"]


@dataclass(frozen=True)
class TickTiming:
    """The control task's ``budget_ns``, ``policy`` and ``max_consecutive_overruns``
    (see :meth:`regrasp.rtloop.Loop.add_task`), and the timing fault whose span says
    which ticks compute for how long (every other tick computes in no time)."""

    budget_ns: int
    policy: Policy
    max_consecutive_overruns: int
    fault: TimingFault

    @classmethod
    def of(cls, fault: TimingFault, control_period_ns: int) -> TickTiming:
        """The timing of ``fault`` on a control task of period ``control_period_ns``."""
        budget = control_period_ns if fault.budget is None else round(fault.budget * 1e9)
        return cls(budget, fault.policy, fault.max_consecutive_overruns, fault)

    def compute_ns(self, _run: int, t_ns: int) -> int:
        """The virtual compute time of the tick released at ``t_ns``."""
        return round(self.fault.compute * 1e9) if self.fault.contains(t_ns) else 0
