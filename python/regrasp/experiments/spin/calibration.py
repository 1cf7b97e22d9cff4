"""The spin experiment's calibrated parameters: every value somebody chose, how, and on
which campaign seeds (:mod:`regrasp.core.calibration`)."""

from __future__ import annotations

import math

from regrasp import _native
from regrasp.core.calibration import Calibrated
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.spin.config import TICK_COMPUTE_S, SpinConfig

_S = SpinConfig()
#: The finger-gaiting baseline's native defaults (GaitingConfig): its timings set the
#: spin-versus-gaiting time gap of Table 3.
_GAIT: dict[str, float] = {k: v for k, v in _native.GaitingController.defaults().items() if isinstance(v, int | float)}
#: The spin controller's native defaults that the config does not expose.
_SPIN: dict[str, float] = {k: v for k, v in _native.SpinController.defaults().items() if isinstance(v, int | float)}
_STEP_S = sum(_GAIT[k] for k in ("reposition_time", "close_time", "turn_time", "open_time", "measure_time"))

__all__ = ["CALIBRATION", "RUN_SETTINGS"]

CALIBRATION: tuple[Calibrated, ...] = (
    Calibrated("plant.disk.inertia", 0.057, "kg m^2", "paper", "the paper's disk"),
    Calibrated("plant.disk.radius", 0.1455, "m", "physical", "an aluminium cylinder 30 mm thick of that inertia"),
    Calibrated("plant.hand.torque_limit", 0.97, "N m", "physical", "84:1 x 11.6 mN m rated"),
    Calibrated("plant.hand.geometry", "in-hand finger x 3", "-", "physical", "the paper gives no link lengths"),
    Calibrated(
        "plant.disk.bearing_friction", 0.015, "N m", "fitted", "so the opened fingers leave the disk still", (0,)
    ),
    Calibrated("controller.kp", 6.0, "N m/rad", "fitted", "tracks the learned fling within the torque limit", (0,)),
    Calibrated("controller.kd", 0.3, "N m s/rad", "fitted", "damps the catch's rebound (0.12 rang)", (0,)),
    Calibrated("controller.grip_force", 3.0, "N", "fitted", "normal squeeze while the profile holds the disk", (0,)),
    Calibrated(
        "controller.closing_time", 0.062, "s", "fitted", "T_a of eq. 10: mean error near 0 on seed 0's spins", (0,)
    ),
    Calibrated("teacher", "29 deg wind-up, 0.45 s fling", "-", "fitted", "a fling of about 3 rad/s", (0,)),
    Calibrated("GaitingConfig.turn_ratio", 1.5, "-", "fitted", "disk turn per tip arc of the rolling tips", (0,)),
    Calibrated("camera.fps", 12.5, "Hz", "paper", "T_v = 80 ms"),
    Calibrated("camera.latency", 0.02, "s", "physical", "exposure, transfer and tag detection"),
    Calibrated("camera.noise_deg", 0.2, "deg", "physical", "a tag's orientation at 2048 px"),
    declared_compute(TICK_COMPUTE_S, "benches/spin.rs: gaiting_tick_turn (the slower method; spin_tick_fling 524 ns)"),
    # Defaults that had no declaration before issue 22 (set with the spin's code, 2fed3fe
    # and 43168e1, while its campaign ran on seed 0).
    Calibrated(
        "GaitingConfig.max_step",
        round(math.degrees(_GAIT["max_step"]), 9),
        "deg",
        "paper",
        "the largest turn of one force-closure step",
        paper_value=25.0,
        paper_source="the experimental setup: 'the maximum rotation achieved by a single-step force-closure manipulation is ~ +-25'",
    ),
    Calibrated(
        "GaitingConfig step: reposition_time + close_time + turn_time + open_time + measure_time",
        round(_STEP_S, 9),
        "s",
        "fitted",
        "one gait step (1.0 + 0.4 + 1.5 + 0.4 + 0.5 s): chosen so the gait is slow enough to stay in force "
        "closure, not tuned to the paper's times; the paper's Table 3 implies about 4.9 s a round (19.52 s for "
        "90 deg in four rounds). It sets the spin-versus-gaiting time gap",
        (0,),
        paper_value=4.9,
        paper_source="Table 3 (19.52 s for 90 deg) and 'four rounds of regrasping'",
    ),
    Calibrated(
        "GaitingConfig.tolerance",
        round(math.degrees(_GAIT["tolerance"]), 9),
        "deg",
        "fitted",
        "the gait stops within this of its target (sets its final error, Table 3's sigma)",
        (0,),
    ),
    Calibrated(
        "GaitingConfig.open_clearance, GaitingConfig.squeeze, GaitingConfig.max_steps",
        (_GAIT["open_clearance"], _GAIT["squeeze"], _GAIT["max_steps"]),
        "m, m, steps",
        "fitted",
        "the gait's opening, its grip preload, its step bound",
        (0,),
    ),
    Calibrated(
        "controller.catch_grip_force", _S.controller.catch_grip_force, "N", "fitted", "the catch's squeeze", (0,)
    ),
    Calibrated(
        "friction, bearing_damping, initial_angle_deg",
        (*_S.friction, *_S.bearing_damping, *_S.initial_angle_deg),
        "-, N m s/rad, deg",
        "physical",
        "assumed spreads of the tips' friction, the bearing's damping and the disk's start angle",
    ),
    Calibrated("encoder_noise_counts", _S.encoder_noise_counts, "counts", "physical", "count jitter (assumed)"),
    Calibrated(
        "tolerance_deg",
        _S.tolerance_deg,
        "deg",
        "fitted",
        "success rule: held within this of the target (the paper reports errors, not a rule)",
        (0,),
    ),
    Calibrated(
        "gmm_components, profile_dt",
        (_S.gmm_components, _S.profile_dt),
        "-, s",
        "paper",
        "K = 5 components (the paper's); the learned table's sample period is this project's",
        paper_value=5,
        paper_source="the results: 'five component Gaussian distributions (i.e., K = 5)'",
    ),
    Calibrated("gaiting_max_duration", _S.gaiting_max_duration, "s", "numerical", "a gait's time limit"),
    Calibrated(
        "SpinConfig.catch_squeeze, SpinConfig.stall_rate, SpinConfig.max_free_rotation",
        (_SPIN["catch_squeeze"], _SPIN["stall_rate"], _SPIN["max_free_rotation"]),
        "m, rad/s, s",
        "fitted",
        "native constants of the catch: how far inside the disk it aims, the rate below which a free rotation "
        "has stalled (catch now), the longest free rotation before catching anyway",
        (0,),
    ),
)

#: Fields that say what to run, not how the hand, the disk or the judge behave.
_ROBUSTNESS_FACTOR = (
    "the robustness sweep's factor: the plant alone moves from what the controller is told (1: unchanged)"
)

RUN_SETTINGS: dict[str, str] = {
    "seed": "the campaign's seed (its role: regrasp.core.calibration.seed_role)",
    "targets_deg": "the paper's 90, 120, 180 deg",
    "trials": "the paper's 10 trials a target",
    "gaiting": "whether the gaiting baseline runs",
    "demonstrations": "the paper's M = 4",
    "demonstration_files": "recorded demonstrations instead of the teacher's (an input, not a value)",
    "controller.timing": "the catch's timing rule: extrapolated (default) or eq. 10 as written, both reported",
    "plant_factors.inertia_scale": _ROBUSTNESS_FACTOR,
    "plant_factors.bearing_damping_scale": _ROBUSTNESS_FACTOR,
    "plant_factors.bearing_friction_scale": _ROBUSTNESS_FACTOR,
    "plant_factors.actuator_scale": _ROBUSTNESS_FACTOR,
}
