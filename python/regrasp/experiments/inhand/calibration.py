"""The in-hand experiment's calibrated parameters: every default somebody chose, how,
and on which campaign seeds (:mod:`regrasp.core.calibration`). Values are read
from the config's defaults, so that this list cannot drift from them."""

from __future__ import annotations

from regrasp.core.calibration import Calibrated
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.inhand.config import (
    TICK_COMPUTE_S,
    CameraSection,
    ControllerSection,
    JudgeSection,
    PlantSection,
    RandomizationSection,
)

__all__ = ["CALIBRATION"]

_C, _P, _J, _R, _CAM = ControllerSection(), PlantSection(), JudgeSection(), RandomizationSection(), CameraSection()
#: The campaign seed the in-hand defaults were tuned on (the project's history: every
#: tuned value was chosen while its campaign ran on seed 0).
_WATCHED = (0,)

CALIBRATION: tuple[Calibrated, ...] = (
    # --- the paper's inputs ----------------------------------------------------------
    Calibrated(
        "controller.release_theta_f_deg",
        _C.release_theta_f_deg,
        "deg",
        "paper",
        "release when theta_F > 65 deg (section 3.2)",
    ),
    Calibrated("controller.release_left_deg", _C.release_left_deg, "deg", "paper", "the paper's release joint targets"),
    Calibrated(
        "controller.release_right_theta1_deg",
        _C.release_right_theta1_deg,
        "deg",
        "paper",
        "the paper's -85 deg mirrored for the right finger (its eq. 5 convention would swing the tip through the cube)",
    ),
    Calibrated(
        "controller.catch_theta_obj_deg",
        _C.catch_theta_obj_deg,
        "deg",
        "paper",
        "the paper's catch angle (used by catch_trigger = 'angle')",
    ),
    Calibrated(
        "controller.catch_arrival_theta_deg",
        _C.catch_arrival_theta_deg,
        "deg",
        "paper",
        "the regrasp's goal: the cube 90 deg on",
    ),
    Calibrated("camera.fps", _CAM.fps, "Hz", "paper", "the paper's image processing at about 700 fps"),
    # --- figures of the hardware ------------------------------------------------------
    Calibrated(
        "camera.latency",
        _CAM.latency,
        "s",
        "physical",
        "assumed: the high-speed vision delivers within one 1 ms control cycle (the paper gives no latency)",
    ),
    Calibrated("plant.armature", _P.armature, "kg m^2", "physical", "a geared joint's reflected inertia"),
    Calibrated("plant.tip_friction", _P.tip_friction, "", "physical", "rubber fingertips"),
    Calibrated(
        "randomization.friction_spread",
        _R.friction_spread,
        "",
        "physical",
        "+- fraction of every friction per repetition: an assumed spread",
    ),
    # --- chosen while watching the campaign on seed 0 -------------------------------------
    Calibrated(
        "controller.catch_trigger",
        _C.catch_trigger,
        "",
        "fitted",
        "the vision-timed catch replaced the paper's 70 deg rule after the rule gave 57/60 on seed 0",
        _WATCHED,
    ),
    Calibrated(
        "controller.catch_lead_time",
        _C.catch_lead_time,
        "s",
        "fitted",
        "tips' lead over the predicted arrival (tried 0.005, 0.015)",
        _WATCHED,
    ),
    Calibrated(
        "controller.catch_earliest_theta_deg",
        _C.catch_earliest_theta_deg,
        "deg",
        "fitted",
        "the predicted catch is armed past this angle",
        _WATCHED,
    ),
    Calibrated(
        "controller.extrapolate_vision",
        _C.extrapolate_vision,
        "",
        "fitted",
        "camera angles extrapolated over their age",
        _WATCHED,
    ),
    Calibrated(
        "controller.omega", _C.omega, "rad/s", "fitted", "eq. 13's rate; the paper sets it 'experimentally'", _WATCHED
    ),
    Calibrated(
        "controller.release_time_constant",
        _C.release_time_constant,
        "s",
        "fitted",
        "the release lag ('response characteristics are adjusted')",
        _WATCHED,
    ),
    Calibrated("controller.squeeze", _C.squeeze, "m", "fitted", "grip preload of the tips", _WATCHED),
    Calibrated(
        "controller.kp", _C.kp, "N m/rad", "fitted", "joint servo gain, bounded by the armature at 1 kHz", _WATCHED
    ),
    Calibrated("controller.kd", _C.kd, "N m s/rad", "fitted", "joint servo damping", _WATCHED),
    Calibrated("plant.table_friction", _P.table_friction, "", "fitted", "the low-friction table", _WATCHED),
    Calibrated(
        "plant.tip_solref",
        _P.tip_solref,
        "s",
        "fitted",
        "soft rubber tips so that the catch does not kick the cube on",
        _WATCHED,
    ),
    Calibrated(
        "judge.angle_tolerance_deg", _J.angle_tolerance_deg, "deg", "fitted", "caught at 90 deg within this", _WATCHED
    ),
    Calibrated(
        "judge.settle_time",
        _J.settle_time,
        "s",
        "fitted",
        "the final held stretch's least length (completion criterion)",
        _WATCHED,
    ),
    Calibrated(
        "judge.min_force", _J.min_force, "N", "fitted", "each finger's least normal force on the held cube", _WATCHED
    ),
    declared_compute(TICK_COMPUTE_S, "benches/inhand.rs: inhand_tick_rotating"),
)
