"""The spin experiment's calibrated parameters: every value somebody chose, how, and on
which campaign seeds (:mod:`regrasp.core.calibration`)."""

from __future__ import annotations

from regrasp.core.calibration import Calibrated
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.spin.config import TICK_COMPUTE_S

__all__ = ["CALIBRATION"]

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
)
