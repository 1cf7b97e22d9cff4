"""One throw-and-catch regrasp in MuJoCo ("Dynamic Regrasping with Asynchronous Vision
Feedback using a Minimalist Robotic System"), on the lockstep driver
(:mod:`regrasp.experiments.lockstep`; 1 ms physics):

* ``camera`` at ``camera.fps`` from a random phase: a frame exposed at ``t`` gives a pose
  estimate of the object (none when motion blur loses it), pushed into a delay line that
  makes it visible at ``t + camera.latency``;
* ``control`` at 1 kHz: the arm's encoder readings (quantised, noisy, one period late) and
  the newest visible estimate go to the Rust controller, whose motor torques and jaw
  target act ``encoders.command_delay_steps`` periods later
  (:class:`regrasp.experiments.actuation.CommandDelay`) and are held until the next ones.

The controller's model of the arm is the identified one (``controller.model``), it never
sees the simulator's state, and the object's mass, size and friction are unknown to it
(its plan uses only the camera's start pose). The judge
(:mod:`regrasp.experiments.throwcatch.judge`) reads the recorded ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from functools import lru_cache
from typing import Any

import mujoco
import numpy as np

from regrasp import RegraspError, _native
from regrasp._native import ThrowCatchController
from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.fault_session import FaultSession
from regrasp.experiments.lockstep import Lockstep, LockstepRun, Recorder, native_tick_allowed
from regrasp.experiments.throwcatch.config import ThrowCatchTrial
from regrasp.experiments.throwcatch.judge import judge
from regrasp.experiments.throwcatch.tracking import tracking
from regrasp.identification import DYNAMIXEL_POSITION_RESOLUTION, DYNAMIXEL_VELOCITY_RESOLUTION
from regrasp.models import SerialChain
from regrasp.plants import vx300s
from regrasp.plants.throw_scene import CONTACT_WIDTH, ObjectBody, ThrowScene, object_contacts_of
from regrasp.sensors.encoders import Encoder
from regrasp.sensors.pose_camera import PoseCamera, SpatialPoseEstimator

CONTROL_PERIOD_NS = 1_000_000
JOINTS = vx300s.ARM_JOINTS
SERIES = (
    "t",
    "phase",
    "gripper_command",
    "finger",
    "force_left",
    "force_right",
    "other_contacts",
    *(f"q_{j}" for j in JOINTS),
    *(f"q_ref_{j}" for j in JOINTS),
    *(f"torque_{j}" for j in JOINTS),
    "object_x",
    "object_y",
    "object_z",
    "object_qw",
    "object_qx",
    "object_qy",
    "object_qz",
    "object_vx",
    "object_vy",
    "object_vz",
    "object_wx",
    "object_wy",
    "object_wz",
    "pinch_x",
    "pinch_y",
    "pinch_z",
    "pinch_qw",
    "pinch_qx",
    "pinch_qy",
    "pinch_qz",
)
PHASES = ThrowCatchController.PHASES
#: The longest trial (ns): the run ends a hold after the planned apex, or here.
MAX_DURATION_NS = 4_000_000_000
#: After a refused tick the run goes on this long (ns), its holding ticks in the record.
REFUSAL_GRACE_NS = 200_000_000


def _quat_about_y(angle: float) -> np.ndarray:
    return np.array([math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0])


def controller_model(trial: ThrowCatchTrial) -> SerialChain:
    """The controller's arm model: the plant's kinematics with the trial's dynamic
    parameters (identified or prior), or the plant's own (``true``; ``true_discrete`` adds
    MuJoCo's implicit damping, timestep x damping, to each joint's armature: the inertia
    the 1 ms integrator effectively has)."""
    chain, _ = _true_arm()
    parameters = controller_parameters(trial)
    return chain if parameters is None else chain.with_parameters(parameters)


def controller_parameters(trial: ThrowCatchTrial) -> np.ndarray | None:
    """The dynamic parameters :func:`controller_model` puts on the plant's chain (None:
    the chain's own, ``true``)."""
    chain, timestep = _true_arm()
    if trial.model_parameters is not None:
        return np.asarray(trial.model_parameters, dtype=float)
    if trial.controller.model == "true":
        return None
    if trial.controller.model == "true_discrete":
        p = chain.parameters.reshape(chain.dof, 13).copy()
        p[:, 10] += timestep * p[:, 11]
        return p.ravel()
    raise ValueError(f"controller.model = {trial.controller.model!r} needs model_parameters")


