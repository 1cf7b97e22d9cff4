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
    JudgeSection,
    RandomizationSection,
    RefinementSection,
    ThrowSection,
)

__all__ = ["CALIBRATION"]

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
        "just under the first throw's systematic 4.8 mm error on seed 0: 'refinement helps' rests on it",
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
)
