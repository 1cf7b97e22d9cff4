"""The campaign of the throw-and-catch paper: identify the arm, refine the throw per object from the
camera, then evaluate the converged throw over randomised initial grasps.

1. :func:`identify`: the controller's model of the arm, fitted to excitation data from
   a perturbed CAD prior (``regrasp.identification``), once per campaign and kept in the
   run directory (``identified_model.json``).
2. Refinement: per object, ``refinement.iterations`` throws in sequence; throw k aims
   with the residual that the vision errors of throws 0..k-1 built (:mod:`.vision`). The
   objects' sequences run side by side, one round per iteration.
3. Evaluation: ``evaluation_trials`` throws per object with the final residual and a
   randomised initial grasp; and ``baseline_trials`` with no residual (the same throws
   without the refinement), for comparison.
4. Tracking check: one throw per object with the identified model and the same throw
   (same seed: same grasp and noise) with the true model, and with the true model plus
   MuJoCo's implicit damping in its armature (``true_discrete``).

Rows are keyed by ``object``, ``stage`` (refine, evaluate, baseline, tracking), ``iteration`` and
``model``. Every trial's seed comes from the campaign seed and its index, so results do
not depend on the number of workers, and an interrupted campaign resumes: the residuals
of earlier rounds are rebuilt from their stored vision errors.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np

from regrasp import identification as idn
from regrasp.campaign import RunStore, StoredTrial, TrialSpec, failure_counts, run_campaign
from regrasp.campaign.executors import TrialFn
from regrasp.core.seeds import trial_seed
from regrasp.core.trial import Scalar
from regrasp.experiments.throwcatch import tolerance_sweep
from regrasp.experiments.throwcatch.config import ThrowCatchConfig
from regrasp.experiments.throwcatch.trial import run_trial
from regrasp.experiments.throwcatch.vision import ZERO, Residual, VisionError, next_residual
from regrasp.models import ComputedTorque, SerialChain
from regrasp.plants import vx300s

KEY_COLUMNS = ("object", "stage", "iteration", "model")
METRIC_COLUMNS = (
    "held",
    "grasp_err_x",
    "grasp_err_z",
    "grasp_err_pitch_deg",
    "flight_err_x",
    "flight_err_y",
    "flight_err_z",
    "flight_err_pitch_deg",
    "force_left_n",
    "force_right_n",
    "release_s",
    "apex_s",
    "max_joint_error",
    "max_torque_ratio",
    *(f"joint_error_{j}" for j in vx300s.ARM_JOINTS),
    "vision_ex",
    "vision_ez",
    "vision_epitch",
    "residual_x",
    "residual_z",
    "residual_pitch",
    "grasp0_x",
    "grasp0_z",
    "grasp0_pitch_deg",
    "plan_torque_ratio",
    "saturated_ticks",
    "throw_start_s",
    "close_s",
    "fault",
)
MODEL_FILE = "identified_model.json"
PAPER = "Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic System"
#: The tracking check's models, in index order.
TRACKING_MODELS: tuple[Literal["identified", "true", "true_discrete"], ...] = ("identified", "true", "true_discrete")


# ----- the controller's model ------------------------------------------------------
def validation_data(plant: vx300s.Vx300s, truth: SerialChain) -> idn.ExcitationData:
    """Fresh data to judge an identified model by: another excitation than the fit's,
    tracked on ``plant`` with the true model ``truth``."""
    reference = idn.excitation_trajectory(
        truth, idn.EXCITATION_CENTER, duration=10.0, base_frequency=0.2, max_speed=3.0, amplitude=0.7, seed=5
    )
    gains = np.full(6, 1600.0)
    run = idn.track(
        plant,
        ComputedTorque(truth, gains, 2 * np.sqrt(gains), vx300s.TORQUE_LIMITS),
        reference,
        idn.JointEncoders(seed=5),
    )
    return idn.ExcitationData.from_tracking(run, half_window=30)


def identify(experiment: ThrowCatchConfig, out: Path | None = None) -> dict[str, Any]:
    """The identified parameters and the identification's errors against the truth (and
    the prior's, for comparison); read from ``out/identified_model.json`` when present."""
    path = None if out is None else Path(out) / MODEL_FILE
    spec = experiment.identification.model_dump(mode="json")
    if path is not None and path.exists():
        stored: dict[str, Any] = json.loads(path.read_text())
        if stored.get("identification") == spec:
            return stored
    plant = vx300s.Vx300s()
    truth = plant.chain()
    s = experiment.identification
    prior = idn.perturbed_prior(truth, relative_error=s.prior_relative_error, seed=s.prior_seed)
    passes = idn.identify_on_plant(plant, prior, passes=s.passes, duration=s.duration, seed=s.seed)
    model = passes[-1].model
    validation = validation_data(plant, truth)

    def errors(chain: Any) -> dict[str, Any]:
        e = idn.identification_error(truth, chain, validation)
        return {"torque_rel_rms": e.torque.tolist(), "mass_matrix_rel": e.mass_matrix, "gravity_rel": e.gravity}

    result = {
        "identification": spec,
        "parameters": passes[-1].parameters.tolist(),
        "prior_parameters": prior.parameters.tolist(),
        "errors": errors(model),
        "prior_errors": errors(prior),
        "rank": passes[-1].rank,
        "samples": passes[-1].samples,
    }
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(result, indent=2) + "\n")
    return result


