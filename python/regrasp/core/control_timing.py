"""The timing every control task runs with by default: a compute budget, libfranka's
overrun rule and a virtual compute time per tick.

A real control loop has a deadline: its command must be ready for the next bus cycle,
one control period after the tick read its sensors (when
:class:`~regrasp.experiments.actuation.CommandDelay` has it act). So the budget of one
tick is the control period (``budget`` overrides it), an overrun holds the previous
command, and ``max_consecutive_overruns`` overruns in a row make a safe stop (policy
``fault``, libfranka's rule of 20 missed cycles). Each tick computes for ``compute``
seconds of the loop's simulated clock (rtloop's ``virtual_compute_ns``): the criterion
median of the experiment's controller tick on a development machine, declared in its
calibration. A compute time under the budget changes nothing in a result; the
``[faults.timing]`` table of a config overrides this timing in its span.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from regrasp.core.calibration import Calibrated
from regrasp.core.config_errors import StrictModel

__all__ = ["ControlTiming", "control_timing_field", "declared_compute", "periods_field"]


class ControlTiming(StrictModel):
    """A control task's default timing (module docs)."""

    compute: float = Field(
        ge=0.0, le=1.0, allow_inf_nan=False, description="virtual compute time of every tick (s): its bench median"
    )
    budget: float | None = Field(
        default=None,
        gt=0.0,
        le=1.0,
        allow_inf_nan=False,
        description="compute budget of a tick (s); default: the period",
    )
    policy: Literal["record", "hold", "skip", "fault"] = Field(
        default="fault", description="rtloop's overrun policy (fault: hold, then a safe stop)"
    )
    max_consecutive_overruns: int = Field(default=20, ge=1, le=1_000_000, description="libfranka's 20")

    def budget_ns(self, control_period_ns: int) -> int:
        """The budget of one tick of a task of period ``control_period_ns``."""
        return control_period_ns if self.budget is None else round(self.budget * 1e9)


def declared_compute(compute: float, bench: str) -> Calibrated:
    """The calibration entry of an experiment's default tick compute time ``compute`` (s),
    the criterion median of ``bench`` (``file: bench name``)."""
    return Calibrated(
        "control_timing.compute",
        compute,
        "s",
        "physical",
        f"criterion median of {bench}, run once on 2026-12-16 on a shared 2-core x86-64 VM; budget: the control "
        "period, overrun policy fault (a safe stop after 20 in a row, libfranka's rule)",
    )


def control_timing_field(compute: float) -> Any:
    """The ``control_timing`` field of an experiment's config: on by default, with the
    virtual compute time ``compute`` (s) of the strategy's tick (its bench median)."""
    return Field(
        default_factory=lambda: ControlTiming(compute=compute),
        description="the control task's budget, overrun rule and compute time per tick (on by default)",
    )


def periods_field(description: str) -> Any:
    """A delay of a realistic loop in control periods: 1 by default (a reading of the
    previous bus cycle, a command written at the next), 0 ideal, at most 20."""
    return Field(default=1, ge=0, le=20, description=description)
