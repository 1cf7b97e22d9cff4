"""One in-hand regrasp trial on the rapier plant (``engine = "rapier"``): the same Rust
controller, sensors, lockstep driver and judge as the MuJoCo trial
(:mod:`regrasp.experiments.inhand.trial`), and the same random draws from the seed
(frictions, initial pose, camera and encoder noise), on
:class:`regrasp._native.RapierInHandPlant` (``crates/sim-rapier``: rapier3d, f64,
enhanced determinism) instead of MuJoCo.

The camera is the pose camera's noise model only: the image camera renders MuJoCo's scene
and has no rapier counterpart (the config refuses ``camera.mode = "image"`` with rapier).
Ground truth is read from the plant at each control tick, after the command.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from regrasp._native import InHandController, RapierInHandPlant
from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.inhand import sensing
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.inhand.result import SERIES, controller_record, initial_pose, judged
from regrasp.experiments.lockstep import Recorder
from regrasp.faults.timing import TickTiming
from regrasp.kinematics import PlanarFinger
from regrasp.plants.two_finger_hand import HandParameters

__all__ = ["build_rapier_plant", "run_rapier_trial"]

CONTROL_PERIOD_NS = sensing.CONTROL_PERIOD_NS


def build_rapier_plant(
    trial: InHandTrial, rng: np.random.Generator
) -> tuple[RapierInHandPlant, tuple[float, float, float]]:
    """The rapier plant with this repetition's frictions and the cube's randomised initial
    pose, drawn in the MuJoCo trial's order (table friction, tip friction, x, y, angle)."""
    p, r = trial.plant, trial.randomization

    def spread() -> float:
        return 1.0 + float(rng.uniform(-r.friction_spread, r.friction_spread))

    table_friction = p.table_friction * spread()
    tip_friction = p.tip_friction * spread()
    plant = RapierInHandPlant(
        trial.object.size,
        trial.object.mass,
        table_friction=table_friction,
        tip_friction=tip_friction,
        armature=p.armature,
        torque_limit=trial.controller.torque_limit,
        substep_ns=int(round(p.timestep * 1e9)),
    )
    return plant, initial_pose(trial, rng)


def run_rapier_trial(
    trial: InHandTrial, seed: int, *, on_tick: Callable[[RapierInHandPlant, int], None] | None = None
) -> TrialResult:
    """Runs one regrasp on rapier and judges it. ``on_tick(plant, t_ns)`` is called after
    every control tick; it must not change the plant."""

    if trial.camera.mode != "model":
        raise ValueError(f"camera.mode {trial.camera.mode!r} needs MuJoCo's renderer; engine 'rapier' has only 'model'")
    plant_rng, camera_rng, encoder_rng = trial_rngs(seed, 3)
    plant, (x0, y0, th0) = build_rapier_plant(trial, plant_rng)
    grasp_x = trial.setting.cog_x + trial.setting.grasp_offset
    plant.place((x0, y0), th0, grasp_x)

    encoders = sensing.joint_encoders(trial, encoder_rng)
    # The rapier hand has the MuJoCo hand's geometry (crates/sim-rapier).
    hand = HandParameters()
    camera = sensing.camera(trial, camera_rng, hand.tip_radius)
    actuation = sensing.command_delay(trial)
    fingers = {
        side: PlanarFinger(hand.l1, hand.l2, hand.tip_radius, hand.base_offset, side) for side in ("left", "right")
    }
    controller = InHandController(trial.native_controller_config(trial.object.size))  # type: ignore[arg-type]
    grasp_ns = int(round(trial.controller.grasp_duration * 1e9))
    total_ns = grasp_ns + int(round(trial.duration * 1e9))
    recorder = Recorder(SERIES, total_ns // CONTROL_PERIOD_NS + 1)
    rows = recorder.rows
    c_pose, c_twist, c_q = recorder.columns("x", 3), recorder.columns("omega", 2), recorder.columns("q_left1", 4)
    c_theta, c_torque, c_rest = recorder.column("theta"), recorder.columns("tau_left1", 4), recorder.columns("phase", 7)
    theta = [th0]

    expose = sensing.exposure(camera, plant, fingers)

    def control(k: int, t_ns: int) -> bool:
        joints, estimate = sensing.readings(k, t_ns, plant, encoders, camera, controller)
        torque = controller.update(t_ns, joints, estimate)
        actuate(torque)
        # The record: ground truth (the yaw unwrapped tick by tick), the command, and what
        # the controller saw and believes.
        x, y, z, yaw = plant.cube_pose()
        twist = plant.cube_velocity()
        theta[0] += (yaw - theta[0] + np.pi) % (2 * np.pi) - np.pi
        row = rows[k]
        row[0] = (t_ns - grasp_ns) * 1e-9
        row[c_pose] = (x, y, z)
        row[c_theta] = theta[0]
        row[c_twist] = (twist[5], np.hypot(twist[0], twist[1]))
        row[c_q] = plant.joint_positions()
        row[c_torque] = torque
        row[c_rest] = controller_record(controller, plant.finger_forces_pair(), estimate)
        if on_tick is not None:
            on_tick(plant, t_ns)
        return False

    timing = TickTiming.of(trial.control_timing, CONTROL_PERIOD_NS)
    driver, actuate = sensing.lockstep(plant, trial, timing, actuation.ticks, expose)
    run = driver.run(control, total_ns + 1)

    series = recorder.series(run.ticks)
    return judged(series, trial, controller, grasp_ns, camera)