def _parameters(experiment: ThrowCatchConfig, model: dict[str, Any], which: str) -> tuple[float, ...] | None:
    if which in ("true", "true_discrete"):
        return None
    return tuple(model["parameters"] if which == "identified" else model["prior_parameters"])


# ----- the trials ------------------------------------------------------------------
def _refine_index(experiment: ThrowCatchConfig, iteration: int, obj: int) -> int:
    return iteration * len(experiment.objects) + obj


def _evaluate_base(experiment: ThrowCatchConfig) -> int:
    return experiment.refinement.iterations * len(experiment.objects)


def _baseline_base(experiment: ThrowCatchConfig) -> int:
    return _evaluate_base(experiment) + experiment.evaluation_trials * len(experiment.objects)


def _tracking_base(experiment: ThrowCatchConfig) -> int:
    return _baseline_base(experiment) + experiment.baseline_trials * len(experiment.objects)


def expected_trials(experiment: ThrowCatchConfig) -> int:
    return _tracking_base(experiment) + (
        len(TRACKING_MODELS) * len(experiment.objects) if experiment.tracking_check else 0
    )


def refinement_specs(
    experiment: ThrowCatchConfig, iteration: int, residuals: Sequence[Residual], model: dict[str, Any]
) -> list[TrialSpec]:
    which = experiment.controller.model
    specs = []
    for i, obj in enumerate(experiment.objects):
        index = _refine_index(experiment, iteration, i)
        trial = experiment.trial(
            obj,
            residual=residuals[i],
            randomize_grasp=experiment.refinement.randomize_grasp,
            model_parameters=_parameters(experiment, model, which),
        )
        key: dict[str, Scalar] = {"object": obj.name, "stage": "refine", "iteration": iteration, "model": which}
        specs.append(TrialSpec(index, key, trial, trial_seed(experiment.seed, index)))
    return specs


