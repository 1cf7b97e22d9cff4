"""The throw-and-catch judge's tolerance, swept: how much "refinement converges" and "success
after convergence" rest on the 4 mm / 2.5 deg choice.

The refinement never reads the judge (it aims from the camera's vision errors,
:mod:`.vision`), so one campaign serves every tolerance: each stored throw is judged again
from its recorded ground truth (``held`` and the grasp error after the catch, x, z and
pitch in the gripper frame) at each tolerance pair, without running it again.

Convergence is that of the residual, not one lucky catch: the refinement has converged at
iteration ``i`` (1-based) when the *throw error* of throws ``i, i+1, ..., i+k-1`` is
within the tolerance (``k = CONSECUTIVE``, 3). The throw error is the flight error the
judge records (``flight_err_*``: where the object is, relative to the gripper, at the
apex of its free flight, against where the desired grasp change puts it): the error the refinement
drives to zero, whether or not the catch then held. A sequence with fewer than ``k``
throws left cannot converge there; one that never does gives None.

"Without refinement" is the same rule on the baseline throws (no residual, randomised
grasps): the iteration at which ``k`` consecutive unrefined throws happen to be within
tolerance, and their success rate at that tolerance.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from regrasp.campaign import StoredTrial
from regrasp.statistics import wilson_interval

__all__ = [
    "ANGLE_TOLERANCES_DEG",
    "CONSECUTIVE",
    "POSITION_TOLERANCES_M",
    "converged_at",
    "over_seeds",
    "sweep",
    "within",
]

POSITION_TOLERANCES_M = (0.002, 0.003, 0.004, 0.006)
ANGLE_TOLERANCES_DEG = (1.5, 2.5, 4.0)
CONSECUTIVE = 3
"""k: consecutive throws within tolerance that make the refinement converged."""


def _value(row: Mapping[str, Any], key: str) -> float:
    v = row.get(key, math.nan)
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def within(row: Mapping[str, Any], prefix: str, position_m: float, angle_deg: float) -> bool:
    """Whether ``row``'s error ``prefix`` (``grasp_err`` or ``flight_err``) is within the
    tolerances along x and z and about the jaw axis (NaN: not within)."""
    ex, ez, ep = (_value(row, f"{prefix}_{axis}") for axis in ("x", "z", "pitch_deg"))
    return abs(ex) <= position_m and abs(ez) <= position_m and abs(ep) <= angle_deg


def success_at(row: Mapping[str, Any], position_m: float, angle_deg: float) -> bool:
    """The judge's verdict at these tolerances from the stored ground truth: the object held
    at the end and its grasp error within them."""
    held = str(row.get("held", "")).lower() in ("true", "1", "1.0")
    return held and within(row, "grasp_err", position_m, angle_deg)


def converged_at(ok: Sequence[bool], k: int = CONSECUTIVE) -> int | None:
    """The first iteration (1-based) that starts ``k`` consecutive ``True`` in ``ok``, or None."""
    if k < 1:
        raise ValueError(f"k must be >= 1, got {k}")
    run = 0
    for i, good in enumerate(ok):
        run = run + 1 if good else 0
        if run == k:
            return i - k + 2
    return None


def sweep(
    trials: Sequence[StoredTrial],
    objects: Sequence[str],
    *,
    positions_m: Sequence[float] = POSITION_TOLERANCES_M,
    angles_deg: Sequence[float] = ANGLE_TOLERANCES_DEG,
    k: int = CONSECUTIVE,
) -> list[dict[str, Any]]:
    """One row per (object, position tolerance, angle tolerance): convergence iteration and
    success after it, with refinement (refine / evaluate stages) and without (baseline)."""
    out = []
    for name in objects:
        mine = sorted((t for t in trials if t.row["object"] == name), key=lambda t: t.index)
        stage = {s: [t.row for t in mine if t.row["stage"] == s] for s in ("refine", "evaluate", "baseline")}
        for pos in positions_m:
            for ang in angles_deg:
                evaluate = [success_at(r, pos, ang) for r in stage["evaluate"]]
                baseline = [success_at(r, pos, ang) for r in stage["baseline"]]
                out.append(
                    {
                        "object": name,
                        "position_tolerance_m": pos,
                        "angle_tolerance_deg": ang,
                        "k": k,
                        "converged_at": converged_at([within(r, "flight_err", pos, ang) for r in stage["refine"]], k),
                        "refine_throws": len(stage["refine"]),
                        "successes_after": sum(evaluate),
                        "trials_after": len(evaluate),
                        "converged_at_without_refinement": converged_at(
                            [within(r, "flight_err", pos, ang) for r in stage["baseline"]], k
                        ),
                        "successes_without_refinement": sum(baseline),
                        "trials_without_refinement": len(baseline),
                    }
                )
    return out


def over_seeds(summaries: Mapping[int, Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The sweep of a multi-seed run: per object and tolerance pair, the iteration of
    convergence on each seed (refined and without refinement; None where it never
    converged) and the successes after convergence and without refinement pooled over
    the seeds, with their 95 % Wilson intervals. ``summaries``: seed -> the seed's
    ``summary.json``, each with its ``tolerance_sweep``."""
    seeds = sorted(summaries)
    keyed: dict[tuple[str, float, float], list[Mapping[str, Any]]] = {}
    for seed in seeds:
        for row in summaries[seed]["tolerance_sweep"]["rows"]:
            key = (row["object"], row["position_tolerance_m"], row["angle_tolerance_deg"])
            keyed.setdefault(key, []).append(row)
    out = []
    for (obj, position, angle), rows in keyed.items():
        if len(rows) != len(seeds):
            raise ValueError(f"tolerance row {obj} {position} m {angle} deg is missing on some seeds")
        pooled: dict[str, Any] = {
            "object": obj,
            "position_tolerance_m": position,
            "angle_tolerance_deg": angle,
            "converged_at": [r["converged_at"] for r in rows],
            "converged_at_without_refinement": [r["converged_at_without_refinement"] for r in rows],
        }
        for name in ("after", "without_refinement"):
            successes = sum(int(r[f"successes_{name}"]) for r in rows)
            trials = sum(int(r[f"trials_{name}"]) for r in rows)
            pooled[name] = {"successes": successes, "trials": trials, "ci95": wilson_interval(successes, trials)}
        out.append(pooled)
    return out