@lru_cache(maxsize=1)
def _true_arm() -> tuple[SerialChain, float]:
    """The plant's own arm chain and physics timestep (read once per process; a chain is
    immutable)."""
    plant = vx300s.Vx300s()
    return plant.chain(), plant.timestep


def initial_grasp(trial: ThrowCatchTrial, rng: np.random.Generator) -> tuple[float, float, float]:
    """The object's true pose in the gripper before the throw: (x, z, pitch rad) of its
    centre in the pinch frame, the nominal grasp plus this trial's spread."""
    o, r = trial.object, trial.randomization
    x, z, pitch = o.grasp_x, o.grasp_z, math.radians(o.grasp_pitch_deg)
    u = rng.uniform(-1.0, 1.0, 3)  # drawn always, so the other streams do not depend on it
    if trial.randomize_grasp:
        x += r.grasp_x * u[0]
        z += r.grasp_z * u[1]
        pitch += math.radians(r.grasp_pitch_deg) * u[2]
    return x, z, pitch


def start_joints(scene: ThrowScene, trial: ThrowCatchTrial) -> np.ndarray:
    """The arm's start: gripper level, its pinch where the nominal grasp puts the object
    `start_drop` below the release point. Fixed per object (the randomised grasp moves the
    object in the hand, not the arm)."""
    o = trial.object
    release = np.asarray(trial.throw.release_position, dtype=float)
    pinch = release - np.array([o.grasp_x, 0.0, o.grasp_z + trial.throw.start_drop])
    chain = scene.chain(scene.contact_opening)
    return chain.ik(pinch, np.eye(3), np.array([0.0, 0.3, 0.9, 0.0, -1.2, 0.0]))


def build_controller(trial: ThrowCatchTrial, model: SerialChain) -> ThrowCatchController:
    c, t = trial.controller, trial.throw
    g = t.grasp_change
    config = {
        "release_position": list(t.release_position),
        "vertical_speed": t.vertical_speed,
        "throw_duration": t.throw_duration,
        "grasp_change": {"dx": g.dx, "dz": g.dz, "pitch": math.radians(g.pitch_deg)},
        "residual": dict(zip(("x", "z", "pitch"), trial.residual)),
        "refinement": {
            "max_translation": trial.max_residual_translation,
            "max_pitch": trial.max_residual_pitch,
        },
        "kp": [c.kp] * 6,
        "kd": [c.kd] * 6,
        "torque_limit": [float(x) for x in vx300s.TORQUE_LIMITS],
        "torque_margin": c.torque_margin,
        "open_lead": c.open_lead,
        "close_lead": c.close_lead,
        "grip_closed": vx300s.GRIPPER_CLOSED,
        "grip_open": vx300s.GRIPPER_OPEN,
        "observe_time": c.observe_time,
        "start_frames": c.start_frames,
        "samples_per_tick": c.samples_per_tick,
        "period_ns": CONTROL_PERIOD_NS,
    }
    return ThrowCatchController(model, config)  # type: ignore[arg-type]


