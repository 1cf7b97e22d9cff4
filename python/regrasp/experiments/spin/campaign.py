"""The spin campaign: learning from the demonstrations (once, before the trials), the
trials of both methods at every target, and Tables 2 and 3.

The demonstrations (the teacher's, or the recorded files of ``demonstration_files``:
CSV, NPZ or a LeRobot dataset) are written as a LeRobot dataset,
``demonstrations/lerobot/`` in the run directory (a temporary directory without one),
and learning reads them back from it: the path a user's own recorded dataset takes.
Learning also writes ``demonstrations/demo_<m>.csv`` (the same recordings in the CSV
format), ``profile.npz`` (the learned table) and ``learning.json`` (DTW costs, the
mixture); a resumed campaign learns again (learning is deterministic for a seed) and
checks that it gets the same table.
"""

from __future__ import annotations

import json
import math
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from regrasp.campaign import TrialSpec
from regrasp.campaign.store import StoredTrial
from regrasp.core.seeds import trial_seed
from regrasp.core.trial import Scalar
from regrasp.experiments.spin.config import SpinConfig, SpinTrial
from regrasp.experiments.spin.demonstrations import (
    Demonstration,
    TeacherScript,
    load_demonstrations,
    load_demonstrations_dataset,
    save_demonstration,
    save_demonstrations_dataset,
    teach,
)
from regrasp.experiments.spin.learning import LearnedProfile, learn

__all__ = [
    "KEY_COLUMNS",
    "METHODS",
    "METRIC_COLUMNS",
    "PAPER",
    "PAPER_TABLES",
    "demonstrations",
    "learn_profile",
    "through_dataset",
    "specs",
    "summarize",
    "table_rows",
]

PAPER = (
    "Nonprehensile Manipulation for Rapid Object Spinning via Multisensory Learning from Demonstration "
    "(Shin, Jeon, 2024)"
)
METHODS = ("spin", "gaiting")
KEY_COLUMNS = ("method", "target_deg", "trial")
METRIC_COLUMNS = (
    "final_deg",
    "error_deg",
    "time_s",
    "held",
    "peak_rate",
    "friction",
    "bearing_damping",
    "initial_angle_deg",
    "steps",
    "catch_time",
)
PAPER_TABLES: dict[str, dict[float, tuple[float, float, float]]] = {
    # target -> (mean final angle deg, mean time s, std of the angle error deg)
    "spin": {90.0: (91.63, 3.46, 2.007), 120.0: (119.4, 3.97, 2.1739), 180.0: (182.1, 3.77, 2.4612)},
    "gaiting": {90.0: (91.03, 19.520, 0.464), 120.0: (120.8, 22.109, 0.355), 180.0: (180.4, 35.782, 0.450)},
}
SPIN_MAX_DURATION = 8.0
HOLD_TIME = 1.0


def demonstrations(config: SpinConfig) -> list[Demonstration]:
    """The recorded files, or the synthetic teacher's M demonstrations (seeded by the campaign's seed)."""
    if config.demonstration_files:
        return load_demonstrations(config.demonstration_files)
    rngs = [np.random.default_rng(s) for s in np.random.SeedSequence([config.seed, 3]).spawn(config.demonstrations)]
    return [teach(TeacherScript(), rng) for rng in rngs]


def through_dataset(demos: Sequence[Demonstration], path: Path | None) -> list[Demonstration]:
    """``demos`` written as a LeRobot dataset at ``path`` (a temporary directory without
    one) and read back from it: what learning learns from."""
    if path is not None:
        save_demonstrations_dataset(demos, path)
        return load_demonstrations_dataset(path)
    with tempfile.TemporaryDirectory(prefix="regrasp-demonstrations-") as tmp:
        save_demonstrations_dataset(demos, Path(tmp) / "lerobot")
        return load_demonstrations_dataset(Path(tmp) / "lerobot")


def learn_profile(config: SpinConfig, root: Path | None = None) -> LearnedProfile:
    """Learns the spin (DTW, GMM, GMR) from the demonstrations read back from a dataset
    (:func:`through_dataset`) and, given a run directory, saves what it used and made."""
    staged = None
    if root is not None:
        (root / "demonstrations").mkdir(parents=True, exist_ok=True)
        staged = root / "demonstrations" / "lerobot.tmp"
        if staged.exists():
            shutil.rmtree(staged)
    demos = through_dataset(demonstrations(config), staged)
    profile = learn(demos, config.gmm_components, config.seed, dt=config.profile_dt)
    if root is not None and staged is not None:
        previous = root / "profile.npz"
        if previous.exists():
            with np.load(previous) as saved:
                if not np.array_equal(saved["theta"], profile.theta) or not np.array_equal(
                    saved["force"], profile.force
                ):
                    shutil.rmtree(staged)
                    raise RuntimeError(f"{previous} holds another learned profile than this config and seed give")
        dataset = root / "demonstrations" / "lerobot"
        if dataset.exists():
            shutil.rmtree(dataset)
        staged.rename(dataset)
        for m, demo in enumerate(demos):
            save_demonstration(demo, root / "demonstrations" / f"demo_{m}.csv")
        profile.save(root / "profile.npz")
        (root / "learning.json").write_text(json.dumps(profile.summary(), indent=2))
    return profile


