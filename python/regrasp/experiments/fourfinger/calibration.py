"""The four-finger experiment's calibrated parameters: every value somebody chose, how,
and on which campaign seeds (:mod:`regrasp.core.calibration`)."""

from __future__ import annotations

from regrasp.core.calibration import Calibrated
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.fourfinger.config import TICK_COMPUTE_S
from regrasp.experiments.fourfinger.grasp_force import PAPER_GRASP_FORCE, margin
from regrasp.experiments.fourfinger.judge import DETREND_S
from regrasp.experiments.fourfinger.transitions import GRASPS

__all__ = ["CALIBRATION"]

CALIBRATION: tuple[Calibrated, ...] = (
    Calibrated("kp, kd, ki", (1500.0, 30.0, 20.0), "1/s^2, 1/s, 1/s^3", "paper", "the paper's PID gains at 2 ms"),
    Calibrated(
        "grasp_force",
        PAPER_GRASP_FORCE,
        "N",
        "paper",
        "h_g of section 5.3, the paper's pipe's (the config's grasp_force with regrasp.grasp_force unset, the "
        "default): another pipe gets the law's h_g, the least force that keeps every contact of the campaign's "
        "grasps inside its cone under the pipe's weight, times the grasp force margin",
    ),
    Calibrated(
        "grasp force margin",
        round(margin(GRASPS), 6),
        "-",
        "paper",
        "h_g over the least force (grasp_force.py): the paper's 1.5 N over the least force its pipe needs in the "
        "campaign's grasps on this hand, from the static cone check on the nominal contacts (no simulation), so "
        "that the paper's pipe keeps the paper's h_g",
    ),
    Calibrated(
        "vibration_window",
        3.0,
        "s",
        "paper",
        "the vibration RMS's window, the same in both modes from the start of the transition: the paper's 2 s "
        "shift and the 1 s the earlier window kept after it (chosen before any run with it)",
    ),
    Calibrated(
        "vibration detrend",
        DETREND_S,
        "s",
        "physical",
        "the vibration's trend, a moving median over 0.1 s: far shorter than the 2 s shift, longer than a "
        "switch's ringing (chosen before any run with it)",
    ),
    Calibrated(
        "instantaneous_approach",
        "true",
        "-",
        "paper",
        "the instantaneous switch's joining finger makes the smooth shift's approach before the switch: the "
        "paper's baseline passes through the four-finger grasp, and both modes start from the same contact",
    ),
    Calibrated("object.mass", 0.2182, "kg", "paper", "the PVC pipe of section 5.3"),
    Calibrated("object.diameter", 0.070, "m", "paper", "the PVC pipe of section 5.3"),
    Calibrated("object.length", 0.135, "m", "paper", "the PVC pipe of section 5.3"),
    Calibrated("object.friction", 0.686, "-", "paper", "the PVC pipe against the fingertips, section 5.3"),
    Calibrated(
        "hand azimuths",
        (180.0, 35.0, 0.0, -35.0),
        "deg",
        "physical",
        "thumb and finger contact azimuths, chosen from a static search of the grasps' friction angles (no simulation)",
    ),
    Calibrated(
        "contact heights",
        (0.02, 0.02, 0.04, 0.02),
        "m",
        "physical",
        "thumb, index, middle, ring contacts above the pipe's centre: the middle finger 20 mm higher, so that "
        "the grasps {1,2,3} and {1,3,4} are both inside their friction cones (the same static search)",
    ),
    Calibrated("armature", 2e-3, "kg m^2", "physical", "a 17 g, 6 mm rotor behind the 1/80 gear"),
    Calibrated("torque_limit", 0.75, "N m", "physical", "3 x rated torque of a 1.4 W servo x 80 x 70 %"),
    Calibrated(
        "joint friction, damping",
        (0.005, 0.01),
        "N m, N m s/rad",
        "physical",
        "guessed harmonic-drive losses; the paper gives none",
    ),
    Calibrated(
        "kf",
        5.0,
        "1/s",
        "fitted",
        "grasp-force integral gain: set once, kept after the first closed-loop trials of the headline regrasps "
        "(unrandomised, trial seeds 0 and 100: noise only)",
        seeds=(0,),
    ),
    Calibrated(
        "idle finger gap",
        5e-4,
        "m",
        "fitted",
        "fingers out of the grasp wait this far off the pipe: chosen after a resting idle finger's touches "
        "kicked the friction angles of the lift above atan(mu) (seed 0)",
        seeds=(0,),
    ),
    Calibrated(
        "approach_force, approach_time, approach_damping",
        (0.5, 0.5, 0.3),
        "N, s, N m s/rad",
        "fitted",
        "the joining finger is pushed to the pipe over the 0.5 s before t0 by a force ramping "
        "to 0.5 N, its joints damped (since instantaneous_approach, the same before the switch): 0.2 N first "
        "(seed 0), raised to 0.5 N after the joining finger touched at "
        "0.2 N and reached its friction cone (joint dry friction leaves ~0.1 N tangential at rest)",
        seeds=(0,),
    ),
    Calibrated(
        "contact_force_threshold",
        0.1,
        "N",
        "physical",
        "a finger counts in the pose estimate while its F/T sensor reads this push: 5 x the sensor noise",
    ),
    Calibrated(
        "noslip_iterations",
        10,
        "-",
        "fitted",
        "MuJoCo's no-slip solver, added after seeing 0.1 mm/s creep of tips inside their cones (seed 0)",
        seeds=(0,),
    ),
    declared_compute(
        TICK_COMPUTE_S, "benches/fourfinger.rs: fourfinger_tick_shifting (the slower tick; initial 3.65 us)"
    ),
)