def final_specs(experiment: ThrowCatchConfig, residuals: Sequence[Residual], model: dict[str, Any]) -> list[TrialSpec]:
    which = experiment.controller.model
    specs = []
    base = _evaluate_base(experiment)
    for i, obj in enumerate(experiment.objects):
        for m in range(experiment.evaluation_trials):
            index = base + i * experiment.evaluation_trials + m
            trial = experiment.trial(
                obj, residual=residuals[i], randomize_grasp=True, model_parameters=_parameters(experiment, model, which)
            )
            key: dict[str, Scalar] = {"object": obj.name, "stage": "evaluate", "iteration": m, "model": which}
            specs.append(TrialSpec(index, key, trial, trial_seed(experiment.seed, index)))
    base = _baseline_base(experiment)
    for i, obj in enumerate(experiment.objects):
        for m in range(experiment.baseline_trials):
            index = base + i * experiment.baseline_trials + m
            trial = experiment.trial(
                obj, residual=ZERO, randomize_grasp=True, model_parameters=_parameters(experiment, model, which)
            )
            key = {"object": obj.name, "stage": "baseline", "iteration": m, "model": which}
            specs.append(TrialSpec(index, key, trial, trial_seed(experiment.seed, index)))
    if experiment.tracking_check:
        base = _tracking_base(experiment)
        m = len(TRACKING_MODELS)
        for i, obj in enumerate(experiment.objects):
            seed = trial_seed(experiment.seed, base + m * i)
            for k, name in enumerate(TRACKING_MODELS):
                trial = experiment.trial(
                    obj,
                    residual=residuals[i],
                    randomize_grasp=False,
                    model_parameters=_parameters(experiment, model, name),
                    model=name,
                )
                key = {"object": obj.name, "stage": "tracking", "iteration": 0, "model": name}
                specs.append(TrialSpec(base + m * i + k, key, trial, seed))
    return specs


def refined_residuals(experiment: ThrowCatchConfig, stored: Mapping[int, StoredTrial], rounds: int) -> list[Residual]:
    """Each object's residual after ``rounds`` refinement throws, rebuilt from their stored
    vision errors (so that a resumed campaign aims as the uninterrupted one did)."""
    residuals: list[Residual] = [ZERO] * len(experiment.objects)
    for k in range(rounds):
        residuals = [
            next_residual(
                residuals[i],
                VisionError.from_metrics(stored[_refine_index(experiment, k, i)].row),
                experiment.refinement,
            )
            for i in range(len(experiment.objects))
        ]
    return residuals


def run_stages(
    experiment: ThrowCatchConfig,
    store: RunStore,
    *,
    workers: int | None,
    progress: bool,
    trial_fn: TrialFn = run_trial,
) -> None:
    """Runs (or resumes) the stages in ``store``: identification, the refinement rounds
    (each from the residuals the previous rounds built), then evaluation, baseline and
    tracking check; ``trial_fn`` runs each throw (the lockstep trial, or the real-time one)."""
    model = identify(experiment, store.root)
    iterations = experiment.refinement.iterations
    for k in range(iterations):
        specs = refinement_specs(experiment, k, refined_residuals(experiment, store.stored(), k), model)
        run_campaign(
            specs, trial_fn, store, workers=workers, progress=progress, description=f"refinement {k + 1}/{iterations}"
        )
    final = final_specs(experiment, refined_residuals(experiment, store.stored(), iterations), model)
    run_campaign(final, trial_fn, store, workers=workers, progress=progress, description="evaluation")
    if len(store.stored()) == expected_trials(experiment):
        store.finalize()


# ----- the summary -----------------------------------------------------------------
def _f(row: dict[str, Any], key: str) -> float:
    v = row.get(key, math.nan)
    return float(v) if v != "" else math.nan