def specs(config: SpinConfig, profile: Mapping[str, Any]) -> list[TrialSpec]:
    """Every trial: the spin's then the gaiting's, target by target; the first trial of
    each (method, target) keeps its time series (the figures)."""
    out: list[TrialSpec] = []
    methods = METHODS if config.gaiting else METHODS[:1]
    for method in methods:
        for target in config.targets_deg:
            controller = (
                config.spin_controller(target, dict(profile)) if method == "spin" else config.gaiting_controller(target)
            )
            for trial in range(config.trials):
                index = len(out)
                params = SpinTrial(
                    method=method,
                    target_deg=float(target),
                    controller=controller,
                    fps=config.camera.fps,
                    latency=config.camera.latency,
                    camera_noise_deg=config.camera.noise_deg,
                    encoder_noise_counts=config.encoder_noise_counts,
                    friction=config.friction,
                    bearing_damping=config.bearing_damping,
                    initial_angle_deg=config.initial_angle_deg,
                    max_duration=SPIN_MAX_DURATION if method == "spin" else config.gaiting_max_duration,
                    hold_time=HOLD_TIME,
                    tolerance_deg=config.tolerance_deg,
                    record=trial == 0,
                    plant_factors=config.plant_factors,
                    control_timing=config.control_timing,
                    faults=config.faults,
                )
                key: dict[str, Scalar] = {"method": method, "target_deg": float(target), "trial": trial}
                out.append(TrialSpec(index, key, params, trial_seed(config.seed, index)))
    return out


def expected_trials(config: SpinConfig) -> int:
    return len(config.targets_deg) * config.trials * (2 if config.gaiting else 1)


def _finite(values: Sequence[float]) -> list[float]:
    return [v for v in values if math.isfinite(v)]


def summarize(config: SpinConfig, trials: Sequence[StoredTrial], root: Path) -> dict[str, Any]:
    """``summary.json``: per method a list with one entry per target, and ``learning``."""
    out: dict[str, Any] = {}
    for method in METHODS if config.gaiting else METHODS[:1]:
        rows = []
        for target in config.targets_deg:
            mine = [t for t in trials if t.row["method"] == method and float(t.row["target_deg"]) == float(target)]
            finals = _finite([float(t.row["final_deg"]) for t in mine])
            times = _finite([float(t.row["time_s"]) for t in mine])
            n = len(finals)
            mean = float(np.mean(finals)) if finals else math.nan
            std = float(np.std(finals, ddof=1)) if n > 1 else math.nan
            # A 95% interval of the mean final angle (Student t, n - 1 degrees of freedom).
            from scipy import stats

            half = float(stats.t.ppf(0.975, n - 1) * std / math.sqrt(n)) if n > 1 else math.nan
            rows.append(
                {
                    "target_deg": float(target),
                    "trials": len(mine),
                    "successes": sum(t.success for t in mine),
                    "mean_final_deg": mean,
                    "mean_final_ci95_deg": [mean - half, mean + half],
                    "std_deg": std,
                    "mean_time_s": float(np.mean(times)) if times else math.nan,
                    "max_time_s": float(np.max(times)) if times else math.nan,
                    "held": sum(bool(t.row["held"]) for t in mine),
                    "mean_steps": float(np.mean([float(t.row["steps"]) for t in mine])) if mine else math.nan,
                }
            )
        out[method] = rows
    learning = root / "learning.json"
    out["learning"] = json.loads(learning.read_text()) if learning.exists() else None
    return out


def table_rows(summary: Mapping[str, Any], method: str) -> tuple[list[str], list[list[str]]]:
    """Table 2 (spin) or Table 3 (gaiting) beside the paper's."""
    header = ["target", "final angle (paper)", "time s (paper)", "std deg (paper)", "held", "successes"]
    rows = []
    for r in summary[method]:
        paper = PAPER_TABLES[method].get(float(r["target_deg"]))
        p = paper or (math.nan, math.nan, math.nan)
        rows.append(
            [
                f"{r['target_deg']:.0f} deg",
                f"{r['mean_final_deg']:.2f} ({p[0]:.2f})",
                f"{r['mean_time_s']:.2f} ({p[1]:.2f})",
                f"{r['std_deg']:.2f} ({p[2]:.2f})",
                f"{r['held']}/{r['trials']}",
                f"{r['successes']}/{r['trials']}",
            ]
        )
    return header, rows
