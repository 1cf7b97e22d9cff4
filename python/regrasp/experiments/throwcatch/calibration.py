"""The throw-and-catch experiment's calibrated parameters: every default somebody chose,
how, and on which campaign seeds (:mod:`regrasp.core.calibration`). The paper
gives no numbers for its throw, camera or tolerances; values are read from the config's
defaults, so that this list cannot drift from them."""

from __future__ import annotations

from regrasp.core.calibration import Calibrated
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.throwcatch.config import (
    TICK_COMPUTE_S,
    CameraSection,
    ControllerSection,
    GraspChangeSection,
    IdentificationSection,
    JudgeSection,
    RandomizationSection,
    RefinementSection,
    ThrowSection,
)

__all__ = ["CALIBRATION", "RUN_SETTINGS"]

_I = IdentificationSection()
_T, _G, _C, _CAM, _R, _F, _J = (
    ThrowSection(),
    GraspChangeSection(),
    ControllerSection(),
    CameraSection(),
    RandomizationSection(),
    RefinementSection(),
    JudgeSection(),
)
#: Seed 0 and the seeds 1-3 the README's "seeds 1, 2 and 3 give the same picture" looked at.
_WATCHED = (0, 1, 2, 3)

CALIBRATION: tuple[Calibrated, ...] = (
    Calibrated("camera.fps", _CAM.fps, "Hz", "paper", "the paper's RGB camera"),
    Calibrated("camera.latency", _CAM.latency, "s", "paper", "a pose tracker's latency, of the paper's order"),
    Calibrated("camera.position_noise", _CAM.position_noise, "m", "physical", "a FoundationPose-class tracker at rest"),
    Calibrated(
        "camera.rotation_noise_deg",
        _CAM.rotation_noise_deg,
        "deg",
        "physical",
        "a FoundationPose-class tracker at rest",
    ),
    Calibrated("controller.close_lead", _C.close_lead, "s", "physical", "the jaws' travel time, measured on the plant"),
    Calibrated(
        "throw.vertical_speed", _T.vertical_speed, "m/s", "fitted", "a 13 cm toss the arm's torques allow", _WATCHED
    ),
    Calibrated("throw.grasp_change.dz", _G.dz, "m", "fitted", "the desired change of grasp", _WATCHED),
    Calibrated("throw.grasp_change.pitch_deg", _G.pitch_deg, "deg", "fitted", "the desired change of grasp", _WATCHED),
    Calibrated("controller.kp", _C.kp, "1/s^2", "fitted", "computed-torque gain, every joint", _WATCHED),
    Calibrated("controller.kd", _C.kd, "1/s", "fitted", "critically damped with kp", _WATCHED),
    Calibrated("refinement.gain", _F.gain, "", "fitted", "r_{k+1} = r_k + gain e_k", _WATCHED),
    Calibrated("randomization.grasp_x", _R.grasp_x, "m", "fitted", "spread of the initial grasp", _WATCHED),
    Calibrated(
        "randomization.grasp_pitch_deg", _R.grasp_pitch_deg, "deg", "fitted", "spread of the initial grasp", _WATCHED
    ),
    Calibrated(
        "judge.position_tolerance",
        _J.position_tolerance,
        "m",
        "fitted",
        "set just under the first throw's systematic 4.8 mm error on seed 0 under the ideal loop. Under the "
        "realistic loop (the quick campaign on development seed 150: evaluation_trials 4, baseline_trials 0, "
        "refinement.iterations 4, so 8 refinement and 8 evaluation throws of the cube and the box) the "
        "first throws fail at 4.26 mm across the fingers (box) and 3.27 deg (cube), and the refined throws' "
        "grasp errors reach 3.95 mm along the fingers (box) and 2.26 mm across them: the 4 mm covers the "
        "refined scatter with 0.05 mm to spare, so 'refinement helps' rests on a thin margin",
        _WATCHED,
    ),
    Calibrated(
        "judge.angle_tolerance_deg", _J.angle_tolerance_deg, "deg", "fitted", "grasp error about the jaw axis", _WATCHED
    ),
    declared_compute(TICK_COMPUTE_S, "benches/throwcatch.rs: throwcatch_tick_throwing"),
    # The servos' encoders and bus.
    Calibrated("encoders.noise_ticks", 0.5, "ticks", "physical", "Dynamixel signal noise before digitising"),
    Calibrated("encoders.delay_steps", 1, "control periods", "physical", "the previous bus cycle's reading"),
    Calibrated(
        "encoders.command_delay_steps", 1, "control periods", "physical", "torques written at the next bus cycle"
    ),
    # Defaults that had no declaration before issue 22: each set with its code (60b3718 and
    # after), before any run on seeds 100-104, and kept while the campaign ran on seeds 0-3.
    Calibrated(
        "throw.release_position, throw.throw_duration, throw.start_drop",
        (*_T.release_position, _T.throw_duration, _T.start_drop),
        "m, s, m",
        "fitted",
        "where and how fast the arm throws: a toss the arm's torques allow (the paper gives none)",
        _WATCHED,
    ),
    Calibrated(
        "throw.grasp_change.dx", _G.dx, "m", "fitted", "the desired change of grasp: none along the fingers", _WATCHED
    ),
    Calibrated(
        "controller.torque_margin, controller.open_lead, controller.observe_time",
        (_C.torque_margin, _C.open_lead, _C.observe_time),
        "-, s, s",
        "fitted",
        "the plan's share of the torque limits, the jaws' opening lead, the settling before the start frames",
        _WATCHED,
    ),
    Calibrated(
        "controller.start_frames, controller.samples_per_tick",
        (_C.start_frames, _C.samples_per_tick),
        "frames, samples",
        "numerical",
        "frames averaged into X^O(0); Algorithm 1's samples computed per 1 ms tick",
    ),
    Calibrated(
        "camera.exposure, camera.max_blur",
        (_CAM.exposure, _CAM.max_blur),
        "s, m",
        "physical",
        "an RGB camera's exposure and the largest motion blur its tracker still locks on (assumed)",
    ),
    Calibrated("randomization.grasp_z", _R.grasp_z, "m", "fitted", "spread of the initial grasp", _WATCHED),
    Calibrated(
        "judge.min_force, judge.max_relative_speed, judge.hold_time",
        (_J.min_force, _J.max_relative_speed, _J.hold_time),
        "N, m/s, s",
        "fitted",
        "success rule: each pad pushes this hard, the object moves this slowly against the gripper, for this "
        "long after the apex (the paper counts a catch without figures)",
        _WATCHED,
    ),
    Calibrated(
        "identification.prior_relative_error, identification.passes, identification.duration",
        (_I.prior_relative_error, _I.passes, _I.duration),
        "-, passes, s",
        "numerical",
        "the identification's prior error, its excitation passes and their length",
    ),
    Calibrated(
        "refinement.max_translation, refinement.max_pitch_deg",
        (_F.max_translation, _F.max_pitch_deg),
        "m, deg",
        "fitted",
        "bounds of the refinement's residual",
        _WATCHED,
    ),
)

#: Fields that say what to run, not how the arm, the object or the judge behave.
_ROBUSTNESS_FACTOR = (
    "the robustness sweep's factor: the plant alone moves from what the controller is told (1: unchanged)"
)

RUN_SETTINGS: dict[str, str] = {
    "seed": "the campaign's seed (its role: regrasp.core.calibration.seed_role)",
    "objects": "the thrown objects (a cube and a box of this project: the paper names none)",
    "controller.model": "which dynamics model the controller plans with: the identified one, or a variant",
    "identification.prior_seed": "the seed of the prior's error draw",
    "identification.seed": "the seed of the excitation's noise",
    "refinement.iterations": "how many refinement throws are run",
    "refinement.randomize_grasp": "refinement throws drawn like the evaluation's (a variant switch)",
    "evaluation_trials": "how many evaluation throws are run",
    "baseline_trials": "how many throws without refinement are run",
    "tracking_check": "whether the tracking check runs",
    "plant.mass_scale": _ROBUSTNESS_FACTOR,
    "plant.size_scale": _ROBUSTNESS_FACTOR,
    "plant.friction_scale": _ROBUSTNESS_FACTOR,
}
