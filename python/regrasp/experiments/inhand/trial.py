"""One in-hand regrasp trial in MuJoCo ("Dynamic In-Hand Regrasping Using a High-Speed
Robot Hand and High-Speed Vision"), on the lockstep driver
(:mod:`regrasp.experiments.lockstep`):

* ``camera`` at ``camera.fps`` (first at equal instants): a frame exposed at ``t`` is an
  estimate of the cube's centroid and orientation, pushed into a delay line that makes
  it visible at ``t + camera.latency``;
* ``control`` at 1 kHz: encoder readings (quantised, noisy, ``encoders.delay_steps``
  periods late) and the newest visible camera estimate go to the Rust controller, whose
  joint torques act ``command_delay_steps`` periods later
  (:class:`regrasp.experiments.actuation.CommandDelay`) and are held until the next ones.
  The camera does not see through the fingertips (``camera.occlusion``,
  :mod:`regrasp.sensors.occlusion`).

Loop time 0 is the start of grasping; rotating starts ``controller.grasp_duration``
later, and every time reported (series, completion) counts from there, as the paper's
figures do. The controller never sees the simulator's state; the judge
(:mod:`regrasp.experiments.inhand.judge`) reads only ground truth.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from regrasp import RegraspError, _native
from regrasp._native import InHandController
from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.fault_session import FaultSession
from regrasp.experiments.inhand import sensing
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.inhand.rapier_trial import run_rapier_trial
from regrasp.experiments.inhand.result import SERIES, controller_record, initial_pose, judged
from regrasp.experiments.lockstep import LockstepRun, Recorder, native_tick_allowed
from regrasp.plants.two_finger_hand import (
    CONTACT_WIDTH,
    ContactParameters,
    HandParameters,
    TwoFingerHandPlant,
    finger_forces_of,
)
from regrasp.sensors.encoders import Encoder
from regrasp.sensors.image_moments import ImageMoments
from regrasp.sensors.pose_camera import PlanarPoseEstimator, PoseCamera

CONTROL_PERIOD_NS = sensing.CONTROL_PERIOD_NS


def build_plant(trial: InHandTrial, rng: np.random.Generator) -> tuple[TwoFingerHandPlant, tuple[float, float, float]]:
    """The plant with this repetition's frictions, and the cube's randomised initial pose."""
    p, r = trial.plant, trial.randomization

    def spread() -> float:
        return 1.0 + float(rng.uniform(-r.friction_spread, r.friction_spread))

    contact = ContactParameters(
        timestep=p.timestep,
        table_friction=p.table_friction * spread(),
        tip_friction=p.tip_friction * spread(),
        tip_solref=(p.tip_solref, 1.0),
    )
    hand = HandParameters(armature=p.armature, torque_limit=trial.controller.torque_limit * p.actuator_scale)
    plant = TwoFingerHandPlant(trial.plant_size, trial.plant_mass, hand=hand, contact=contact)
    return plant, initial_pose(trial, rng)


def run_trial(
    trial: InHandTrial,
    seed: int,
    *,
    on_tick: Callable[[TwoFingerHandPlant, int], None] | None = None,
    hook: ControlHook | None = None,
) -> TrialResult:
    """Runs one regrasp and judges it. ``on_tick(plant, t_ns)`` is called after every
    control tick (for videos); it must not change the plant. ``hook`` may replace the
    controller's torques (:mod:`regrasp.experiments.control_hook`; measurements
    ``(joints, camera)`` as the controller's update takes them). With ``trial.engine ==
    "rapier"`` the trial runs on the rapier plant
    (:func:`regrasp.experiments.inhand.rapier_trial.run_rapier_trial`), without a hook."""
    if trial.engine == "rapier":
        if hook is not None:
            raise ValueError("a control hook runs on the MuJoCo plant only (engine = 'mujoco')")
        return run_rapier_trial(trial, seed, on_tick=on_tick)  # type: ignore[arg-type]
    plant_rng, camera_rng, encoder_rng = trial_rngs(seed, 3)
    plant, (x0, y0, th0) = build_plant(trial, plant_rng)
    grasp_x = trial.setting.cog_x + trial.setting.grasp_offset
    plant.place((x0, y0), th0, grasp_x)
    if hook is not None:
        hook.attach(plant)

    encoders = sensing.joint_encoders(trial, encoder_rng)
    faults = FaultSession(trial.faults, CONTROL_PERIOD_NS, trial.control_timing)
    encoders = faults.encoders(encoders)
    renderer = ImageMoments(plant.model, plant.data) if trial.camera.mode == "image" else None
    camera = faults.camera(sensing.camera(trial, camera_rng, plant.hand.tip_radius, renderer))
    controller = InHandController(trial.native_controller_config(trial.object.size))  # type: ignore[arg-type]
    grasp_ns = int(round(trial.controller.grasp_duration * 1e9))
    total_ns = grasp_ns + int(round(trial.duration * 1e9))
    recorder = Recorder(SERIES, total_ns // CONTROL_PERIOD_NS + 1)
    # The plant's state at each tick, copied whole, becomes the pose series after the run.
    raw = _RawState(recorder.capacity, plant)
    expose = sensing.exposure(camera, plant, plant.fingers)

    # The native tick, unless a hook or a per-tick callback acts, a fault wraps the sensors
    # or the caller watches the Python tick.
    parts = (trial, plant, controller, encoders, camera, faults, recorder, raw, grasp_ns, total_ns, expose)
    native = on_tick is None and hook is None and not faults.active and native_tick_allowed()
    run = _run_native(*parts) if native else _run_python(*parts, hook, on_tick)
    if renderer is not None:
        renderer.close()

    _fill_truth(recorder, plant, raw.qpos[: run.ticks], raw.qvel[: run.ticks], th0)
    series = recorder.series(run.ticks)
    torque = np.column_stack([series[f"tau_{j}"] for j in ("left1", "left2", "right1", "right2")])
    result = judged(series, trial, controller, grasp_ns, camera)
    fault_phase = controller.phase == "fault"
    return faults.annotate(result, run, torque=torque, limit=trial.controller.torque_limit, fault_phase=fault_phase)


class _RawState:
    """The plant's ``qpos`` and ``qvel`` at each tick, copied whole."""

    def __init__(self, capacity: int, plant: TwoFingerHandPlant) -> None:
        self.qpos = np.empty((capacity, plant.model.nq))
        self.qvel = np.empty((capacity, plant.model.nv))


