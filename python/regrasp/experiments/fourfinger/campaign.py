"""The campaign of ``regrasp run fourfinger``: the lift of section 5.3, the two headline
regrasps from fingers {1, 2, 4} to {1, 2, 3} (instantaneous at the switch, smooth over
[t0, tf]), and ``repetitions`` randomised trials of each transition
(:mod:`.transitions`) and mode.

The two modes are paired: the instantaneous and the smooth trial of a transition's
repetition share their seed, so the same draws (mass, friction, contacts, sensor noise)
and differ by their mode alone; the vibration ratio is taken pair by pair and reported
by its smallest, median and largest value. Every grasp is checked against its friction
cone at config time (:mod:`.grasp_force`); the controller checks it again on the real
contacts before the trial runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from regrasp.campaign import StoredTrial, TrialSpec
from regrasp.core.seeds import trial_seed
from regrasp.experiments.fourfinger.config import FourFingerConfig, Mode
from regrasp.experiments.fourfinger.transitions import TRANSITIONS, Fingers, name
from regrasp.experiments.fourfinger.trial import FourFingerTrial
from regrasp.statistics import wilson_interval

__all__ = ["KEY_COLUMNS", "METRIC_COLUMNS", "MODES", "PAPER", "TRANSITIONS", "name", "plan", "specs", "summarize"]

PAPER = "Regrasping Control by Multi-fingered Robot Hand"
KEY_COLUMNS = ("kind", "from", "to", "mode", "randomised", "seed")
METRIC_COLUMNS = (
    "mass",
    "friction",
    "grasp_force_n",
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
MODES: tuple[Mode, ...] = ("instantaneous", "smooth")


def plan(config: FourFingerConfig) -> list[tuple[FourFingerTrial, int]]:
    """The trials in campaign order, each with its draw (the index its seed comes from):
    the lift (draw 0), the two headline regrasps (draw 1, both), then the randomised
    repetitions, per transition and mode, the two modes of a repetition sharing a draw."""
    out = [(FourFingerTrial.of(config, "hold"), 0)]
    out += [(FourFingerTrial.of(config, m), 1) for m in MODES]
    for t, (initial, final) in enumerate(TRANSITIONS):
        for mode in MODES:
            out += [
                (FourFingerTrial.of(config, mode, initial, final, True), 2 + t * config.repetitions + r)
                for r in range(config.repetitions)
            ]
    return out


def specs(config: FourFingerConfig) -> list[TrialSpec]:
    out = []
    for i, (p, draw) in enumerate(plan(config)):
        seed = trial_seed(config.seed, draw)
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
    """``summary.json``: ``grasp_force_n`` (the h_g the campaign ran at), ``lift``,
    ``transitions`` (one entry per transition and mode, over the randomised repetitions)
    and ``headline_regrasps`` (the two unrandomised regrasps: ``headline`` is the
    protocol's block). A trial with no figures (it raised before it ran) counts as a
    failure and its figures as NaN."""
    rows = [t.row for t in trials]
    out: dict[str, Any] = {"paper": PAPER, "grasp_force_n": config.grasp_force}
    for r, t in zip(rows, trials):
        if r["kind"] == "lift":
            out["lift"] = {
                "max_friction_angle_rad": _number(r.get("max_friction_angle_rad")),
                "friction_limit_rad": math.atan(config.object.friction),
                "lift_error_mm": _number(r.get("lift_error_mm")),
                "held": bool(t.success),
            }
            break
    headline: dict[str, Any] = {}
    for r, t in zip(rows, trials):
        if r["kind"] == "regrasp" and not r["randomised"]:
            headline[str(r["mode"])] = {
                "from": str(r["from"]),
                "to": str(r["to"]),
                "held": bool(t.success),
                **{figure: _number(r.get(figure)) for figure in _HEADLINE_FIGURES},
            }
    if all(m in headline for m in MODES):
        inst, smooth = (headline[m]["grasp_force_vibration_rms_n"] for m in MODES)
        headline["vibration_ratio"] = _ratio(inst, smooth)
    out["headline_regrasps"] = headline
    out["transitions"] = [
        entry for initial, final in TRANSITIONS for entry in _transition(rows, trials, initial, final)
    ]
    return out


_HEADLINE_FIGURES = (
    "grasp_force_vibration_rms_n",
    "object_displacement_mm",
    "object_rotation_deg",
    "max_friction_angle_rad",
)


def _ratio(a: float, b: float) -> float:
    return a / b if b > 0 and math.isfinite(a) and math.isfinite(b) else math.nan


def _transition(
    rows: Sequence[Mapping[str, Any]], trials: Sequence[StoredTrial], initial: Fingers, final: Fingers
) -> list[dict[str, Any]]:
    """The two modes' entries of one transition, with the vibration ratio of the pairs
    (instantaneous over smooth of the same seed)."""
    per_mode: dict[str, dict[str, Any]] = {}
    vibration: dict[str, dict[int, float]] = {}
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
        vibration[mode] = {int(r["seed"]): _number(r.get("grasp_force_vibration_rms_n")) for r, _ in sel}
        per_mode[mode] = _mode_entry(sel, initial, final, mode)
    inst, smooth = vibration["instantaneous"], vibration["smooth"]
    ratios = [_ratio(inst[s], smooth[s]) for s in inst if s in smooth]
    ratios = [x for x in ratios if math.isfinite(x)]
    figures = {
        "vibration_pairs": len(ratios),
        "vibration_ratio": float(np.median(ratios)) if ratios else math.nan,
        "vibration_ratio_min": min(ratios) if ratios else math.nan,
        "vibration_ratio_max": max(ratios) if ratios else math.nan,
    }
    return [{**per_mode[m], **figures} for m in MODES]


def _mode_entry(
    sel: Sequence[tuple[Mapping[str, Any], StoredTrial]], initial: Fingers, final: Fingers, mode: str
) -> dict[str, Any]:
    n, k = len(sel), sum(bool(t.success) for _, t in sel)
    vib = [_number(r.get("grasp_force_vibration_rms_n")) for r, _ in sel]
    finite_vib = [v for v in vib if math.isfinite(v)]
    lo, hi = wilson_interval(k, n) if n else (math.nan, math.nan)

    def largest(figure: str) -> float:
        return _max([_number(r.get(figure)) for r, _ in sel])

    return {
        "from": name(initial),
        "to": name(final),
        "mode": mode,
        "trials": n,
        "successes": k,
        "success_interval_95": [lo, hi],
        "grasp_force_vibration_rms_n": float(np.median(finite_vib)) if finite_vib else math.nan,
        "grasp_force_vibration_rms_n_max": _max(vib),
        "object_displacement_mm": largest("object_displacement_mm"),
        "object_rotation_deg": largest("object_rotation_deg"),
        "max_friction_angle_rad": largest("max_friction_angle_rad"),
        # Each trial against its own (randomised) friction coefficient's cone.
        "min_friction_margin_rad": -_max(
            [_number(r.get("max_friction_angle_rad")) - _atan(_number(r.get("friction"))) for r, _ in sel]
        ),
        "max_slip_mm": _max(
            [_number(r.get(f"slip_{f}_mm")) for r, _ in sel for f in ("thumb", "index", "middle", "ring")]
        ),
    }


def _atan(mu: float) -> float:
    return math.atan(mu) if math.isfinite(mu) else math.nan


def _number(value: Any) -> float:
    """A stored figure as a float: NaN where the trial has none (it raised before it ran:
    an empty cell, or text)."""
    if isinstance(value, bool) or value is None:
        return math.nan
    if isinstance(value, (int, float)):
        return float(value)
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def table_rows(summary: Mapping[str, Any]) -> tuple[list[str], list[list[str]]]:
    header = [
        "from",
        "to",
        "mode",
        "held",
        "vibration RMS [N]",
        "ratio min/median/max",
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
                f"{e['vibration_ratio_min']:.2f}/{e['vibration_ratio']:.2f}/{e['vibration_ratio_max']:.2f}",
                f"{e['object_displacement_mm']:.2f}",
                f"{e['object_rotation_deg']:.2f}",
                f"{e['max_friction_angle_rad']:.3f}",
                f"{e.get('min_friction_margin_rad', math.nan):.3f}",
            ]
        )
    return header, rows
