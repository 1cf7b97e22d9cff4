"""A trial's result from its recorded series, whatever the engine that made them: the
judge's verdict (ground truth only) and the controller's own counters and phase times."""

from __future__ import annotations

from typing import cast

import numpy as np

from regrasp._native import InHandController
from regrasp.core.trial import TrialResult
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.inhand.judge import judge
from regrasp.sensors.pose_camera import PlanarPoseEstimator, PoseCamera

__all__ = ["SERIES", "judged"]

#: The series every in-hand trial records, whatever its engine.
SERIES = (
    "t",
    "x",
    "y",
    "z",
    "theta",
    "omega",
    "speed",
    "q_left1",
    "q_left2",
    "q_right1",
    "q_right2",
    "tau_left1",
    "tau_left2",
    "tau_right1",
    "tau_right2",
    "phase",
    "force_left",
    "force_right",
    "camera_x",
    "camera_y",
    "camera_theta",
    "belief_theta",
)


def judged(
    series: dict[str, np.ndarray],
    trial: InHandTrial,
    controller: InHandController,
    grasp_ns: int,
    camera: PoseCamera | None = None,
) -> TrialResult:
    """The trial's result from its series (the judge, ground truth only) and the
    controller's own counters and phase times (from the start of rotating), whatever the
    engine that made them."""
    verdict = judge(series, trial)
    diag = controller.diagnostics()
    phase_start_ns = cast(dict[str, int], diag["phase_start_ns"])
    starts = {k: (v - grasp_ns) * 1e-9 if v >= 0 else float("nan") for k, v in phase_start_ns.items()}
    metrics = {
        **verdict.metrics(),
        "release_s": starts["releasing"],
        "catch_s": starts["catching"],
        "hold_s": starts["holding"],
        "release_theta_deg": float(np.degrees(cast(float, diag["release_theta_obj"]))),
        "singular_ticks": int(cast(int, diag["singular_ticks"])),
        **_camera_counts(camera),
    }
    key = {"object": trial.object.name, "setting": trial.setting.name}
    return TrialResult(key=key, success=verdict.success, metrics=metrics, failure=verdict.failure, series=series)


def _camera_counts(camera: PoseCamera | None) -> dict[str, int]:
    """The camera's record: frames in which the fingertips covered part of the cube, and
    frames lost to it (-1: no occlusion model)."""
    estimator = camera.estimator if camera is not None else None
    if not isinstance(estimator, PlanarPoseEstimator) or estimator.occlusion is None:
        return {"covered_frames": -1, "occluded_frames": -1}
    return {"covered_frames": estimator.covered_frames, "occluded_frames": estimator.occluded_frames}
