"""The four-finger experiment's calibrated parameters: every value somebody chose, how,
and on which campaign seeds (:mod:`regrasp.core.calibration`)."""

from __future__ import annotations

from regrasp.core.calibration import FIRST_BLOCK, Calibrated
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.fourfinger.config import TICK_COMPUTE_S, FourFingerConfig
from regrasp.experiments.fourfinger.grasp_force import PAPER_GRASP_FORCE, margin
from regrasp.experiments.fourfinger.judge import DETREND_S
from regrasp.experiments.fourfinger.transitions import GRASPS

__all__ = ["CALIBRATION", "RUN_SETTINGS"]

_F = FourFingerConfig()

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
        "thumb and finger contact azimuths, chosen from a static search of the grasps' friction angles (no "
        "simulation); the search was made (7e19ad7) after the coplanar hand's results on seeds 100-102 had been "
        "read (d5ea7b5, e7716de: two of the four transitions refused)",
        exposed=FIRST_BLOCK[:3],
    ),
    Calibrated(
        "contact heights",
        (0.02, 0.02, 0.04, 0.02),
        "m",
        "physical",
        "thumb, index, middle, ring contacts above the pipe's centre: the middle finger 20 mm higher, so that "
        "the grasps {1,2,3} and {1,3,4} are both inside their friction cones (the same static search, 7e19ad7, "
        "after seeds 100-102 had been read)",
        exposed=FIRST_BLOCK[:3],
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
        "(unrandomised, trial seeds 0 and 100: noise only); seed 100 is an evaluation seed of then",
        seeds=(0,),
        exposed=(100,),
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
        "(seed 0), raised to 0.5 N after the joining finger touched at 0.2 N and reached its friction cone "
        "(joint dry friction leaves ~0.1 N tangential at rest); the approach was added (fourbeh, merged "
        "79473a9) after seeds 100-102 showed smooth rotations of 1.15-1.50 deg",
        seeds=(0,),
        exposed=FIRST_BLOCK[:3],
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
    # Defaults that had no declaration before issue 22.
    Calibrated(
        "regrasp.t0, regrasp.tf", (_F.regrasp.t0, _F.regrasp.tf), "s", "paper", "the shift from 6 to 8 s, section 5.3"
    ),
    Calibrated(
        "lift.height, lift.start, lift.duration, lift.hold",
        (_F.lift.height, _F.lift.start, _F.lift.duration, _F.lift.hold),
        "m, s, s, s",
        "paper",
        "the 20 mm lift of section 5.3; its start, length and hold are this project's",
    ),
    Calibrated(
        "sensors.encoder_counts, sensors.force_resolution, sensors.force_noise, sensors.force_range, "
        "sensors.force_latency_ms",
        (
            _F.sensors.encoder_counts,
            _F.sensors.force_resolution,
            _F.sensors.force_noise,
            _F.sensors.force_range,
            _F.sensors.force_latency_ms,
        ),
        "counts, N, N, N, ms",
        "physical",
        "a 2048-line encoder behind the 1/80 gear, a fingertip F/T sensor's resolution, noise, range and latency "
        "(assumed: the paper gives none)",
    ),
    Calibrated(
        "random.mass, random.friction, random.contact_height, random.contact_azimuth_deg, random.force_noise_scale",
        (
            _F.random.mass,
            _F.random.friction,
            _F.random.contact_height,
            _F.random.contact_azimuth_deg,
            *_F.random.force_noise_scale,
        ),
        "-, -, m, deg, -",
        "physical",
        "assumed spreads of the campaign's repetitions",
    ),
    Calibrated(
        "release_time", _F.release_time, "s", "numerical", "the fixture lets go of the pipe before the lift starts"
    ),
    Calibrated(
        "judge: a run the loop's safe stop ended is 'stopped'",
        "run.stop == 'fault'",
        "-",
        "fitted",
        "success rule: chosen after the fault campaign on seed 150 read 1/6 for hold-policy overruns with the "
        "earlier rule (the series' length); no nominal trial changed",
        exposed=(150,),
    ),
)


#: Fields that say what to run, not how the hand, the pipe or the judge behave.
_ROBUSTNESS_FACTOR = (
    "the robustness sweep's factor: the plant alone moves from what the controller is told (1: unchanged)"
)

RUN_SETTINGS: dict[str, str] = {
    "seed": "the campaign's seed (its role: regrasp.core.calibration.seed_role)",
    "repetitions": "randomised trials per transition and mode",
    "regrasp.switch_time": "None: the instantaneous switch in the middle of [t0, tf], the paper's 7 s (section 5.3)",
    "plant.mass_scale": _ROBUSTNESS_FACTOR,
    "plant.diameter_scale": _ROBUSTNESS_FACTOR,
    "plant.friction_scale": _ROBUSTNESS_FACTOR,
    "plant.actuator_scale": _ROBUSTNESS_FACTOR,
    "regrasp.grasp_force": "unset: h_g from the pipe (grasp_force, declared); set, a fixed h_g the user chooses",
}