def _run_python(
    trial: InHandTrial,
    plant: TwoFingerHandPlant,
    controller: InHandController,
    encoders: Any,
    camera: Any,
    faults: FaultSession,
    recorder: Recorder,
    raw: _RawState,
    grasp_ns: int,
    total_ns: int,
    expose: Callable[[int], None],
    hook: ControlHook | None,
    on_tick: Callable[[TwoFingerHandPlant, int], None] | None,
) -> LockstepRun:
    """The loop with the control tick in Python (a hook, a per-tick callback, or faults
    that wrap the sensors)."""
    rows = recorder.rows
    data = plant.data
    c_torque, c_rest = recorder.columns("tau_left1", 4), recorder.columns("phase", 7)

    def control(k: int, t_ns: int) -> bool:
        joints, estimate = sensing.readings(k, t_ns, plant, encoders, camera, controller)
        try:
            torque = controller.update(t_ns, joints, estimate)
        except (RegraspError, ValueError) as e:
            # A refused tick: the controller is in its fault phase (a safe stop) and holds
            # from the next tick; this one keeps the last command.
            faults.refused(t_ns, e)
            torque = rows[k - 1, c_torque].copy() if k else np.zeros(4)
        if hook is not None:
            torque = hook.act(k, t_ns, (joints, estimate), torque)
        actuate(torque)
        # The record: ground truth, the command, and what the controller saw and believes.
        raw.qpos[k] = data.qpos
        raw.qvel[k] = data.qvel
        row = rows[k]
        row[0] = (t_ns - grasp_ns) * 1e-9
        row[c_torque] = torque
        row[c_rest] = controller_record(controller, plant.finger_forces_pair(), estimate)
        if on_tick is not None:
            on_tick(plant, t_ns)
        return False

    driver, actuate = sensing.lockstep(plant, trial, faults.timing, trial.command_delay_steps, expose)
    return driver.run(control, total_ns + 1)


