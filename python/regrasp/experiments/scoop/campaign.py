"""The campaigns of the scooping paper: Table I (single digit), Table II (the alpha, d, v and swivel
sweeps) and a success-rate map over (alpha, d), which the paper does not have.

Every trial is one :class:`~regrasp.campaign.TrialSpec` of one campaign, so the whole
reproduction runs on every core, writes its trials as they finish and resumes after an
interruption. :func:`summarize` gives ``summary.json`` in the shape the issue fixes
(``sweeps`` and ``single_digit``, plus ``map`` and the rank correlations).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, Literal

import numpy as np

from regrasp.campaign import StoredTrial, TrialSpec, failure_counts
from regrasp.core.seeds import trial_seed
from regrasp.core.trial import Scalar
from regrasp.experiments.scoop.agreement import agreement
from regrasp.experiments.scoop.config import ScoopTrial
from regrasp.experiments.scoop.settings import TABLE_I, TABLE_II, TABLE_II_THUMB_GAINS, config_for, paper_figures
from regrasp.statistics import spearman

PAPER = "High-Speed Scooping through Dynamic Manipulation: Model and Practice (Cha, Lee and Seo)"

MAP_ALPHA_DEG = (40.0, 45.0, 50.0, 55.0, 60.0, 65.0, 70.0)
MAP_D = (0.005, 0.010, 0.015, 0.020, 0.025)
KEY_COLUMNS = ("table", "sweep", "setting", "trial", "alpha_deg", "d", "beta_deg", "tip", "strike_gain_thumb")
METRIC_COLUMNS = (
    "vx",
    "vx_after",
    "omega_y_deg_s",
    "vz_after",
    "card_max_lift",
    "card_lowest_final",
    "card_max_tilt_deg",
    "card_max_penetration",
    "strike_time",
    "strike_energy",
    "cage_energy",
    "cage_energy_preloaded",
    "caging_angle_deg",
    "duration",
)


TableIIGains = Literal["mapped", "paper"]


def table_ii_setting(setting: dict[str, Any], gains: TableIIGains) -> dict[str, Any]:
    """A Table II setting run at its mapped thumb gain (``"mapped"``, the default: the
    gain giving this plant the paper's strike speed) or at the paper's own gain."""
    return {**setting, "strike_gains": setting["paper_strike_gains"]} if gains == "paper" else setting


def campaign_settings(
    map_trials: int, table_ii_gains: TableIIGains = "mapped"
) -> list[tuple[str, str, int, dict[str, Any]]]:
    """(table, sweep, setting index, setting) in campaign order, Table II at
    ``table_ii_gains``."""
    out = [("I", sweep, i, s) for sweep, rows in TABLE_I.items() for i, s in enumerate(rows)]
    out += [
        ("II", sweep, i, table_ii_setting(s, table_ii_gains))
        for sweep, rows in TABLE_II.items()
        for i, s in enumerate(rows)
    ]
    if map_trials:
        # At the gains of Table II's alpha and d sweeps (the paper's (50, 100), the thumb's mapped).
        gains = (50.0, TABLE_II_THUMB_GAINS[100.0] if table_ii_gains == "mapped" else 100.0)
        cells = [{"alpha_deg": a, "d": d, "strike_gains": gains} for a in MAP_ALPHA_DEG for d in MAP_D]
        out += [("map", "alpha_d", i, s) for i, s in enumerate(cells)]
    return out


def unreachable_cells(base: ScoopTrial | None = None) -> list[tuple[float, float]]:
    """The (alpha, d) cells of the map the gripper cannot reach with the other fields of
    ``base`` (no trials there)."""
    out = []
    for a in MAP_ALPHA_DEG:
        for d in MAP_D:
            try:
                config_for({"alpha_deg": a, "d": d}, base)
            except ValueError:
                out.append((a, d))
    return out


def specs(
    trials: int,
    map_trials: int,
    seed: int = 0,
    base: ScoopTrial | None = None,
    table_ii_gains: TableIIGains = "mapped",
) -> list[TrialSpec]:
    """Every trial of the reproduction: ``trials`` per setting of Tables I and II and
    ``map_trials`` per reachable cell of the (alpha, d) map (0: no map), each setting's
    fields on top of ``base`` (None: the defaults), Table II at ``table_ii_gains``."""
    out: list[TrialSpec] = []
    unreachable = set(unreachable_cells(base))
    for table, sweep, i, setting in campaign_settings(map_trials, table_ii_gains):
        if table == "map" and (setting["alpha_deg"], setting["d"]) in unreachable:
            continue
        config = config_for(setting, base)
        for k in range(map_trials if table == "map" else trials):
            index = len(out)
            key: dict[str, Scalar] = {
                "table": table,
                "sweep": sweep,
                "setting": i,
                "trial": k,
                "alpha_deg": config.alpha_deg,
                "d": config.d,
                "beta_deg": config.beta_deg,
                "tip": config.tip,
                "strike_gain_thumb": config.strike_gains[1],
            }
            out.append(TrialSpec(index, key, config, trial_seed(seed, index)))
    return out


def _group(trials: Sequence[StoredTrial], table: str, sweep: str, setting: int) -> list[StoredTrial]:
    return [t for t in trials if t.row["table"] == table and t.row["sweep"] == sweep and t.row["setting"] == setting]


def _mean(rows: Sequence[StoredTrial], key: str) -> float:
    values = [float(t.row[key]) for t in rows if t.row[key] != "" and math.isfinite(float(t.row[key]))]
    return float(np.mean(values)) if values else math.nan


def summarize(
    trials: Sequence[StoredTrial],
    map_trials: int,
    base: ScoopTrial | None = None,
    table_ii_gains: TableIIGains = "mapped",
) -> dict[str, Any]:
    """``summary.json``: Table I's means and Table II's counts (run at ``table_ii_gains``)
    beside the paper's, their rank correlations, and the (alpha, d) map."""
    single: dict[str, list[dict[str, Any]]] = {}
    for sweep, settings in TABLE_I.items():
        single[sweep] = []
        for i, setting in enumerate(settings):
            rows = _group(trials, "I", sweep, i)
            paper = paper_figures(setting)
            entry: dict[str, Any] = {
                "vx": _mean(rows, "vx"),
                "vx_after": _mean(rows, "vx_after"),
                "omega_y_deg_s": _mean(rows, "omega_y_deg_s"),
                "trials": len(rows),
                "paper": {k: v for k, v in paper.items()},
            }
            if sweep == "alpha":
                entry = {"alpha": setting["alpha_deg"], **entry}
            single[sweep].append(entry)
    sweeps: dict[str, list[dict[str, Any]]] = {}
    correlation: dict[str, float] = {}
    for sweep, settings in TABLE_II.items():
        sweeps[sweep] = []
        for i, paper_setting in enumerate(settings):
            setting = table_ii_setting(paper_setting, table_ii_gains)
            rows = _group(trials, "II", sweep, i)
            entry = {
                "successes": sum(t.success for t in rows),
                "trials": len(rows),
                "paper_successes": setting["paper_successes"],
                "paper_trials": setting["paper_trials"],
                "strike_gains": list(setting["strike_gains"]),
                "paper_strike_gains": list(setting["paper_strike_gains"]),
                "vx": _mean(rows, "vx"),
                "cage_energy": _mean(rows, "cage_energy"),
                "cage_energy_preloaded": _mean(rows, "cage_energy_preloaded"),
                "strike_energy": _mean(rows, "strike_energy"),
                "failures": failure_counts(rows),
            }
            if sweep == "swivel":
                entry = {"beta": setting["beta_deg"], "tip": setting["tip"], **entry}
            else:
                value = {"alpha": setting.get("alpha_deg"), "d": setting.get("d"), "v": setting.get("paper_vx")}[sweep]
                entry = {"value": value, **entry}
            sweeps[sweep].append(entry)
        if sweep != "swivel":
            correlation[sweep] = spearman(
                [e["successes"] / max(e["trials"], 1) for e in sweeps[sweep]],
                [e["paper_successes"] for e in sweeps[sweep]],
            )
    out: dict[str, Any] = {
        "experiment": "scoop",
        "paper": PAPER,
        "trials": len(trials),
        "successes": sum(t.success for t in trials),
        "table_ii_gains": table_ii_gains,
        "sweeps": sweeps,
        "single_digit": single,
        "spearman_with_paper": correlation,
        "agreement_with_paper": agreement(sweeps),
    }
    if map_trials:
        rate = np.full((len(MAP_ALPHA_DEG), len(MAP_D)), np.nan)
        for i in range(len(MAP_ALPHA_DEG) * len(MAP_D)):
            rows = _group(trials, "map", "alpha_d", i)
            if rows:
                rate[i // len(MAP_D), i % len(MAP_D)] = sum(t.success for t in rows) / len(rows)
        out["map"] = {
            "alpha_deg": list(MAP_ALPHA_DEG),
            "d": list(MAP_D),
            "trials_per_cell": map_trials,
            "success_rate": [[None if math.isnan(v) else v for v in row] for row in rate.tolist()],
            "unreachable": [list(c) for c in unreachable_cells(base)],
        }
    return out


def table1_rows(summary: Mapping[str, Any]) -> tuple[list[str], list[list[str]]]:
    # v_x is an input, not a result: Table I's strike gains are calibrated until the simulated
    # v_x is the paper's (settings.TABLE_I), so only v'_x and omega_y are compared.
    header = [
        "setting",
        "v_x [m/s] (imposed input: gains calibrated to it)",
        "v'_x [m/s] (paper)",
        "omega_y [deg/s] (paper)",
    ]
    rows = []
    for sweep in ("v", "alpha"):
        for e in summary["single_digit"][sweep]:
            p = e["paper"]
            label = f"v_x {p['vx']:.2f}" if sweep == "v" else f"alpha {e['alpha']:.0f} deg"
            rows.append(
                [
                    label,
                    f"{e['vx']:.2f}",
                    f"{e['vx_after']:+.3f} ({p['vx_after']:+.3f})",
                    f"{e['omega_y_deg_s']:+.0f} ({p['omega_y_deg_s']:+.0f})",
                ]
            )
    return header, rows


def table2_rows(summary: Mapping[str, Any]) -> tuple[list[str], list[list[str]]]:
    # The thumb gains are mapped so that the v sweep's v_x is the paper's (settings.TABLE_II_THUMB_GAINS).
    header = ["sweep", "setting", "successes", "paper", "v_x [m/s] (v sweep: imposed input)", "main failures"]
    rows = []
    for sweep, entries in summary["sweeps"].items():
        for e in entries:
            if sweep == "swivel":
                label = f"beta {e['beta']:.0f} deg, {e['tip']}"
            elif sweep == "alpha":
                label = f"alpha {e['value']:.0f} deg (d 15 mm)"
            elif sweep == "d":
                label = f"d {e['value'] * 1e3:.0f} mm (alpha 55 deg)"
            else:
                label = f"v {e['value']:.2f} m/s (paper)"
            fails = ", ".join(f"{k} {v}" for k, v in sorted(e["failures"].items(), key=lambda kv: -kv[1])[:2])
            rows.append(
                [
                    sweep,
                    label,
                    f"{e['successes']}/{e['trials']}",
                    f"{e['paper_successes']}/{e['paper_trials']}",
                    f"{e['vx']:.2f}",
                    fails,
                ]
            )
    return header, rows