def run_trial(
    trial: ThrowCatchTrial,
    seed: int,
    *,
    on_tick: Callable[[ThrowScene, int], None] | None = None,
    hook: ControlHook | None = None,
) -> TrialResult:
    """Runs one throw and catch and judges it. ``on_tick(scene, t_ns)`` is called after
    every control tick (for videos); it must not change the scene. ``hook`` may replace
    the controller's ``(torques, gripper)`` (:mod:`regrasp.experiments.control_hook`;
    measurements ``(q, qd, camera)`` as the controller's update takes them)."""
    grasp_rng, camera_rng, encoder_rng = trial_rngs(seed, 3)
    o, moved = trial.object, trial.plant
    k = moved.size_scale
    size = (o.size[0] * k, o.size[1] * k, o.size[2] * k)
    scene = ThrowScene(ObjectBody(size, o.mass * moved.mass_scale, o.friction * moved.friction_scale))
    q0 = start_joints(scene, trial)
    gx, gz, gpitch = initial_grasp(trial, grasp_rng)
    scene.place(q0, (np.array([gx, 0.0, gz]), _quat_about_y(gpitch)))
    if hook is not None:
        hook.attach(scene)

    controller = build_controller(trial, controller_model(trial))
    faults = FaultSession(trial.faults, CONTROL_PERIOD_NS, trial.control_timing)
    encoders = faults.encoders(_encoders(trial, encoder_rng))
    camera = faults.camera(_camera(trial, camera_rng))

    recorder = Recorder(SERIES, MAX_DURATION_NS // CONTROL_PERIOD_NS + 1)
    # Raw state per tick (one copy each), turned into series after the run.
    raw = _RawState(recorder.capacity, scene)
    fault: list[str] = []

    def expose(t_ns: int) -> None:
        p, q = scene.object_pose()
        v, w = scene.object_velocity()
        camera.expose(t_ns, np.concatenate((p, q)), np.concatenate((v, w)))

    # The native tick, unless a hook or a per-tick callback acts, a fault wraps the sensors
    # or the caller watches the Python tick.
    parts = (trial, scene, controller, encoders, camera, faults, recorder, raw, fault, expose)
    native = on_tick is None and hook is None and not faults.active and native_tick_allowed()
    run = _run_native(*parts) if native else _run_python(*parts, hook, on_tick)
    n = run.ticks
    raw.fill(recorder, n)

    series: dict[str, np.ndarray] = recorder.series(n)
    _add_controller_series(series, controller, camera, trial)
    verdict = judge(series, trial)
    metrics = {
        **verdict.metrics(),
        **_controller_metrics(series, controller, trial),
        "grasp0_x": gx,
        "grasp0_z": gz,
        "grasp0_pitch_deg": math.degrees(gpitch),
        "fault": fault[0] if fault else "",
    }
    key = {"object": o.name, "model": trial.controller.model}
    result = TrialResult(key=key, success=verdict.success, metrics=metrics, failure=verdict.failure, series=series)
    torque = np.column_stack([series[f"torque_{j}"] for j in JOINTS])
    fault_phase = controller.phase == "fault"
    return faults.annotate(result, run, torque=torque, limit=vx300s.TORQUE_LIMITS, fault_phase=fault_phase)


def _run_python(
    trial: ThrowCatchTrial,
    scene: ThrowScene,
    controller: ThrowCatchController,
    encoders: Any,
    camera: Any,
    faults: FaultSession,
    recorder: Recorder,
    raw: _RawState,
    fault: list[str],
    expose: Callable[[int], None],
    hook: ControlHook | None,
    on_tick: Callable[[ThrowScene, int], None] | None,
) -> LockstepRun:
    """The loop with the control tick in Python (a hook, a per-tick callback, or faults
    that wrap the sensors)."""
    max_ns = MAX_DURATION_NS
    rows = recorder.rows
    stop_at = [max_ns]
    hold_ns = int(round(trial.judge.hold_time * 1e9))
    phase_seen = [-1]
    d = scene.data
    dof = len(JOINTS)
    arm_q, arm_qd = scene.arm_slices()
    c_ref, c_torque = recorder.columns("q_ref_" + JOINTS[0], 6), recorder.columns("torque_" + JOINTS[0], 6)

    def control(k: int, t_ns: int) -> bool:
        reading = encoders.read(t_ns, np.concatenate((d.qpos[arm_q], d.qvel[arm_qd])))
        q_m, qd_m = reading[:dof], reading[dof:]
        seen = camera.latest(t_ns)
        estimate = None if seen is None else (int(seen[0]), seen[1][:3], seen[1][3:7])
        if k == 0:
            controller.reset(t_ns, q_m)
        try:
            torque, gripper = controller.update(t_ns, q_m, qd_m, estimate)
        except (RegraspError, ValueError) as e:
            # The controller is now in its fault phase: keep this tick's command as the
            # last one and let the next ticks (which hold) run a little for the record.
            fault.append(str(e))
            faults.refused(t_ns, e)
            torque, gripper = d.ctrl[scene.motor_index].copy(), float(d.ctrl[scene.gripper_actuator])
            stop_at[0] = min(stop_at[0], t_ns + REFUSAL_GRACE_NS)
        if hook is not None:
            torque, gripper = hook.act(k, t_ns, (q_m, qd_m, estimate), (torque, gripper))
        actuate(torque, gripper)
        phase = controller.phase_index
        # The record: ground truth, the reference and the command.
        row = rows[k]
        row[0] = t_ns * 1e-9
        row[1] = phase
        row[2] = gripper
        row[c_ref] = controller.reference[0]
        row[c_torque] = torque
        raw.record(k, d)
        if on_tick is not None:
            on_tick(scene, t_ns)
        if phase != phase_seen[0]:
            # The apex is planned when the throw starts (a change of phase) and fixed after.
            phase_seen[0] = phase
            apex = controller.diagnostics()["apex_ns"]
            if apex >= 0:
                stop_at[0] = min(stop_at[0], apex + hold_ns)
        return t_ns >= stop_at[0]

    def advance(_t_prev_ns: int, t_ns: int) -> None:
        scene.advance(t_ns)

    driver = Lockstep(advance, control_period_ns=CONTROL_PERIOD_NS, timing=faults.timing)
    # Before the first command comes through, the drives hold what they were given at placing.
    actuate = driver.actuator(scene.set_controls, delay_ticks=trial.encoders.command_delay_steps)
    driver.add_sensor("camera", expose, rate_hz=trial.camera.fps, offset_ns=camera.offset_ns)
    run = driver.run(control, max_ns)
    return run


def _run_native(
    trial: ThrowCatchTrial,
    scene: ThrowScene,
    controller: ThrowCatchController,
    encoders: Encoder,
    camera: PoseCamera,
    faults: FaultSession,
    recorder: Recorder,
    raw: _RawState,
    fault: list[str],
    expose: Callable[[int], None],
) -> LockstepRun:
    """The loop with the native tick (:meth:`Lockstep.run_kernel`): the readings,
    commands, stop rule and record of :func:`_run_python` without a hook."""
    capacity = recorder.capacity
    views, sensed, command, recorded = scene.kernel_wiring()
    dof = len(JOINTS)
    kernel = _native.TickKernel(
        views,
        sensed,
        encoders.bank,
        encoders.predrawn_noise(capacity),
        command,
        trial.encoders.command_delay_steps,
        recorded,
        SpatialPoseEstimator.width,
        capacity,
        controller,
        planned_hold_ns=int(round(trial.judge.hold_time * 1e9)),
        refusal_grace_ns=REFUSAL_GRACE_NS,
        camera=camera.line,
        extra_width=dof,
        refusal="plant",
    )
    driver = Lockstep(lambda _t_prev, t: scene.advance(t), control_period_ns=CONTROL_PERIOD_NS, timing=faults.timing)
    driver.add_sensor("camera", expose, rate_hz=trial.camera.fps, offset_ns=camera.offset_ns)
    stepper = scene.native_stepper()
    run = driver.run_kernel(kernel, stepper, MAX_DURATION_NS)
    scene.steps_done(stepper)
    for t_ns, error in kernel.refusals():
        fault.append(str(error))
        faults.refused(t_ns, error)
    out = kernel.rows()
    n = len(out)
    rows = recorder.rows
    rows[:n, 0:2] = out[:, 0:2]
    at = raw.take(out, 2)
    rows[:n, recorder.columns("torque_" + JOINTS[0], dof)] = out[:, at : at + dof]
    rows[:n, recorder.column("gripper_command")] = out[:, at + dof]
    at += dof + 1 + 2 * dof + SpatialPoseEstimator.width  # the command, the readings, the camera
    rows[:n, recorder.columns("q_ref_" + JOINTS[0], dof)] = out[:, at : at + dof]
    return run


def _encoders(trial: ThrowCatchTrial, rng: np.random.Generator) -> Encoder:
    """The servos' position and velocity encoders in one bank: positions, then
    velocities, from one noise stream."""
    dof = len(JOINTS)
    return Encoder(
        np.array([DYNAMIXEL_POSITION_RESOLUTION] * dof + [DYNAMIXEL_VELOCITY_RESOLUTION] * dof),
        2 * dof,
        noise_std=trial.encoders.noise_ticks,
        noise_at="signal",
        latency_ns=trial.encoders.delay_steps * CONTROL_PERIOD_NS,
        capacity=trial.encoders.delay_steps + 2,
        rng=np.random.default_rng(int(rng.integers(2**62))),
    )


def _camera(trial: ThrowCatchTrial, rng: np.random.Generator) -> PoseCamera:
    """The camera over the throw: noisy, blurred pose estimates at ``fps``, late by
    ``latency``, its first exposure at a random phase of its frame period."""
    cam = trial.camera
    frame_ns = 1e9 / cam.fps
    return PoseCamera(
        SpatialPoseEstimator(
            position_noise=cam.position_noise,
            rotation_noise=math.radians(cam.rotation_noise_deg),
            exposure=cam.exposure,
            max_blur=cam.max_blur,
            rng=rng,
        ),
        fps=cam.fps,
        latency_ns=int(round(cam.latency * 1e9)),
        offset_ns=int(rng.integers(0, max(1, int(frame_ns)))),
        capacity=256,
    )


def _add_controller_series(
    series: dict[str, np.ndarray], controller: ThrowCatchController, camera: PoseCamera, trial: ThrowCatchTrial
) -> None:
    """The controller's plan (when recorded) and the camera's frames, beside the truth
    (the judge never reads them)."""
    diag = controller.diagnostics()
    plan = controller.plan()
    if plan is not None and trial.record_plan:
        t0 = diag["throw_start_ns"] * 1e-9
        series["plan_t"] = np.asarray(plan["t"]) + t0
        for entry, name in (
            ("object_desired_position", "plan_object"),
            ("object_commanded_position", "plan_commanded"),
            ("ee_position", "plan_ee"),
        ):
            arr = np.asarray(plan[entry])
            for i, axis in enumerate("xyz"):
                series[f"{name}_{axis}"] = arr[:, i]
    if camera.frames:
        fl_arr = np.asarray([(t, *e[:3]) for t, e in camera.frames], dtype=float)
        series["frame_t"] = fl_arr[:, 0] * 1e-9
        for i, axis in enumerate("xyz"):
            series[f"frame_{axis}"] = fl_arr[:, 1 + i]


def _controller_metrics(
    series: Mapping[str, np.ndarray], controller: ThrowCatchController, trial: ThrowCatchTrial
) -> dict[str, float | int | bool | str]:
    """The controller's own instants and tracking, beside the verdict (never in it)."""
    diag = controller.diagnostics()
    plan = controller.plan()
    throw_start_ns, apex_ns = diag["throw_start_ns"], diag["apex_ns"]
    error = controller.throw_error()
    return {
        **tracking(series, throw_start_ns, apex_ns),
        "vision_ex": float(error["x"]) if error else math.nan,  # type: ignore[arg-type]
        "vision_ez": float(error["z"]) if error else math.nan,  # type: ignore[arg-type]
        "vision_epitch": float(error["pitch"]) if error else math.nan,  # type: ignore[arg-type]
        "residual_x": trial.residual[0],
        "residual_z": trial.residual[1],
        "residual_pitch": trial.residual[2],
        "plan_torque_ratio": float(plan["stats"]["max_torque_ratio"]) if plan else math.nan,  # type: ignore[index]
        "saturated_ticks": diag["saturated_ticks"],
        "throw_start_s": throw_start_ns * 1e-9,
        "close_s": diag["close_command_ns"] * 1e-9,
    }


class _RawState:
    """The scene's state at each control tick, copied whole (``qpos``, ``qvel``, the
    sites' poses, the object's contact sensors), and what the series take from it."""

    def __init__(self, capacity: int, scene: ThrowScene) -> None:
        model = scene.model
        self.qpos = np.empty((capacity, model.nq))
        self.qvel = np.empty((capacity, model.nv))
        self.site_xpos = np.empty((capacity, model.nsite, 3))
        self.site_xmat = np.empty((capacity, model.nsite, 9))
        self.contacts = np.empty((capacity, CONTACT_WIDTH))
        self._pinch = scene.pinch_site
        self._arm_q, _ = scene.arm_slices()
        self._finger = scene.finger_qpos
        self._object_qpos, self._object_qvel = scene.object_slices()
        self._contact_slice = scene.contact_slice

    def take(self, rows: np.ndarray, at: int) -> int:
        """The state of a native kernel's record ``rows`` from column ``at``, in the
        order of :meth:`ThrowScene.kernel_wiring` (contacts, qpos, qvel, site_xpos,
        site_xmat); returns the column after them."""
        n = len(rows)
        for array in (self.contacts, self.qpos, self.qvel, self.site_xpos, self.site_xmat):
            width = int(np.prod(array.shape[1:]))
            array[:n] = rows[:, at : at + width].reshape((n, *array.shape[1:]))
            at += width
        return at

    def record(self, k: int, data: mujoco.MjData) -> None:
        """Tick ``k``'s state: one copy of each array."""
        self.contacts[k] = data.sensordata[self._contact_slice]
        self.qpos[k] = data.qpos
        self.qvel[k] = data.qvel
        self.site_xpos[k] = data.site_xpos
        self.site_xmat[k] = data.site_xmat

    def fill(self, recorder: Recorder, n: int) -> None:
        """The series of ticks ``0..n-1`` from the raw state, as the scene's accessors
        compute them (:meth:`ThrowScene.gripper_opening`, ``object_pose``,
        ``object_velocity``, ``pinch_pose``, ``object_contacts``): copies, and per tick
        the same MuJoCo conversions."""
        rows = recorder.rows
        qpos, qvel = self.qpos[:n], self.qvel[:n]
        left, right, others = object_contacts_of(self.contacts[:n])
        rows[:n, recorder.column("force_left")] = left
        rows[:n, recorder.column("force_right")] = right
        rows[:n, recorder.column("other_contacts")] = others
        rows[:n, recorder.column("finger")] = qpos[:, self._finger]
        rows[:n, recorder.columns("q_" + JOINTS[0], len(JOINTS))] = qpos[:, self._arm_q]
        rows[:n, recorder.columns("object_x", 7)] = qpos[:, self._object_qpos]
        twist = qvel[:, self._object_qvel]
        rows[:n, recorder.columns("object_vx", 3)] = twist[:, :3]
        rows[:n, recorder.columns("pinch_x", 3)] = self.site_xpos[:n, self._pinch]
        # The angular velocity: the free joint's (body frame) turned into the world.
        object_quat = np.ascontiguousarray(qpos[:, self._object_qpos][:, 3:7])
        angular = np.ascontiguousarray(twist[:, 3:])
        pinch_rotation = np.ascontiguousarray(self.site_xmat[:n, self._pinch])
        rotations = np.empty((n, 9))
        pinch_quat = np.empty((n, 4))
        for k in range(n):
            mujoco.mju_quat2Mat(rotations[k], object_quat[k])
            mujoco.mju_mat2Quat(pinch_quat[k], pinch_rotation[k])
        # One stacked matmul: numpy runs each item as the single R @ w the accessor does.
        world = np.matmul(rotations.reshape(n, 3, 3), angular[:, :, None])[:, :, 0]
        rows[:n, recorder.columns("object_wx", 3)] = world
        rows[:n, recorder.columns("pinch_qw", 4)] = pinch_quat