def _run_native(
    trial: InHandTrial,
    plant: TwoFingerHandPlant,
    controller: InHandController,
    encoders: Encoder,
    camera: PoseCamera,
    faults: FaultSession,
    recorder: Recorder,
    raw: _RawState,
    grasp_ns: int,
    total_ns: int,
    expose: Callable[[int], None],
) -> LockstepRun:
    """The loop with the native tick (:meth:`Lockstep.run_kernel`): the readings,
    commands and record of :func:`_run_python` without a hook (the fingers' forces from
    their contact sensors, :func:`finger_forces_of`)."""
    capacity = recorder.capacity
    views, sensed, command, recorded = plant.kernel_wiring()
    kernel = _native.TickKernel(
        views,
        sensed,
        encoders.bank,
        encoders.predrawn_noise(capacity),
        command,
        trial.command_delay_steps,
        recorded,
        PlanarPoseEstimator.width,
        capacity,
        controller,
        camera=camera.line,
        extra_width=1,
    )
    # The same driver and camera task; the kernel owns the actuation (its writer unused).
    driver, _ = sensing.lockstep(plant, trial, faults.timing, trial.command_delay_steps, expose)
    stepper = plant.native_stepper()
    run = driver.run_kernel(kernel, stepper, total_ns + 1)
    plant.steps_done(stepper)
    for t_ns, error in kernel.refusals():
        faults.refused(t_ns, error)
    out = kernel.rows()
    n = len(out)
    rows = recorder.rows
    # The kernel's t is t_ns * 1e-9, whose nearest integer in ns is t_ns again.
    tick_ns = np.rint(out[:, 0] * 1e9).astype(np.int64)
    rows[:n, 0] = (tick_ns - grasp_ns) * 1e-9
    rows[:n, recorder.column("phase")] = out[:, 1]
    nq, nv = raw.qpos.shape[1], raw.qvel.shape[1]
    raw.qpos[:n] = out[:, 2 : 2 + nq]
    raw.qvel[:n] = out[:, 2 + nq : 2 + nq + nv]
    at = 2 + nq + nv
    left, right = finger_forces_of(out[:, at : at + CONTACT_WIDTH])
    rows[:n, recorder.column("force_left")] = left
    rows[:n, recorder.column("force_right")] = right
    at += CONTACT_WIDTH
    rows[:n, recorder.columns("tau_left1", 4)] = out[:, at : at + 4]
    at += 8  # the command, then the encoder readings
    rows[:n, recorder.columns("camera_x", 3)] = out[:, at : at + 3]
    rows[:n, recorder.column("belief_theta")] = out[:, at + 3]
    return run


def _fill_truth(recorder: Recorder, plant: TwoFingerHandPlant, qpos: np.ndarray, qvel: np.ndarray, th0: float) -> None:
    """The ground-truth series from the recorded state, as the plant's accessors compute
    them: the cube's pose, its yaw unwrapped from ``th0`` tick by tick (``theta``), its
    spin rate and speed on the table, and the joint angles."""
    rows, n = recorder.rows, len(qpos)
    pose = plant.cube_poses(qpos)
    rows[:n, recorder.columns("x", 3)] = pose[:, :3]
    twist = plant.cube_velocities(qvel)
    rows[:n, recorder.column("omega")] = twist[:, 5]
    rows[:n, recorder.column("speed")] = np.hypot(twist[:, 0], twist[:, 1])
    rows[:n, recorder.columns("q_left1", 4)] = plant.joint_positions_of(qpos)
    theta = th0
    column = recorder.column("theta")
    for k, yaw in enumerate(pose[:, 3].tolist()):
        theta += (yaw - theta + np.pi) % (2 * np.pi) - np.pi
        rows[k, column] = theta
