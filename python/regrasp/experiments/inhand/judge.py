"""The judge of an in-hand regrasp: success from ground truth only, apart from the
controller (it reads the recorded plant state, never the controller's beliefs).

Success: at the end of the trial
  * both fingers press on the cube, each with at least ``min_force``;
  * the cube has turned by 90 deg, within ``angle_tolerance_deg``;
  * it still stands on the table (not tipped: its centre within 5 mm of half its side
    above the table) inside the fingers' workspace (its centre within L1 + L2 + r + D/2
    of both finger bases, so that both can touch its faces).
  * it is at rest (spin under ``settle_rate_deg_s``, speed under ``settle_speed``).
Completion time (``completion_s``): from the start of rotating to the start of the last
stretch, at least ``settle_time`` long and lasting to the end, during which the cube is
held by both fingers at 90 deg +- tolerance, on the table and in reach: the catch is
complete, though the cube may still vibrate in the grasp (the paper reports such
vibration after its catches, which it counts complete at 0.10-0.11 s). ``settled_s`` is
the same with the cube also at rest throughout.

Failures are classed as in the paper's Fig. 2, from ground truth too (not from the
controller's phase): the cube is *let go* where both fingers' forces first stay under
``min_force`` for ``LET_GO_S`` (contacts flicker for a few ms while it spins up).
``rotating``: never let go, or let go off the table or out of reach; ``releasing``:
after it was let go it did not turn on to the catch angle (``catch_theta_obj_deg``, the
paper's 70 deg); ``catching``: it did, and was caught at the wrong angle, dropped or
knocked away. The controller's own phase is recorded beside the verdict (``phase``
series, ``release_s``), never read here.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from regrasp.core.verdict import Verdict
from regrasp.experiments.inhand.config import InHandTrial

Series = Mapping[str, npt.NDArray[np.float64]]

#: How long both fingers must stay off the cube for it to count as let go (s).
LET_GO_S = 0.01
REACH = 0.0635 + 0.0365 + 0.0085
BASES = ((0.0, 0.045), (0.0, -0.045))


def _final_stretch_start(t: npt.NDArray[np.float64], ok: npt.NDArray[np.bool_], min_length: float) -> float:
    """Start time of the stretch of ``ok`` that lasts to the end, if at least ``min_length``."""
    if not ok[-1]:
        return float("nan")
    bad = np.flatnonzero(~ok)
    start = bad[-1] + 1 if bad.size else 0
    return float(t[start]) if t[-1] - t[start] >= min_length else float("nan")


def _let_go(t: npt.NDArray[np.float64], off: npt.NDArray[np.bool_], min_length: float) -> int | None:
    """The first tick from which ``off`` holds for at least ``min_length``, if any."""
    start = None
    for k in range(len(t)):
        if not off[k]:
            start = None
            continue
        start = k if start is None else start
        if t[k] - t[start] >= min_length:
            return start
    return None


def judge(s: Series, trial: InHandTrial) -> Verdict:
    j = trial.judge
    t = s["t"]
    turned = np.degrees(s["theta"] - s["theta"][0])
    held = (s["force_left"] >= j.min_force) & (s["force_right"] >= j.min_force)
    aligned = np.abs(turned - 90.0) <= j.angle_tolerance_deg
    at_rest = (np.abs(np.degrees(s["omega"])) < j.settle_rate_deg_s) & (s["speed"] < j.settle_speed)
    on_table = np.abs(s["z"] - trial.plant_size / 2) < 0.005
    in_reach = np.ones_like(t, dtype=bool)
    for bx, by in BASES:
        in_reach &= np.hypot(s["x"] - bx, s["y"] - by) < REACH + trial.plant_size / 2
    caught = held & aligned & on_table & in_reach
    completion = _final_stretch_start(t, caught, j.settle_time)
    settled = _final_stretch_start(t, caught & at_rest, j.settle_time)
    success = bool(np.isfinite(completion) and at_rest[-1])

    failure = None
    if not success:
        off = (t >= 0.0) & (s["force_left"] < j.min_force) & (s["force_right"] < j.min_force)
        k = _let_go(t, off, LET_GO_S)
        if k is None or not (on_table[k] and in_reach[k]):
            failure = "rotating"
        elif turned[k:].max() < trial.controller.catch_theta_obj_deg:
            failure = "releasing"
        else:
            failure = "catching"
    drift = float(np.hypot(s["x"][-1] - s["x"][0], s["y"][-1] - s["y"][0]))
    return Verdict(
        success=success,
        failure=failure,
        measured={
            "completion_s": completion,
            "settled_s": settled,
            "final_angle_deg": float(turned[-1]),
            "max_angle_deg": float(turned.max()),
            "force_left_n": float(s["force_left"][-1]),
            "force_right_n": float(s["force_right"][-1]),
            "drift_m": drift,
        },
    )
