"""The campaign of ``regrasp run fourfinger``: the lift of section 5.3, the two headline
regrasps from fingers {1, 2, 4} to {1, 2, 3} (instantaneous at the switch, smooth over
[t0, tf]), and ``repetitions`` randomised trials of each transition and mode.

The transitions: "there are four pairs of combination in order to transit from the
stable three-fingered grasping state to the stable three-fingered grasping state via
four-fingered grasping state" (section 5.2). Every grasp holds the thumb (the only
finger that opposes the others), so the three-finger grasps are {1,2,3}, {1,2,4} and
{1,3,4}; the four run here are the paper's pair (A) {1,2,4} -> (B) {1,2,3} of sections
5.2-5.3, its reverse {1,2,3} -> {1,2,4}, and the two that hand over to {1,3,4}:
{1,2,4} -> {1,3,4} (the index hands to the middle finger) and {1,2,3} -> {1,3,4}
(the index hands to the ring finger). Together they hand the grasp to and from every
finger. The plant's contacts are not in one plane (see the plant's docs), so all four
keep every force inside its friction cone at h_g = 1.5 N; the controller still refuses
a grasp outside its cone before the trial runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from regrasp.campaign import StoredTrial, TrialSpec
from regrasp.core.seeds import trial_seed
from regrasp.experiments.fourfinger.config import FourFingerConfig, Mode
from regrasp.experiments.fourfinger.trial import FourFingerTrial
from regrasp.statistics import wilson_interval

PAPER = "Regrasping Control by Multi-fingered Robot Hand"
KEY_COLUMNS = ("kind", "from", "to", "mode", "randomised", "seed")
METRIC_COLUMNS = (
    "mass",
    "friction",
    "object_displacement_mm",
    "object_rotation_deg",
    "slip_thumb_mm",
    "slip_index_mm",
    "slip_middle_mm",
    "slip_ring_mm",
    "max_friction_angle_rad",
    "lift_error_mm",
    "grasp_force_vibration_rms_n",
)
Fingers = tuple[int, int, int]
TRANSITIONS: tuple[tuple[Fingers, Fingers], ...] = (
    ((0, 1, 3), (0, 1, 2)),
    ((0, 1, 2), (0, 1, 3)),
    ((0, 1, 3), (0, 2, 3)),
    ((0, 1, 2), (0, 2, 3)),
)
MODES: tuple[Mode, ...] = ("instantaneous", "smooth")


def name(fingers: Sequence[int]) -> str:
    return "".join(str(f + 1) for f in fingers)


def plan(config: FourFingerConfig) -> list[FourFingerTrial]:
    """The trials in campaign order: the lift, the two headline regrasps, then the
    randomised repetitions."""
    out = [FourFingerTrial.of(config, "hold")]
    out += [FourFingerTrial.of(config, m) for m in MODES]
    for initial, final in TRANSITIONS:
        for mode in MODES:
            out += [FourFingerTrial.of(config, mode, initial, final, True) for _ in range(config.repetitions)]
    return out


def specs(config: FourFingerConfig) -> list[TrialSpec]:
    out = []
    for i, p in enumerate(plan(config)):
        seed = trial_seed(config.seed, i)
        key = {
            "kind": "lift" if p.lift else "regrasp",
            "from": name(p.initial),
            "to": name(p.final),
            "mode": p.mode,
            "randomised": p.randomise,
            "seed": seed,
        }
        out.append(TrialSpec(index=i, key=key, params=p, seed=seed))
    return out


def _max(values: Sequence[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return max(finite) if finite else math.nan


def summarize(config: FourFingerConfig, trials: Sequence[StoredTrial]) -> dict[str, Any]:
    """``summary.json``: ``lift``, ``transitions`` (one entry per transition and mode, over
    the randomised repetitions) and ``headline`` (the two unrandomised regrasps)."""
    rows = [t.row for t in trials]
    lift = [r for r in rows if r["kind"] == "lift"]
    out: dict[str, Any] = {"paper": PAPER}
    if lift:
        r = lift[0]
        out["lift"] = {
            "max_friction_angle_rad": _number(r["max_friction_angle_rad"]),
            "friction_limit_rad": math.atan(config.object.friction),
            "lift_error_mm": _number(r["lift_error_mm"]),
            "held": bool(trials[[t.row for t in trials].index(r)].success),
        }
    headline: dict[str, Any] = {}
    for r, t in zip(rows, trials):
        if r["kind"] == "regrasp" and not r["randomised"]:
            headline[str(r["mode"])] = {
                "from": str(r["from"]),
                "to": str(r["to"]),
                "held": t.success,
                "grasp_force_vibration_rms_n": _number(r["grasp_force_vibration_rms_n"]),
                "object_displacement_mm": _number(r["object_displacement_mm"]),
                "object_rotation_deg": _number(r["object_rotation_deg"]),
                "max_friction_angle_rad": _number(r["max_friction_angle_rad"]),
            }
    if len(headline) == 2:
        # A trial that raised before it ran (a grasp outside its cone) has no figures.
        inst, smooth = (headline[m]["grasp_force_vibration_rms_n"] for m in MODES)
        headline["vibration_ratio"] = inst / smooth if smooth > 0 else math.nan
    out["headline"] = headline
    transitions = []
    for initial, final in TRANSITIONS:
        per_mode: dict[str, dict[str, Any]] = {}
        for mode in MODES:
            sel = [
                (r, t)
                for r, t in zip(rows, trials)
                if r["kind"] == "regrasp"
                and r["randomised"]
                and r["mode"] == mode
                and str(r["from"]) == name(initial)
                and str(r["to"]) == name(final)
            ]
            n, k = len(sel), sum(t.success for _, t in sel)
            vib = [_number(r["grasp_force_vibration_rms_n"]) for r, _ in sel]
            lo, hi = wilson_interval(k, n) if n else (math.nan, math.nan)
            per_mode[mode] = {
                "from": name(initial),
                "to": name(final),
                "mode": mode,
                "trials": n,
                "successes": k,
                "success_interval_95": [lo, hi],
                "grasp_force_vibration_rms_n": float(np.median(vib)) if vib else math.nan,
                "grasp_force_vibration_rms_n_max": _max(vib),
                "object_displacement_mm": _max([_number(r["object_displacement_mm"]) for r, _ in sel]),
                "object_rotation_deg": _max([_number(r["object_rotation_deg"]) for r, _ in sel]),
                "max_friction_angle_rad": _max([_number(r["max_friction_angle_rad"]) for r, _ in sel]),
                # Each trial against its own (randomised) friction coefficient's cone.
                "min_friction_margin_rad": -_max(
                    [_number(r["max_friction_angle_rad"]) - math.atan(_number(r["friction"])) for r, _ in sel]
                ),
                "max_slip_mm": _max(
                    [_number(r[f"slip_{f}_mm"]) for r, _ in sel for f in ("thumb", "index", "middle", "ring")]
                ),
                "_vibration": vib,
            }
        inst, smooth = per_mode["instantaneous"]["_vibration"], per_mode["smooth"]["_vibration"]
        ratios = [a / b for a, b in zip(inst, smooth) if b > 0 and math.isfinite(a)]
        for mode in MODES:
            entry = per_mode[mode]
            del entry["_vibration"]
            entry["vibration_ratio"] = float(np.median(ratios)) if ratios else math.nan
            entry["vibration_ratio_min"] = min(ratios) if ratios else math.nan
            transitions.append(entry)
    out["transitions"] = transitions
    return out


def _number(value: Any) -> float:
    """A stored figure as a float: NaN where the trial has none (it raised before it ran)."""
    return math.nan if value in ("", None) else float(value)


def table_rows(summary: Mapping[str, Any]) -> tuple[list[str], list[list[str]]]:
    header = [
        "from",
        "to",
        "mode",
        "held",
        "vibration RMS [N]",
        "ratio (min)",
        "max disp. [mm]",
        "max rot. [deg]",
        "max friction angle [rad]",
        "min margin to atan(mu) [rad]",
    ]
    rows = []
    for e in summary["transitions"]:
        lo, hi = e["success_interval_95"]
        rows.append(
            [
                e["from"],
                e["to"],
                e["mode"],
                f"{e['successes']}/{e['trials']} [{lo:.2f}, {hi:.2f}]",
                f"{e['grasp_force_vibration_rms_n']:.4f}",
                f"{e['vibration_ratio']:.1f} ({e['vibration_ratio_min']:.1f})",
                f"{e['object_displacement_mm']:.2f}",
                f"{e['object_rotation_deg']:.2f}",
                f"{e['max_friction_angle_rad']:.3f}",
                f"{e.get('min_friction_margin_rad', math.nan):.3f}",
            ]
        )
    return header, rows
