"""The judge of a spin or gaiting trial, from the plant's ground truth only (the disk's
angle and rate, the tips' contacts), never from the controller's phases or estimates.

* ``final_deg``: the disk's rotation from its initial angle at the end of the trial;
* ``time_s``: the time of completion, from the start of the move (t = 0, fingers open)
  until the disk comes to rest for good (``|omega|`` below :data:`REST_RATE` from then
  to the end);
* ``held``: at the end both fingertips touch the disk and it is at rest;
* success: held, and the final angle within ``tolerance`` of the target.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from regrasp.core.verdict import Verdict

__all__ = ["REST_RATE", "judge"]

Array = npt.NDArray[np.float64]
REST_RATE = 0.02
"""|omega| below this (rad/s, about 1 deg/s) is at rest."""


def judge(
    t: Array, rotation: Array, rate: Array, touching: tuple[bool, bool], target: float, tolerance: float
) -> Verdict:
    """The verdict of one trial from its ground-truth series (rad, rad/s) and the
    contacts at its end; ``target`` and ``tolerance`` in rad."""
    moving = np.abs(rate) >= REST_RATE
    at_rest_end = bool(len(rate)) and not moving[-1]
    if at_rest_end and moving.any():
        last = int(np.nonzero(moving)[0][-1])
        time_s = float(t[min(last + 1, len(t) - 1)])
    else:
        time_s = math.nan
    final = float(rotation[-1]) if len(rotation) else math.nan
    error = final - target
    held = bool(all(touching) and at_rest_end)
    if not at_rest_end:
        failure: str | None = "not_stopped"
    elif not held:
        failure = "not_held"
    elif abs(error) > tolerance:
        failure = "off_target"
    else:
        failure = None
    measured = {
        "final_deg": math.degrees(final),
        "error_deg": math.degrees(error),
        "time_s": time_s,
        "held": held,
        "peak_rate": float(np.max(np.abs(rate))) if len(rate) else 0.0,
    }
    return Verdict(success=failure is None, failure=failure, measured=measured)
