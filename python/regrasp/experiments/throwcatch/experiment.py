"""The throw and catch as an experiment plug-in (``regrasp run throwcatch``): a thin class
over :mod:`.campaign` (its stages and summary) and :mod:`.report` (figures).

The campaign is staged (identification, refinement rounds whose throws aim with the
residual the previous rounds built, evaluation), so the plug-in overrides ``run``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.campaign import RunStore, StoredTrial, TrialSpec, run_campaign
from regrasp.core.seeds import trial_seed
from regrasp.core.trial import Scalar
from regrasp.core.verdict import Verdict
from regrasp.experiments.headline import Headline
from regrasp.experiments.protocol import (
    CameraFields,
    CampaignOptions,
    Experiment,
    Option,
    RobustnessFactor,
    Table,
    stored_trials,
)
from regrasp.experiments.realtime_plant import RealtimeSupport
from regrasp.experiments.throwcatch import campaign, report, tolerance_sweep
from regrasp.experiments.throwcatch.calibration import CALIBRATION
from regrasp.experiments.throwcatch.config import ThrowCatchConfig, ThrowCatchTrial
from regrasp.experiments.throwcatch.judge import judge
from regrasp.experiments.throwcatch.realtime import realtime_trial
from regrasp.experiments.throwcatch.trial import run_trial
from regrasp.experiments.throwcatch.vision import ZERO

__all__ = ["ThrowCatchPlugin"]

#: Short names of Fig. 4's failure classes in the refinement table.
SHORT_FAILURES = {
    "drift_x": "dx",
    "short_z": "sz",
    "over_z": "oz",
    "rotation": "rot",
    "dropped": "drop",
    "grasp": "gr",
    "plan": "plan",
}


class ThrowCatchPlugin(Experiment):
    """Throw an object straight up with a 6-DoF arm, refine the throw from a 30 fps
    camera, and catch it at the apex with a desired change of grasp."""

    name = "throwcatch"
    paper = campaign.PAPER
    description = "throw up, refine the throw from a slow camera, catch at the apex with a new grasp"
    config_model = ThrowCatchConfig
    key_columns = campaign.KEY_COLUMNS
    metric_columns = campaign.METRIC_COLUMNS
    trial_fn = run_trial
    realtime = RealtimeSupport("throwcatch", realtime_trial)
    quick = {"evaluation_trials": 4, "baseline_trials": 0, "tracking_check": False, "refinement": {"iterations": 4}}
    controller_columns = ("phase", "gripper_command", "plan_", "frame_", "q_ref_", "torque_")
    # The thrown object away from its config ([plant]: the controller knows neither its
    # mass nor its size nor its friction) and the camera (latency, noise); mass and size
    # also together.
    robustness = (
        RobustnessFactor("object mass", "plant.mass_scale", (0.5, 1.5, 2.0, 3.0)),
        RobustnessFactor("object size", "plant.size_scale", (0.8, 0.9, 1.1, 1.2)),
        RobustnessFactor("friction", "plant.friction_scale", (1.5, 0.8, 0.6, 0.4)),
        RobustnessFactor("camera latency", "camera.latency", (0.5, 1.5, 2.0)),
        RobustnessFactor("camera noise", "camera.position_noise", (0.5, 2.0, 4.0, 8.0)),
    )
    robustness_combined = (("object mass", "object size"),)
    calibration = CALIBRATION
    options = (
        Option("--iterations", "refinement iterations per object", field="refinement.iterations"),
        Option("--trials", "evaluation throws per object after refinement", field="evaluation_trials"),
    )
    camera = CameraFields(
        rate="camera.fps", latency="camera.latency", noise=("camera.position_noise", "camera.rotation_noise_deg")
    )
    # The identified arm model depends on the identification settings only (identify()
    # checks them), not on the camera: the sensing sweep identifies once.
    sweep_shared_files = (campaign.MODEL_FILE,)
    # Nor on the campaign seed (the identification has its own): --seeds N identifies once.
    seed_shared_files = (campaign.MODEL_FILE,)

    def headline_counts(self, config: ThrowCatchConfig, trials: Sequence[StoredTrial]) -> tuple[int, int]:
        """The success rate after convergence: the evaluation throws."""
        evaluate = [t for t in trials if t.row["stage"] == "evaluate"]
        return sum(t.success for t in evaluate), len(evaluate)

    def expected_trials(self, config: ThrowCatchConfig) -> int:
        return campaign.expected_trials(config)

    def judge_series(self, params: ThrowCatchTrial, series: Mapping[str, npt.NDArray[np.float64]]) -> Verdict:
        return judge(series, params)

    def sample_specs(self, config: ThrowCatchConfig, n: int) -> Sequence[TrialSpec]:
        """Evaluation throws with randomised grasps and the arm's true model, no residual:
        the trials of the campaign's main stage without its identification stage."""
        specs = []
        for i in range(n):
            obj = config.objects[i % len(config.objects)]
            trial = config.trial(obj, residual=ZERO, randomize_grasp=True, model_parameters=None, model="true")
            key: dict[str, Scalar] = {"object": obj.name, "stage": "evaluate", "iteration": i, "model": "true"}
            specs.append(TrialSpec(i, key, trial, trial_seed(config.seed, i)))
        return specs

    def fault_specs(self, config: ThrowCatchConfig, n: int, workdir: Path) -> Sequence[TrialSpec]:
        """``n`` evaluation throws (randomised grasps) with the residual the nominal
        refinement converged to: the refinement rounds run first, without faults, in
        ``workdir`` (resumed there when the campaign is)."""
        per_object = -(-n // len(config.objects))
        staged = config.model_copy(update={"evaluation_trials": per_object, "baseline_trials": 0})
        store = self.store(staged, workdir)
        model = campaign.identify(staged, store.root)
        iterations = staged.refinement.iterations
        for k in range(iterations):
            residuals = campaign.refined_residuals(staged, store.stored(), k)
            specs = campaign.refinement_specs(staged, k, residuals, model)
            run_campaign(specs, run_trial, store, progress=False, description=f"nominal refinement {k + 1}")
        residuals = campaign.refined_residuals(staged, store.stored(), iterations)
        evaluate = [s for s in campaign.final_specs(staged, residuals, model) if s.key["stage"] == "evaluate"]
        # Alternate the objects, so that any n covers both.
        order = sorted(evaluate, key=lambda s: (int(s.key["iteration"]), s.index))
        return order[:n]

    def run(self, config: ThrowCatchConfig, store: RunStore, options: CampaignOptions) -> None:
        trial_fn = options.trial_function(run_trial)
        campaign.run_stages(config, store, workers=options.workers, progress=options.progress, trial_fn=trial_fn)

    def summarize(self, config: ThrowCatchConfig, store: RunStore) -> dict[str, Any]:
        stored = store.stored()
        residuals = campaign.refined_residuals(config, stored, config.refinement.iterations)
        return campaign.summarize(config, stored_trials(store), campaign.identify(config, store.root), residuals)

    def headline(self, config: ThrowCatchConfig, summary: Mapping[str, Any]) -> Headline:
        """Success after convergence and without refinement, per object and pooled; the
        iterations to converge per object (None: not within the iterations) and the
        tracking check's largest joint error per object and model."""
        successes: dict[str, tuple[int, int]] = {}
        for stage, label in (("evaluation", "after_convergence"), ("baseline", "without_refinement")):
            per_object = {name: o[stage] for name, o in summary["objects"].items()}
            successes[label] = (
                sum(int(e["successes"]) for e in per_object.values()),
                sum(int(e["trials"]) for e in per_object.values()),
            )
            for name, e in per_object.items():
                successes[f"{label}/{name}"] = (int(e["successes"]), int(e["trials"]))
        values: dict[str, float | None] = {
            f"iterations_to_converge/{name}": (None if v is None else float(v))
            for name, v in summary["iterations_to_converge"].items()
        }
        for name, models in summary["tracking"].items():
            for model, d in models.items():
                values[f"tracking_max_joint_error_rad/{name}/{model}"] = d["max_joint_error"]
        return Headline(successes=successes, values=values)

    def announce(self, config: ThrowCatchConfig, out: Path) -> str:
        return (
            f"Throw and catch ({self.paper}): {len(config.objects)} objects, {config.refinement.iterations} "
            f"refinement iterations, {config.evaluation_trials} evaluation throws each; "
            f"{self.expected_trials(config)} trials, seed {config.seed}, results in {out}"
        )

    def report(self, config: ThrowCatchConfig, summary: Mapping[str, Any]) -> Sequence[Table | str]:
        out: list[Table | str] = [_refinement_table(config, summary)]
        out.append("failures (Fig. 4): " + ", ".join(f"{v} {k}" for k, v in SHORT_FAILURES.items()))
        rate = summary["success_rate_after_convergence"]
        out.append(f"success rate after convergence: {100 * rate:.1f}%" if rate is not None else "no evaluation throws")
        base = summary["success_rate_without_refinement"]
        if base is not None:
            out.append(f"success rate of the same throws without refinement (no residual): {100 * base:.1f}%")
        if "tolerance_sweep" in summary:
            out.append(_tolerance_table(summary["tolerance_sweep"]))
        if summary["tracking"]:
            out.append(_tracking_table(summary))
        e = summary["identification"]["errors"]
        out.append(
            "identified model: torque error per joint (relative RMS) "
            + " ".join(f"{x:.3f}" for x in e["torque_rel_rms"])
            + f", H error {e['mass_matrix_rel']:.3f}, g error {e['gravity_rel']:.3f}"
        )
        return out

    def seeds_report(
        self, config: ThrowCatchConfig, summaries: Mapping[int, Mapping[str, Any]]
    ) -> Sequence[Table | str]:
        if not all("tolerance_sweep" in s for s in summaries.values()):
            return ()
        k = next(iter(summaries.values()))["tolerance_sweep"]["k"]
        return [_tolerance_seeds_table(tolerance_sweep.over_seeds(summaries), sorted(summaries), k)]

    def figures(
        self, config: ThrowCatchConfig, store: RunStore, summary: Mapping[str, Any], options: CampaignOptions
    ) -> Sequence[Path]:
        return [
            *report.plot_trajectories(store, config),
            *report.plot_tracking(store, config),
            report.plot_refinement(store, config, summary),
        ]


def _rate(entry: Mapping[str, Any]) -> str:
    if not entry["trials"]:
        return "-"
    return f"{100 * entry['success_rate']:.0f}% ({entry['successes']}/{entry['trials']})"


def _refinement_table(config: ThrowCatchConfig, summary: Mapping[str, Any]) -> Table:
    rows = []
    for name, o in summary["objects"].items():
        marks = [
            "ok" if ok else SHORT_FAILURES.get(f, f or "?")
            for ok, f in zip(o["success_per_iteration"], o["failure_per_iteration"])
        ]
        rows.append(
            [name, *marks, str(o["iterations_to_converge"] or "-"), _rate(o["evaluation"]), _rate(o["baseline"])]
        )
    header = ["object", *[str(k + 1) for k in range(config.refinement.iterations)], "conv.", "after", "no refinement"]
    return Table("Catch per refinement iteration; success after convergence (randomised grasps)", header, rows)


def _tolerance_table(block: Mapping[str, Any]) -> Table:
    rows = []
    for r in block["rows"]:
        rows.append(
            [
                r["object"],
                f"{1e3 * r['position_tolerance_m']:g} mm, {r['angle_tolerance_deg']:g} deg",
                str(r["converged_at"] or "-"),
                f"{r['successes_after']}/{r['trials_after']}",
                str(r["converged_at_without_refinement"] or "-"),
                f"{r['successes_without_refinement']}/{r['trials_without_refinement']}",
            ]
        )
    return Table(
        f"Judge tolerance swept: convergence = throw (flight) error within tolerance on {block['k']} consecutive throws",
        ["object", "tolerance", "conv. (refined)", "success after", "conv. (no refinement)", "success, no refinement"],
        rows,
    )


def _tolerance_seeds_table(rows: Sequence[Mapping[str, Any]], seeds: Sequence[int], k: int) -> Table:
    def conv(values: Sequence[int | None]) -> str:
        return " ".join("-" if v is None else str(v) for v in values)

    def pooled(e: Mapping[str, Any]) -> str:
        lo, hi = e["ci95"]
        return f"{e['successes']}/{e['trials']} ({100 * lo:.0f}-{100 * hi:.0f}%)"

    body = [
        [
            r["object"],
            f"{1e3 * r['position_tolerance_m']:g} mm, {r['angle_tolerance_deg']:g} deg",
            conv(r["converged_at"]),
            pooled(r["after"]),
            conv(r["converged_at_without_refinement"]),
            pooled(r["without_refinement"]),
        ]
        for r in rows
    ]
    return Table(
        f"Judge tolerance swept over seeds {', '.join(map(str, seeds))}: iteration of convergence per seed "
        f"(throw error within tolerance on {k} consecutive throws; - never) and successes pooled (95 % Wilson interval)",
        ["object", "tolerance", "conv. (refined)", "success after", "conv. (no refinement)", "success, no refinement"],
        body,
    )


def _tracking_table(summary: Mapping[str, Any]) -> Table:
    rows = []
    for name, models in summary["tracking"].items():
        for model, d in models.items():
            worst = max(d["per_joint"], key=lambda j: d["per_joint"][j])
            rows.append([name, model, f"{d['max_joint_error']:.4f}", worst, "yes" if d["success"] else "no"])
    return Table(
        "Computed-torque tracking of one throw, object in hand (the residual learned with the identified model)",
        ["object", "model", "max |q - q_d| [rad]", "worst joint", "caught"],
        rows,
    )
