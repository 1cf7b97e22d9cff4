"""One throw-and-catch regrasp (seed 001) in MuJoCo, run by the rtloop scheduler.

The loop runs two tasks on a simulated clock in lockstep with the plant (1 ms physics):

* ``camera`` at ``camera.fps`` from a random phase: a frame exposed at ``t`` gives a pose
  estimate of the object (none when motion blur loses it), pushed into a delay line that
  makes it visible at ``t + camera.latency``;
* ``control`` at 1 kHz: the arm's encoder readings (quantised, noisy, one period late) and
  the newest visible estimate go to the Rust controller, whose motor torques and jaw
  target the plant holds until the next tick.

The controller's model of the arm is the identified one (``controller.model``), it never
sees the simulator's state, and the object's mass, size and friction are unknown to it
(its plan uses only the camera's start pose). The judge
(:mod:`regrasp.experiments.throwcatch.judge`) reads the recorded ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from regrasp import RegraspError, rtloop
from regrasp._native import ThrowCatchController
from regrasp.experiments.throwcatch.config import ThrowCatchTrial
from regrasp.experiments.throwcatch.judge import Instants, judge
from regrasp.experiments.trial import TrialResult, trial_rngs
from regrasp.identification import JointEncoders
from regrasp.models import SerialChain
from regrasp.plants import vx300s
from regrasp.plants.throw_scene import ObjectBody, ThrowScene
from regrasp.sensors.pose_camera import PoseCamera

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


def _quat_about_y(angle: float) -> np.ndarray:
    return np.array([math.cos(angle / 2), 0.0, math.sin(angle / 2), 0.0])


def controller_model(trial: ThrowCatchTrial) -> SerialChain:
    """The controller's arm model: the plant's kinematics with the trial's dynamic
    parameters (identified or prior), or the plant's own (``true``; ``true_discrete`` adds
    MuJoCo's implicit damping, timestep x damping, to each joint's armature: the inertia
    the 1 ms integrator effectively has)."""
    plant = vx300s.Vx300s()
    chain = plant.chain()
    if trial.model_parameters is not None:
        return chain.with_parameters(np.asarray(trial.model_parameters, dtype=float))
    if trial.controller.model == "true":
        return chain
    if trial.controller.model == "true_discrete":
        p = chain.parameters.reshape(chain.dof, 13).copy()
        p[:, 10] += plant.timestep * p[:, 11]
        return chain.with_parameters(p.ravel())
    raise ValueError(f"controller.model = {trial.controller.model!r} needs model_parameters")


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
    trial: ThrowCatchTrial, seed: int, *, on_tick: Callable[[ThrowScene, int], None] | None = None
) -> TrialResult:
    """Runs one throw and catch and judges it. ``on_tick(scene, t_ns)`` is called after
    every control tick (for videos); it must not change the scene."""
    grasp_rng, camera_rng, encoder_rng = trial_rngs(seed, 3)
    o = trial.object
    scene = ThrowScene(ObjectBody(o.size, o.mass, o.friction))
    q0 = start_joints(scene, trial)
    gx, gz, gpitch = initial_grasp(trial, grasp_rng)
    scene.place(q0, (np.array([gx, 0.0, gz]), _quat_about_y(gpitch)))

    controller = build_controller(trial, controller_model(trial))
    encoders = JointEncoders(
        noise_std=trial.encoders.noise_ticks,
        delay_steps=trial.encoders.delay_steps,
        seed=int(encoder_rng.integers(2**62)),
    )
    encoders.reset()
    cam = trial.camera
    camera = PoseCamera(
        position_noise=cam.position_noise,
        rotation_noise=math.radians(cam.rotation_noise_deg),
        exposure=cam.exposure,
        max_blur=cam.max_blur,
        rng=camera_rng,
    )
    frame_ns = 1e9 / cam.fps
    camera_phase_ns = int(camera_rng.integers(0, max(1, int(frame_ns))))
    frames = rtloop.DelayLine(int(round(cam.latency * 1e9)), 8, 256)
    frame_log: list[tuple[int, float, float, float]] = []

    max_ns = 4_000_000_000
    n = max_ns // CONTROL_PERIOD_NS + 1
    rec = {name: np.full(n, np.nan) for name in SERIES}
    tick = [0]
    fault: list[str] = []
    stop_at = [max_ns]

    step_ns = int(round(scene.timestep * 1e9))
    steps = [0]

    def advance(_t_prev_ns: int, t_ns: int) -> None:
        while (steps[0] + 1) * step_ns <= t_ns:
            mujoco.mj_step(scene.model, scene.data)
            steps[0] += 1

    def capture(t_ns: int, _period_ns: int) -> None:
        p, q = scene.object_pose()
        v, w = scene.object_velocity()
        f = camera.capture(t_ns, p, q, v, w)
        if f is not None:
            frames.push(t_ns, (*f.position, *f.quaternion, 0.0))
            frame_log.append((t_ns, *f.position))

    def control(t_ns: int, _period_ns: int) -> None:
        truth = scene.arm_state()
        q_m, qd_m = encoders.read(truth.q, truth.qd)
        seen = frames.latest(t_ns)
        estimate = None if seen is None else (int(seen[0]), seen[1][:3], seen[1][3:7])
        if tick[0] == 0:
            controller.reset(t_ns, q_m)
        try:
            torque, gripper = controller.update(t_ns, q_m, qd_m, estimate)
        except (RegraspError, ValueError) as e:
            # The controller is now in its fault phase: keep this tick's command as the
            # last one and let the next ticks (which hold) run a little for the record.
            fault.append(str(e))
            torque, gripper = scene.data.ctrl[scene.motor_index].copy(), float(scene.data.ctrl[scene.gripper_actuator])
            stop_at[0] = min(stop_at[0], t_ns + 200_000_000)
        scene.data.ctrl[scene.motor_index] = torque
        scene.data.ctrl[scene.gripper_actuator] = gripper
        _record(tick[0], t_ns, q_m, torque, gripper)
        if on_tick is not None:
            on_tick(scene, t_ns)
        tick[0] += 1
        apex = controller.diagnostics()["apex_ns"]
        if isinstance(apex, int) and apex >= 0:
            stop_at[0] = min(stop_at[0], apex + int(round(trial.judge.hold_time * 1e9)))
        if t_ns >= stop_at[0]:
            raise rtloop.StopLoop()

    def _record(k: int, t_ns: int, q_m: np.ndarray, torque: np.ndarray, gripper: float) -> None:
        truth = scene.arm_state()
        q_ref = controller.reference[0]
        p, q = scene.object_pose()
        v, w = scene.object_velocity()
        pp, pr = scene.pinch_pose()
        pq = np.empty(4)
        mujoco.mju_mat2Quat(pq, pr.reshape(9))
        fl, fr = scene.pad_forces()
        row = (
            t_ns * 1e-9,
            controller.phase_index,
            gripper,
            scene.gripper_opening(),
            fl,
            fr,
            scene.object_contacts_other_than_pads(),
            *truth.q,
            *q_ref,
            *torque,
            *p,
            *q,
            *v,
            *w,
            *pp,
            *pq,
        )
        for name, value in zip(SERIES, row):
            rec[name][k] = value

    loop = rtloop.Loop("sim")
    loop.add_task("camera", callback=capture, rate_hz=cam.fps, offset_ns=camera_phase_ns, order=0)
    loop.add_task("control", callback=control, period_ns=CONTROL_PERIOD_NS, order=1)
    loop.run(max_ns, plant=advance)

    series: dict[str, np.ndarray] = {k: v[: tick[0]] for k, v in rec.items()}
    diag = controller.diagnostics()
    plan = controller.plan()
    if plan is not None and trial.record_plan:
        t0 = int(diag["throw_start_ns"]) * 1e-9  # type: ignore[call-overload]
        series["plan_t"] = np.asarray(plan["t"]) + t0
        for entry, name in (
            ("object_desired_position", "plan_object"),
            ("object_commanded_position", "plan_commanded"),
            ("ee_position", "plan_ee"),
        ):
            arr = np.asarray(plan[entry])
            for i, axis in enumerate("xyz"):
                series[f"{name}_{axis}"] = arr[:, i]
    if frame_log:
        fl_arr = np.asarray(frame_log, dtype=float)
        series["frame_t"] = fl_arr[:, 0] * 1e-9
        for i, axis in enumerate("xyz"):
            series[f"frame_{axis}"] = fl_arr[:, 1 + i]

    instants = Instants.from_diagnostics(diag)
    verdict = judge(series, trial, instants)
    error = controller.throw_error()
    metrics: dict[str, float | int | bool | str] = {
        **verdict.metrics(),
        "vision_ex": float(error["x"]) if error else math.nan,  # type: ignore[arg-type]
        "vision_ez": float(error["z"]) if error else math.nan,  # type: ignore[arg-type]
        "vision_epitch": float(error["pitch"]) if error else math.nan,  # type: ignore[arg-type]
        "residual_x": trial.residual[0],
        "residual_z": trial.residual[1],
        "residual_pitch": trial.residual[2],
        "grasp0_x": gx,
        "grasp0_z": gz,
        "grasp0_pitch_deg": math.degrees(gpitch),
        "plan_torque_ratio": float(plan["stats"]["max_torque_ratio"]) if plan else math.nan,  # type: ignore[index]
        "saturated_ticks": int(diag["saturated_ticks"]),  # type: ignore[call-overload]
        "throw_start_s": instants.throw_start_ns * 1e-9,
        "close_s": instants.close_command_ns * 1e-9,
        "fault": fault[0] if fault else "",
    }
    key = {"object": o.name, "model": trial.controller.model}
    return TrialResult(key=key, success=verdict.success, metrics=metrics, failure=verdict.failure, series=series)
