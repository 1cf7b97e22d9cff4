"""The in-hand experiment's calibrated parameters: every default somebody chose, how,
and on which campaign seeds (:mod:`regrasp.core.calibration`). Values are read
from the config's defaults, so that this list cannot drift from them."""

from __future__ import annotations

from regrasp import _native
from regrasp.core.calibration import FIRST_BLOCK, Calibrated, superseded
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.inhand.config import (
    TICK_COMPUTE_S,
    CameraSection,
    ControllerSection,
    EstimatorSection,
    JudgeSection,
    PlantSection,
    RandomizationSection,
)

__all__ = ["CALIBRATION", "RUN_SETTINGS"]

_C, _P, _J, _R, _CAM = ControllerSection(), PlantSection(), JudgeSection(), RandomizationSection(), CameraSection()
#: The campaign seed the in-hand defaults were tuned on (the project's history: every
#: tuned value was chosen while its campaign ran on seed 0).
_WATCHED = (0,)

_IDEAL_LOOP: tuple[Calibrated, ...] = (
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
        paper_value="angle",
        paper_source="section 3.3: catch once the object's angle exceeds 70 deg (run with --catch-rule paper)",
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

#: The realistic loop's sensors and refits (they supersede the ideal loop's values above).
_REALISTIC_LOOP: tuple[Calibrated, ...] = (
    Calibrated(
        "encoders.counts_per_rev", 65536, "counts/turn", "physical", "a 16-bit joint encoder (the paper gives none)"
    ),
    Calibrated("encoders.noise_counts", 1.0, "counts", "physical", "noise on the signal before it is digitised"),
    Calibrated("encoders.delay_steps", 1, "control periods", "physical", "the reading of the previous bus cycle"),
    Calibrated("command_delay_steps", 1, "control periods", "physical", "torques written at the next bus cycle"),
    Calibrated(
        "camera.occlusion_max_covered",
        0.25,
        "",
        "physical",
        "covered share of the blob beyond which a binarised tracker loses the cube (seldom reached: see "
        "regrasp.sensors.occlusion)",
    ),
    # Refitted for the realistic timing (2 ms from sampling to acting): with the ideal loop's
    # servo (kp 8, kd 0.08, 300 Hz velocity filter, 10 ms catch lead) seed 0 gives 0/60.
    # 17 settings tried on seed 0 only; the best, 52/60 (max completion 0.210 s), is kept.
    # Then the prediction over the known delay (compensate_delay) on seeds 0-3: 214/240 with
    # it, 210/240 without, lower max completion with it; kept on.
    Calibrated("controller.kp", 3.0, "N m/rad", "fitted", "joint servo P gain under the loop delay", (0,)),
    Calibrated("controller.kd", 0.05, "N m s/rad", "fitted", "joint servo D gain under the loop delay", (0,)),
    Calibrated("controller.velocity_filter_hz", 1000.0, "Hz", "fitted", "joint velocity filter cut-off", (0,)),
    # Then, with kp 3 the grip preload and the catch lead on seeds 0-3 (240 trials a setting;
    # the rule fixed before: most successes with every completion under 0.2 s): squeeze
    # 0.004 / 0.006 / 0.008 / 0.010 m gave 214 / 224 / 223 / 225 (max completion 0.268 /
    # 0.186 / 0.173 / 0.249 s); at 0.008 the lead 0.03 / 0.02 / 0.01 / 0.005 / 0 s gave
    # 223 / 224 / 231 / 232 / 235 (max completion 0.173 / 0.179 / 0.192 / 0.195 / 0.213 s).
    Calibrated(
        "controller.squeeze",
        0.008,
        "m",
        "fitted",
        "grip preload: with kp 3 the ideal loop's 0.004 grips under half as hard and the heavy cube slips. "
        "Refitted after the realistic loop's first results on seeds 100-104 (e7716de: 264/300, E1/A 9/25, "
        "E4/C 17/25) had been read, for the misses of those cells (53ea30a); the logged sweep's own rule "
        "(most successes with every completion under 0.2 s) picks 0.006, not 0.008",
        (0, 1, 2, 3),
        exposed=FIRST_BLOCK,
    ),
    Calibrated(
        "controller.catch_lead_time",
        0.005,
        "s",
        "fitted",
        "lead of the predicted catch over the servo's travel: refitted 0.03 -> 0.005 after the first results "
        "on seeds 100-104 had been read (e7716de, then 13b17c3 and 53ea30a)",
        (0, 1, 2, 3),
        exposed=FIRST_BLOCK,
    ),
    Calibrated(
        "controller.max_joint_rate",
        100.0,
        "rad/s",
        "physical",
        "twice the fastest joint rate of the simulated hand in a regrasp (54 rad/s at the release): encoder glitches "
        "beyond; added (c6d9aae) after the realistic loop's results on seeds 100-104 had been read (e7716de)",
        exposed=FIRST_BLOCK,
    ),
    Calibrated(
        "controller.compensate_delay",
        True,
        "",
        "fitted",
        "servo on the joints predicted over the known 2 ms loop delay (its length is physical, its use was chosen)",
        (0, 1, 2, 3),
    ),
)

#: Defaults that had no declaration before issue 22 (each chosen when its code was written,
#: before any run on seeds 100-104, and kept while the campaigns ran on seed 0).
_SET_WITH_THE_CODE: tuple[Calibrated, ...] = (
    Calibrated(
        "camera.pixel_size",
        _CAM.pixel_size,
        "m/px",
        "physical",
        "the paper's 528 x 490 px image over a field of about 0.13 m",
        paper_value="528 x 490 px",
        paper_source="section 5, the Basler ace 800-510uc",
    ),
    Calibrated(
        "camera.centroid_noise_px, camera.edge_noise_px",
        (_CAM.centroid_noise_px, _CAM.edge_noise_px),
        "px",
        "physical",
        "assumed noise of a binarised blob's centroid and of its edges (the paper gives none)",
    ),
    Calibrated(
        "controller.rotate_speed, controller.catch_speed, controller.hold_speed",
        (_C.rotate_speed, _C.catch_speed, _C.hold_speed),
        "rad/s",
        "fitted",
        "joint reference speeds (eq. 13's cap, the catch, the press into the hold): set with the controller "
        "(8170e4d) and kept while its campaign ran on seed 0; the paper gives none",
        _WATCHED,
    ),
    Calibrated(
        "controller.catch_squeeze",
        _C.catch_squeeze,
        "m",
        "paper",
        "the catch targets on the faces: the paper's (x_init, Oy +- D/2)",
        paper_value=0.0,
        paper_source="section 3.3",
    ),
    Calibrated(
        "controller.grasp_duration",
        _C.grasp_duration,
        "s",
        "fitted",
        "grasping before rotating: set with the controller (8170e4d), kept on seed 0",
        _WATCHED,
    ),
    Calibrated(
        "controller.torque_limit, controller.speed_limit, controller.accel_limit",
        (_C.torque_limit, _C.speed_limit, _C.accel_limit),
        "N m, rad/s, rad/s^2",
        "physical",
        "assumed limits of the high-speed hand's joints (the paper gives none; its hand closes in 0.1 s)",
    ),
    Calibrated("plant.timestep", _P.timestep, "s", "numerical", "MuJoCo's step: ten per 1 ms control cycle"),
    Calibrated(
        "InHandConfig.max_camera_age_ns",
        int(_native.InHandController.defaults(0.05)["max_camera_age_ns"]),
        "ns",
        "physical",
        "native constant: the oldest camera frame eq. 13 may roll the cube by, ten times the nominal age "
        "(latency 1 ms + a 700 fps frame + a tick); past it the rotation holds",
    ),
    Calibrated(
        "randomization.position, randomization.angle_deg",
        (_R.position, _R.angle_deg),
        "m, deg",
        "physical",
        "assumed placement error of the cube by hand (the paper gives its initial position only)",
    ),
    Calibrated(
        "judge.settle_rate_deg_s, judge.settle_speed",
        (_J.settle_rate_deg_s, _J.settle_speed),
        "deg/s, m/s",
        "fitted",
        "success rule: the cube counts at rest below these (set with the judge, 5db7743, on seed 0); the paper "
        "gives no rule beyond 'regrasped' and 'completed in less than 0.2 s'",
        _WATCHED,
    ),
    Calibrated(
        "duration",
        0.4,
        "s",
        "numerical",
        "a trial's length after rotating starts: twice the paper's completion bound, so a slow regrasp is "
        "measured, not cut",
        paper_value=0.2,
        paper_source="abstract: 'each regrasping was completed in less than 0.2 s'",
    ),
)

#: Fields that say what to run, not how the hand, the cube or the judge behave.
_ROBUSTNESS_FACTOR = (
    "the robustness sweep's factor: the plant alone moves from what the controller is told (1: unchanged)"
)

RUN_SETTINGS: dict[str, str] = {
    "repetitions": "the paper's 5 per object and setting",
    "seed": "the campaign's seed (its role: regrasp.core.calibration.seed_role)",
    "objects": "the paper's Table 1 cubes, sizes and masses as printed",
    "settings": "the paper's Table 2 initial positions",
    "catch_rule": "which catch rule to run: the project's (default) or the paper's, both reported",
    "engine": "which physics engine: MuJoCo (default) or rapier, both reported",
    "camera.mode": "the camera model or rendered images: a variant, not a value",
    "camera.occlusion": "the fingertips' occlusion on (realistic) or off (the ideal loop)",
    "plant.size_scale": _ROBUSTNESS_FACTOR,
    "plant.mass_scale": _ROBUSTNESS_FACTOR,
    "plant.actuator_scale": _ROBUSTNESS_FACTOR,
}

_E = EstimatorSection()
#: The seeds the state estimator (catch_rule = "estimator") was developed and tuned on:
#: benches/inhand_belief.py on seeds 20-24 (60 trials a camera, 120 fps / 20 ms, 60 fps /
#: 30 ms, 700 fps / 1 ms), checked on seeds 25-29, the sensing sweep on seed 30.
_ESTIMATOR_SEEDS = tuple(range(20, 40))

#: The state estimator's model (catch_rule = "estimator"). Tried at 60 fps / 30 ms on seeds
#: 20-24 (60 trials each; the other values as finally chosen unless named): the first
#: defaults (camera 0.57 deg, free psd 1000, friction 0.2, no release loss) 37/60; friction
#: 0.3 and the rate held at 0 before the first frame 48/60; free psd 1e4 / 100 / 10: 33 / 52 /
#: 53; camera 1.5 deg with psd 100: 55; kinematics' rate noise 5 / 1 rad/s: 44 / 55; the
#: release loss (0.9 +- 0.05): 58/60 (120 fps / 20 ms: 60/60). On seeds 25-29: 60/60 at
#: 60 / 30, 59/60 at 120 / 20, 59/60 at 700 / 1 (vision_timed there: 59/60).
_ESTIMATOR: tuple[Calibrated, ...] = (
    Calibrated(
        "estimator.camera_angle_std_deg",
        _E.camera_angle_std_deg,
        "deg",
        "fitted",
        "a frame's angle noise in the filter: 0.57 deg (near the camera model's) and 1.5 deg tried; 1.5 kept "
        "(frames while the tips cover the cube err by more)",
        _ESTIMATOR_SEEDS,
    ),
    Calibrated(
        "estimator.rolling_rate_std",
        _E.rolling_rate_std,
        "rad/s",
        "fitted",
        "noise of the rolling kinematics' rate from the filtered encoder rates: 1, 2, 5 tried",
        _ESTIMATOR_SEEDS,
    ),
    Calibrated(
        "estimator.rolling_accel_psd",
        _E.rolling_accel_psd,
        "rad^2/s^3",
        "fitted",
        "the rolling cube's acceleration: chosen once (about 900 deg/s reached in 15 ms), not varied",
        _ESTIMATOR_SEEDS,
    ),
    Calibrated(
        "estimator.free_accel_psd",
        _E.free_accel_psd,
        "rad^2/s^3",
        "fitted",
        "the free cube's unmodelled acceleration: 10, 100, 1000, 1e4 tried",
        _ESTIMATOR_SEEDS,
    ),
    Calibrated(
        "estimator.free_spin_friction",
        _E.free_spin_friction,
        "",
        "fitted",
        "free spin's deceleration x side / g: the ground truth's median from the release to the catch is "
        "0.297 (seeds 20-24, every camera; benches/inhand_belief.py)",
        _ESTIMATOR_SEEDS,
    ),
    Calibrated(
        "estimator.release_rate_retained",
        _E.release_rate_retained,
        "",
        "fitted",
        "share of its rate the cube keeps as the tips leave it: the ground truth's median 5-15 ms after the "
        "release, friction added back, is 0.90 (p10 0.84, p90 0.97; seeds 20-22, 700 fps)",
        _ESTIMATOR_SEEDS,
    ),
    Calibrated(
        "estimator.release_rate_spread",
        _E.release_rate_spread,
        "",
        "fitted",
        "standard deviation of that share: about half the p10-p90 spread above",
        _ESTIMATOR_SEEDS,
    ),
    Calibrated(
        "estimator.initial_angle_std_deg",
        _E.initial_angle_std_deg,
        "deg",
        "physical",
        "the cube is placed within +-1 deg (randomization.angle_deg) of 0; not varied",
    ),
    Calibrated(
        "estimator.max_angle_std_deg",
        _E.max_angle_std_deg,
        "deg",
        "fitted",
        "eq. 13 holds while the angle is less certain than this: chosen once, never reached after the first frame",
        _ESTIMATOR_SEEDS,
    ),
    Calibrated(
        "estimator.catch_with_friction",
        _E.catch_with_friction,
        "",
        "fitted",
        "the predicted catch with the free spin's friction over the tips' travel (true, the first design) or the "
        "estimated rate held over it (false, as the camera rules predict). Chosen after the evaluation on seeds "
        "4100-4104 showed completions up to 0.344 s: the friction-aware trigger waits until the cube has nearly "
        "coasted to the target (cube A stops near 87 deg, caught at 0.2-0.25 s), where the linear one sends the "
        "tips early to push it on. Rule fixed before the runs: most successes over the three cameras with every "
        "completion under 0.25 s. Seeds 20-21, 60 trials a seed and camera (120 fps / 20 ms, 60 / 30, 700 / 1): "
        "false 119/120, 120/120, 119/120, max completion 0.220, 0.248, 0.219 s; true 119/120, 118/120, 118/120, "
        "max 0.274, 0.315, 0.271 s",
        (20, 21),
        exposed=tuple(range(4100, 4105)),
    ),
)

CALIBRATION: tuple[Calibrated, ...] = superseded(_IDEAL_LOOP, _REALISTIC_LOOP) + _SET_WITH_THE_CODE + _ESTIMATOR
