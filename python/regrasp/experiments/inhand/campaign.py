"""The campaigns of the in-hand regrasping paper: its 60 regraspings (Table 3) and a camera sweep.

:func:`paper_specs` lists the trials of an experiment (object x setting x repetition),
:func:`summarize` turns a run directory into Table 3 and ``summary.json``, and
:func:`camera_sweep` asks what the paper's discussion raises and no paper here answers:
how success and completion time change with the camera's rate and latency.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from regrasp.campaign import RunStore, StoredTrial, TrialSpec, failure_counts, run_campaign
from regrasp.core.seeds import trial_seed
from regrasp.core.trial import Scalar
from regrasp.experiments.inhand.config import CameraSection, InHandConfig
from regrasp.experiments.inhand.trial import run_trial

PAPER = "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision"

KEY_COLUMNS = ("object", "setting", "repetition")
METRIC_COLUMNS = (
    "completion_s",
    "settled_s",
    "final_angle_deg",
    "max_angle_deg",
    "force_left_n",
    "force_right_n",
    "drift_m",
    "release_s",
    "catch_s",
    "hold_s",
    "release_theta_deg",
    "singular_ticks",
    "covered_frames",
    "occluded_frames",
)


def paper_specs(experiment: InHandConfig) -> list[TrialSpec]:
    """Every object x setting x repetition, in that order."""
    specs: list[TrialSpec] = []
    for obj in experiment.objects:
        for setting in experiment.settings:
            trial = experiment.trial(obj, setting)
            for rep in range(experiment.repetitions):
                index = len(specs)
                key: dict[str, Scalar] = {"object": obj.name, "setting": setting.name, "repetition": rep}
                specs.append(TrialSpec(index, key, trial, trial_seed(experiment.seed, index)))
    return specs


@dataclass(frozen=True)
class Cell:
    successes: int
    trials: int
    completion: list[float]


def table3(experiment: InHandConfig, trials: Sequence[StoredTrial]) -> dict[str, dict[str, Cell]]:
    """Successes per setting (rows) and object (columns), as the paper's Table 3."""
    cells: dict[str, dict[str, Cell]] = {}
    for s in experiment.settings:
        cells[s.name] = {}
        for o in experiment.objects:
            rows = [t for t in trials if t.row["object"] == o.name and t.row["setting"] == s.name]
            done = [float(t.row["completion_s"]) for t in rows if t.success]
            cells[s.name][o.name] = Cell(sum(t.success for t in rows), len(rows), done)
    return cells


def summarize(experiment: InHandConfig, trials: Sequence[StoredTrial]) -> dict[str, Any]:
    """``summary.json``: successes, completion and settled times, failures by phase and Table 3."""
    completions = [float(t.row["completion_s"]) for t in trials if t.success]
    # A success is held at rest at the end, but its at-rest stretch may be shorter than
    # the judge's settle_time (NaN): max_settled_s counts the successes that settled.
    settled = [float(t.row["settled_s"]) for t in trials if t.success and math.isfinite(float(t.row["settled_s"]))]
    cells = table3(experiment, trials)
    # The engine is named only when it is not the default, so MuJoCo summaries keep their form.
    engine = {"engine": experiment.engine} if experiment.engine != "mujoco" else {}
    return {
        "experiment": "inhand",
        "paper": PAPER,
        **engine,
        "trials": len(trials),
        "expected_trials": len(experiment.objects) * len(experiment.settings) * experiment.repetitions,
        "successes": sum(t.success for t in trials),
        "success_rate": (sum(t.success for t in trials) / len(trials)) if trials else math.nan,
        "max_completion_s": max(completions) if completions else None,
        "mean_completion_s": float(np.mean(completions)) if completions else None,
        "max_settled_s": max(settled) if settled else None,
        "settled_successes": len(settled),
        "all_under_0_2_s": bool(completions) and max(completions) < 0.2 and len(completions) == len(trials),
        "failures": failure_counts(trials),
        "table3": {
            s: {
                o: {
                    "successes": c.successes,
                    "trials": c.trials,
                    "max_completion_s": max(c.completion) if c.completion else None,
                }
                for o, c in row.items()
            }
            for s, row in cells.items()
        },
    }


def table3_rows(experiment: InHandConfig, summary: Mapping[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Header and rows of Table 3 from ``summary.json``'s content: 'rate (k/n)' per cell."""
    header = ["Experiment", *[o.name for o in experiment.objects]]
    rows = []
    for setting, row in summary["table3"].items():
        out = [setting]
        for o in experiment.objects:
            c = row[o.name]
            rate = 100.0 * c["successes"] / c["trials"] if c["trials"] else math.nan
            out.append(f"{rate:.0f} ({c['successes']}/{c['trials']})")
        rows.append(out)
    return header, rows


# ----- camera sweep ----------------------------------------------------------------
SWEEP_FPS = (1000.0, 700.0, 500.0, 250.0, 120.0, 60.0, 30.0)
SWEEP_LATENCY = (0.001, 0.005, 0.02)
SWEEP_KEYS = ("fps", "latency", "object", "setting", "repetition")


def sweep_specs(experiment: InHandConfig, fps: Sequence[float], latency: Sequence[float]) -> list[TrialSpec]:
    specs: list[TrialSpec] = []
    for f in fps:
        for lat in latency:
            camera = CameraSection(**{**experiment.camera.model_dump(), "fps": f, "latency": lat})
            variant = experiment.model_copy(update={"camera": camera})
            for obj in experiment.objects:
                for setting in experiment.settings:
                    trial = variant.trial(obj, setting)
                    for rep in range(experiment.repetitions):
                        index = len(specs)
                        key: dict[str, Scalar] = {
                            "fps": f,
                            "latency": lat,
                            "object": obj.name,
                            "setting": setting.name,
                            "repetition": rep,
                        }
                        specs.append(TrialSpec(index, key, trial, trial_seed(experiment.seed, index)))
    return specs


def camera_sweep(
    experiment: InHandConfig,
    out: Path,
    *,
    fps: Sequence[float] = SWEEP_FPS,
    latency: Sequence[float] = SWEEP_LATENCY,
    workers: int | None = None,
    progress: bool = True,
) -> tuple[RunStore, dict[str, Any]]:
    """Success rate and completion time against camera rate and latency."""
    config = {"experiment": experiment.model_dump(mode="json"), "fps": list(fps), "latency": list(latency)}
    store = RunStore(out, config=config, key_columns=SWEEP_KEYS, metric_columns=METRIC_COLUMNS)
    run_campaign(
        sweep_specs(experiment, fps, latency),
        run_trial,
        store,
        workers=workers,
        progress=progress,
        description="camera sweep",
    )
    trials = list(store.stored().values())
    grid = []
    for f in fps:
        for lat in latency:
            rows = [t for t in trials if float(t.row["fps"]) == f and float(t.row["latency"]) == lat]
            done = [float(t.row["completion_s"]) for t in rows if t.success]
            grid.append(
                {
                    "fps": f,
                    "latency": lat,
                    "trials": len(rows),
                    "successes": sum(t.success for t in rows),
                    "success_rate": sum(t.success for t in rows) / len(rows) if rows else math.nan,
                    "mean_completion_s": float(np.mean(done)) if done else None,
                    "max_completion_s": max(done) if done else None,
                }
            )
    summary = {"experiment": "inhand camera sweep", "trials": len(trials), "grid": grid}
    store.write_json("summary.json", summary)
    return store, summary