def summarize(
    experiment: ThrowCatchConfig,
    trials: Sequence[StoredTrial],
    model: dict[str, Any],
    residuals: Sequence[Residual],
) -> dict[str, Any]:
    objects: dict[str, Any] = {}
    converge: dict[str, int | None] = {}
    evaluation_total = evaluation_ok = baseline_total = baseline_ok = 0
    counted: list[StoredTrial] = []  # the trials whose failures the summary counts
    tracking: dict[str, Any] = {}
    for i, obj in enumerate(experiment.objects):
        mine = sorted((t for t in trials if t.row["object"] == obj.name), key=lambda t: t.index)
        refine = [t for t in mine if t.row["stage"] == "refine"]
        evaluate = [t for t in mine if t.row["stage"] == "evaluate"]
        baseline = [t for t in mine if t.row["stage"] == "baseline"]
        baseline_total += len(baseline)
        baseline_ok += sum(t.success for t in baseline)
        first = next((int(t.row["iteration"]) + 1 for t in refine if t.success), None)
        converge[obj.name] = first
        ok = sum(t.success for t in evaluate)
        evaluation_total += len(evaluate)
        evaluation_ok += ok
        counted += [t for t in mine if t.row["stage"] in ("refine", "evaluate")]
        objects[obj.name] = {
            "size": list(obj.size),
            "mass": obj.mass,
            "success_per_iteration": [bool(t.success) for t in refine],
            "failure_per_iteration": [t.failure for t in refine],
            "iterations_to_converge": first,
            "residual_per_iteration": [
                [_f(t.row, "residual_x"), _f(t.row, "residual_z"), _f(t.row, "residual_pitch")] for t in refine
            ],
            "vision_error_per_iteration": [
                [_f(t.row, "vision_ex"), _f(t.row, "vision_ez"), _f(t.row, "vision_epitch")] for t in refine
            ],
            "flight_error_per_iteration": [
                [_f(t.row, "flight_err_x"), _f(t.row, "flight_err_z"), _f(t.row, "flight_err_pitch_deg")]
                for t in refine
            ],
            "grasp_error_per_iteration": [
                [_f(t.row, "grasp_err_x"), _f(t.row, "grasp_err_z"), _f(t.row, "grasp_err_pitch_deg")] for t in refine
            ],
            "final_residual": list(residuals[i]) if i < len(residuals) else None,
            "baseline": {
                "trials": len(baseline),
                "successes": sum(t.success for t in baseline),
                "success_rate": sum(t.success for t in baseline) / len(baseline) if baseline else None,
                "failures": failure_counts(baseline),
            },
            "evaluation": {
                "trials": len(evaluate),
                "successes": ok,
                "success_rate": ok / len(evaluate) if evaluate else None,
                "failures": failure_counts(evaluate),
                "grasp_err_abs_max": [
                    max((abs(_f(t.row, k)) for t in evaluate), default=math.nan)
                    for k in ("grasp_err_x", "grasp_err_z", "grasp_err_pitch_deg")
                ],
            },
        }
        rows = {t.row["model"]: t for t in mine if t.row["stage"] == "tracking"}
        if rows:
            tracking[obj.name] = {
                name: {
                    "max_joint_error": _f(t.row, "max_joint_error"),
                    "per_joint": {j: _f(t.row, f"joint_error_{j}") for j in vx300s.ARM_JOINTS},
                    "success": bool(t.success),
                    "flight_err": [
                        _f(t.row, "flight_err_x"),
                        _f(t.row, "flight_err_z"),
                        _f(t.row, "flight_err_pitch_deg"),
                    ],
                    "max_torque_ratio": _f(t.row, "max_torque_ratio"),
                }
                for name, t in sorted(rows.items())
            }
    return {
        "experiment": "throwcatch",
        "paper": PAPER,
        "trials": len(trials),
        "expected_trials": expected_trials(experiment),
        "iterations": experiment.refinement.iterations,
        "iterations_to_converge": converge,
        "all_converged_within_10": all(v is not None and v <= 10 for v in converge.values()),
        "success_rate_after_convergence": evaluation_ok / evaluation_total if evaluation_total else None,
        "success_rate_after_convergence_by_object": {k: v["evaluation"]["success_rate"] for k, v in objects.items()},
        "success_rate_without_refinement": baseline_ok / baseline_total if baseline_total else None,
        "success_rate_without_refinement_by_object": {k: v["baseline"]["success_rate"] for k, v in objects.items()},
        "objects": objects,
        "tracking": tracking,
        "failures": failure_counts(counted),
        "identification": {"errors": model["errors"], "prior_errors": model["prior_errors"], "rank": model["rank"]},
        "tolerances": {
            "position_m": experiment.judge.position_tolerance,
            "angle_deg": experiment.judge.angle_tolerance_deg,
        },
        "tolerance_sweep": {
            "k": tolerance_sweep.CONSECUTIVE,
            "rows": tolerance_sweep.sweep(trials, [o.name for o in experiment.objects]),
        },
    }
