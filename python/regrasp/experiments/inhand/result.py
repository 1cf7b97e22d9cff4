"""A trial's result from its recorded series, whatever the engine that made them: the
judge's verdict (ground truth only) and the controller's own counters and phase times."""

from __future__ import annotations

import numpy as np

from regrasp._native import InHandController
from regrasp.core.trial import TrialResult
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.inhand.judge import judge
from regrasp.sensors.pose_camera import PlanarPoseEstimator, PoseCamera

__all__ = ["SERIES", "controller_record", "initial_pose", "judged"]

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


def initial_pose(trial: InHandTrial, rng: np.random.Generator) -> tuple[float, float, float]:
    """The cube's initial (x, y, yaw) on the table, drawn after the plant's frictions (the
    same draws whatever the engine): around the setting's centre of gravity."""
    r = trial.randomization
    return (
        trial.setting.cog_x + rng.uniform(-r.position, r.position),
        rng.uniform(-r.position, r.position),
        np.radians(rng.uniform(-r.angle_deg, r.angle_deg)),
    )


def controller_record(
    controller: InHandController, forces: tuple[float, float], estimate: tuple[float, ...] | None
) -> tuple[float, ...]:
    """A tick's record after the command: the controller's phase, the fingers' contact
    forces (ground truth), the camera estimate it was given (NaN without one) and its
    belief of the cube's angle (the series from ``phase`` on)."""
    seen = estimate[1:] if estimate is not None else _NO_ESTIMATE
    return (controller.phase_index, *forces, *seen, controller.theta_obj)


_NO_ESTIMATE = (float("nan"),) * 3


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
    starts = {k: (v - grasp_ns) * 1e-9 if v >= 0 else float("nan") for k, v in diag["phase_start_ns"].items()}
    metrics = {
        **verdict.metrics(),
        "release_s": starts["releasing"],
        "catch_s": starts["catching"],
        "hold_s": starts["holding"],
        "release_theta_deg": float(np.degrees(diag["release_theta_obj"])),
        "singular_ticks": diag["singular_ticks"],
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
