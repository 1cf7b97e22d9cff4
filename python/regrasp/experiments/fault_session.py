"""One trial's faults: the wrapped sensors, the control task's timing, the ticks the
controller refused, and the metrics they add to the trial's result.

A trial builds one :class:`FaultSession` from its config's ``faults`` and its default
control timing (:class:`~regrasp.core.control_timing.ControlTiming`); with no fault
it wraps no sensor and its timing is the default one (a compute time under the budget:
the trial runs as it did before faults existed; :meth:`FaultSession.annotate` only adds
metrics its campaign's table ignores).

What a trial does on a refused tick (the controller raised one of its documented
errors, e.g. on a NaN camera frame): the plant keeps the last command for that one
period (a zero-order hold, as a drive does when a cycle brings no command) and the
controller, now in its fault phase, commands its hold from the next tick; a controller
without a fault phase (the scoop) is left as it was before the refused tick and resumes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TypeVar

import numpy as np
import numpy.typing as npt

from regrasp.core.control_timing import ControlTiming
from regrasp.core.trial import Scalar, TrialResult
from regrasp.experiments.lockstep import LockstepRun
from regrasp.faults.sensors import FaultyCamera, FaultyEncoder
from regrasp.faults.spec import Faults
from regrasp.faults.timing import TickTiming

__all__ = ["FAULT_METRICS", "FaultSession"]

#: The columns a faulted trial adds to its metrics (the fault campaign's table reads them).
FAULT_METRICS = (
    "safe_stop",
    "safe_stop_cause",
    "refused_ticks",
    "first_refusal",
    "loop_stop",
    "overruns",
    "held_ticks",
    "max_command_ratio",
    "frames_faulted",
    "readings_faulted",
)

S = TypeVar("S")


class FaultSession:
    """The faults of one trial (module docs)."""

    def __init__(self, faults: Faults, control_period_ns: int, timing: ControlTiming) -> None:
        self.faults = faults
        self.timing = TickTiming.of(timing, control_period_ns, faults.timing)
        self._camera: FaultyCamera | None = None
        self._encoder: FaultyEncoder | None = None
        self.refusals: list[tuple[int, str]] = []
        """``(t_ns, message)`` of every refused tick."""

    @property
    def active(self) -> bool:
        return self.faults.active

    def camera(self, camera: S) -> S:
        """``camera``, wrapped when a camera fault is configured."""
        if not self.faults.camera:
            return camera
        self._camera = FaultyCamera(camera, self.faults.camera)  # type: ignore[arg-type]
        return self._camera  # type: ignore[return-value]

    def encoders(self, encoder: S) -> S:
        """``encoder``, wrapped when an encoder fault is configured."""
        if not self.faults.encoders:
            return encoder
        self._encoder = FaultyEncoder(encoder, self.faults.encoders)  # type: ignore[arg-type]
        return self._encoder  # type: ignore[return-value]

    def refused(self, t_ns: int, error: Exception) -> None:
        """The controller refused the tick at ``t_ns`` with ``error``."""
        self.refusals.append((t_ns, f"{type(error).__name__}: {error}"))

    def annotate(
        self,
        result: TrialResult,
        run: LockstepRun,
        *,
        torque: npt.NDArray[np.float64],
        limit: float | Sequence[float] | npt.NDArray[np.float64],
        fault_phase: bool,
    ) -> TrialResult:
        """``result`` with the fault metrics (:data:`FAULT_METRICS`), with or without a
        fault (a campaign's table does not store them, the fault campaign's does).
        ``torque`` (ticks x motors) is what the controller commanded, ``limit`` each
        motor's limit, ``fault_phase`` whether the controller ended in its fault phase."""
        ratio = np.abs(np.asarray(torque, dtype=float)) / np.asarray(limit, dtype=float)
        cause = (
            "overruns" if run.stop == "fault" else "refused" if self.refusals else "fault phase" if fault_phase else ""
        )
        metrics: dict[str, Scalar] = {
            "safe_stop": bool(cause),
            "safe_stop_cause": cause,
            "refused_ticks": len(self.refusals),
            "first_refusal": self.refusals[0][1][:200] if self.refusals else "",
            "loop_stop": run.stop,
            "overruns": run.overruns,
            "held_ticks": run.held,
            # A NaN command counts as infinitely beyond its limit.
            "max_command_ratio": float(np.where(np.isfinite(ratio), ratio, np.inf).max()) if ratio.size else 0.0,
            "frames_faulted": self._camera.frames_faulted if self._camera else 0,
            "readings_faulted": self._encoder.readings_faulted if self._encoder else 0,
        }
        return replace(result, metrics={**result.metrics, **metrics})
