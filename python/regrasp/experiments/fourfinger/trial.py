"""One four-finger trial ("Regrasping Control by Multi-fingered Robot Hand"): the plant,
the sensors, the Rust controller on the lockstep driver, and the judge.

The hand's fingertips are placed on the pipe by inverse kinematics (contacts at the
hand's nominal azimuths and height, randomised in the campaign); the pipe sits in a
fixture until ``release_time`` while the grasp force builds up. At 500 Hz the tick reads
the joint encoders (quantised, :class:`~regrasp.sensors.encoders.Encoder`) and the
fingertip F/T sensors' force channels (the finger's force on the tip body; noisy,
quantised, delayed, :class:`~regrasp.sensors.force.ForceSensor`) and asks the controller
for 13 joint torques, which the plant holds over two 1 ms physics steps. The controller
sees nothing else. The recorder keeps, a tick, one copy each of the pipe's pose, the
plant's ground-truth sensors (contacts and body velocities, computed by MuJoCo inside
the step), the joint readings and the controller's grasping parameters (RAW);
:func:`series_of` turns them into the judge's series (SERIES, :mod:`.judge`) after the
run, at once. Randomness (mass, friction, contacts, sensor noise) comes
from :func:`~regrasp.core.seeds.trial_rngs`, so a trial is a pure function of
(params, seed).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp import RegraspError, _native
from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.fault_session import FaultSession
from regrasp.experiments.fourfinger import judge
from regrasp.experiments.fourfinger.config import FourFingerTrial
from regrasp.experiments.fourfinger.reference import reference_position
from regrasp.experiments.lockstep import Lockstep, LockstepRun, Recorder, native_tick_allowed
from regrasp.models import chain_from_mjcf
from regrasp.plants.four_finger_hand import (
    AZIMUTH_DEG,
    FINGER_NAMES,
    TRUTH_WIDTH,
    FourFingerPlant,
    HandParameters,
    PipeParameters,
    build_model,
    contact_state_of,
    finger_ik,
    pipe_inertia,
)
from regrasp.sensors.encoders import Encoder, counts_resolution
from regrasp.sensors.force import ForceSensor

__all__ = [
    "CONTROL_PERIOD_NS",
    "RAW",
    "SERIES",
    "FourFingerTrial",
    "build",
    "build_controller",
    "run_trial",
    "series_of",
]

Array = npt.NDArray[np.float64]
CONTROL_PERIOD_NS = 2_000_000  # the paper's 2 ms
PHYSICS_STEP_NS = 1_000_000
# Contacts start this far inside the pipe (m): touching, without an initial kick.
PRELOAD_DEPTH = 1e-5
# A finger out of the initial grasp waits this far from the pipe (m): a finger resting
# on it at no force touches and lets go at random, which kicks the others' forces. The
# joining finger closes the gap under the controller's approach force before its
# transition starts (t0, or the switch: the same approach in both modes).
IDLE_GAP = 5e-4

SERIES = (
    "t",
    "pipe_x",
    "pipe_y",
    "pipe_z",
    "pipe_angle",
    "ref_x",
    "ref_y",
    "ref_z",
    *(f"f{k}_{a}" for k in range(4) for a in "xyz"),
    *(f"cp{k}_{a}" for k in range(4) for a in "xyz"),
    *(f"slip{k}" for k in range(4)),
    *(f"q{j}" for j in range(13)),
    *(f"href{s}_{p}" for s in range(2) for p in range(3)),
    *(f"hmeas{s}_{p}" for s in range(2) for p in range(3)),
    # The F/T readings the controller got and the joint torques it commanded.
    *(f"ft{k}_{a}" for k in range(4) for a in "xyz"),
    *(f"tau{j}" for j in range(13)),
)
# What a tick records (one slice copy each): the pipe's qpos (position and quaternion),
# the ground-truth sensors, the joint readings, the controller's grasping parameters;
# :func:`series_of` derives SERIES from them after the run, at once (tick k is at
# k CONTROL_PERIOD_NS).
RAW = (
    *(f"pipe_qpos{i}" for i in range(7)),
    *(f"truth{i}" for i in range(TRUTH_WIDTH)),
    *(f"q{j}" for j in range(13)),
    *(f"href{s}_{p}" for s in range(2) for p in range(3)),
    *(f"hmeas{s}_{p}" for s in range(2) for p in range(3)),
    # The F/T readings the controller got and the joint torques it commanded.
    *(f"ft{k}_{a}" for k in range(4) for a in "xyz"),
    *(f"tau{j}" for j in range(13)),
)


@dataclass
class Built:
    """A trial's plant, controller and sensors before the first tick, and what was drawn."""

    plant: FourFingerPlant
    controller: _native.FourFingerController
    encoders: Encoder
    forces: ForceSensor
    mass: float
    friction: float
    joints0: Array
    tips0: Array


def _contact_targets(
    h: HandParameters, pipe: PipeParameters, rng: np.random.Generator | None, p: FourFingerTrial
) -> Array:
    r = p.config.random
    out = np.zeros((4, 3))
    for f in range(4):
        az, z = math.radians(AZIMUTH_DEG[f]), h.contact_heights[f]
        if rng is not None:
            az += math.radians(float(rng.uniform(-1, 1)) * r.contact_azimuth_deg)
            z += float(rng.uniform(-1, 1)) * r.contact_height
        radius = pipe.diameter / 2 + h.tip_radius + (-PRELOAD_DEPTH if f in p.initial else IDLE_GAP)
        out[f] = (radius * math.cos(az), radius * math.sin(az), z)
    return out


def build_controller(p: FourFingerTrial, model: mujoco.MjModel, hand: HandParameters) -> _native.FourFingerController:
    """The trial's controller (not reset): the nominal pipe (the config's mass, size and
    friction, never the trial's draw) and the hand's four fingertip chains of ``model``."""
    c = p.config
    chains = [chain_from_mjcf(model, "world", f"{name}_ft") for name in FINGER_NAMES]
    nominal = PipeParameters(mass=c.object.mass, diameter=c.object.diameter, length=c.object.length)
    r = c.regrasp
    controller_config = {
        "object_mass": c.object.mass,
        "object_inertia": list(pipe_inertia(nominal)),
        "object_radius": c.object.diameter / 2,
        "friction": c.object.friction,
        "tip_radius": hand.tip_radius,
        # The F/T sensors read the finger's force on the tip body: the controller adds
        # the tip's weight back (the model's tip mass, known as a driver's tool mass).
        "tip_mass": hand.tip_mass,
        "torque_limit": hand.torque_limit,
        "gravity": [float(g) for g in model.opt.gravity],
        "grasp_force": c.grasp_force,
        "initial_fingers": list(p.initial),
        "final_fingers": list(p.final),
        "mode": p.mode,
        "t0": r.t0,
        "tf": r.tf,
        "switch_time": r.switch,
        "lift_height": c.lift.height if p.lift else 0.0,
        "lift_start": c.lift.start,
        "lift_duration": c.lift.duration,
    }
    return _native.FourFingerController(controller_config, chains)


def build(p: FourFingerTrial, seed: int) -> Built:
    """The plant of trial `seed` with the fingertips on the pipe, its controller (built
    and reset: a grasp outside its friction cone or an unreachable contact raises
    ValueError here, before the trial runs) and its sensors."""
    rng_object, rng_contacts, rng_noise, rng_scale = trial_rngs(seed, 4)
    c = p.config
    # The plant's pipe: the config's (what the controller assumes), moved by [plant].
    mass, friction = c.object.mass * c.plant.mass_scale, c.object.friction * c.plant.friction_scale
    noise = c.sensors.force_noise
    if p.randomise:
        mass *= 1 + float(rng_object.uniform(-1, 1)) * c.random.mass
        friction *= 1 + float(rng_object.uniform(-1, 1)) * c.random.friction
        lo, hi = c.random.force_noise_scale
        noise *= float(rng_scale.uniform(lo, hi))
    hand = HandParameters()
    # The plant's motors: their limit moved by plant.actuator_scale (the controller keeps the nominal one).
    plant_hand = dataclasses.replace(hand, torque_limit=hand.torque_limit * c.plant.actuator_scale)
    diameter = c.object.diameter * c.plant.diameter_scale
    pipe = PipeParameters(mass=mass, diameter=diameter, length=c.object.length, friction=friction)
    model = build_model(plant_hand, pipe)
    plant = FourFingerPlant(model, plant_hand, pipe)
    targets = _contact_targets(hand, pipe, rng_contacts if p.randomise else None, p)
    joints = np.concatenate([finger_ik(hand, f, targets[f]) for f in range(4)])
    plant.place(joints)
    controller = build_controller(p, model, hand)
    encoders = Encoder(counts_resolution(c.sensors.encoder_counts), 13)
    latency_ns = round(c.sensors.force_latency_ms * 1e6)
    forces = ForceSensor(
        12,
        resolution=c.sensors.force_resolution,
        range_n=c.sensors.force_range,
        noise_std=noise,
        latency_ns=latency_ns,
        capacity=latency_ns // CONTROL_PERIOD_NS + 3,
        rng=rng_noise,
        # The generator serves this sensor alone: a second's noise at once, same numbers.
        noise_block=round(1e9 / CONTROL_PERIOD_NS),
    )
    controller.reset(0, encoders.read(0, plant.joints()), forces.read(0, plant.ft_forces()).reshape(4, 3))
    return Built(plant, controller, encoders, forces, mass, friction, joints, plant.tip_centres())


def pipe_angle(quaternions: Array) -> Array:
    """(n,): the rotation angle (rad, in [0, pi]) of each (w, x, y, z) unit quaternion
    of ``quaternions`` (n, 4), ``mju_quat2Vel``'s magnitude (the shorter way round)."""
    w, v = quaternions[:, 0], quaternions[:, 1:]
    angle = 2 * np.arctan2(np.sqrt(np.einsum("ni,ni->n", v, v)), w)
    out: Array = np.abs(np.where(angle > np.pi, angle - 2 * np.pi, angle))
    return out


def series_of(p: FourFingerTrial, rows: Array) -> dict[str, Array]:
    """SERIES from the recorded rows (n, len(RAW)) of a run (module docs), at once."""
    n = len(rows)
    column = {name: i for i, name in enumerate(RAW)}

    def block(first: str, width: int) -> Array:
        start = column[first]
        out: Array = rows[:, start : start + width]
        return out

    t: Array = np.asarray(np.arange(n) * CONTROL_PERIOD_NS * 1e-9, dtype=np.float64)
    qpos = block("pipe_qpos0", 7)
    forces, points, slip = contact_state_of(block("truth0", TRUTH_WIDTH))
    reference = reference_position(p, t)
    out: dict[str, Array] = {"t": t}
    out.update({f"pipe_{a}": qpos[:, i].copy() for i, a in enumerate("xyz")})
    out["pipe_angle"] = pipe_angle(qpos[:, 3:7])
    out.update({f"ref_{a}": reference[:, i].copy() for i, a in enumerate("xyz")})
    out.update({f"f{k}_{a}": forces[:, k, i].copy() for k in range(4) for i, a in enumerate("xyz")})
    out.update({f"cp{k}_{a}": points[:, k, i].copy() for k in range(4) for i, a in enumerate("xyz")})
    out.update({f"slip{k}": slip[:, k].copy() for k in range(4)})
    out.update({name: rows[:, column[name]].copy() for name in SERIES if name not in out})
    return {name: out[name] for name in SERIES}


def reference_joints(p: FourFingerTrial, series: dict[str, Array] | object) -> Array:
    """(n, 4): finger 1's joint references of the lift (Fig. 8): the inverse kinematics of
    its start tip position carried by the pipe's reference, at the recorded ticks."""
    s = series if isinstance(series, dict) else dict(series)  # type: ignore[call-overload]
    hand = HandParameters()
    q0 = np.array([s[f"q{j}"][0] for j in range(4)])
    start = _native_thumb_tip(hand, q0)
    out = np.zeros((len(s["t"]), 4))
    for i, t in enumerate(s["t"]):
        out[i] = finger_ik(hand, 0, start + reference_position(p, float(t)))
    return out


def _native_thumb_tip(hand: HandParameters, q: Array) -> Array:
    model = build_model(hand)
    data = mujoco.MjData(model)
    plant = FourFingerPlant(model, hand)
    data.qpos[plant.qpos_index[:4]] = q
    mujoco.mj_kinematics(model, data)
    return np.array(data.site_xpos[plant.sites[0]], dtype=float)


def run_trial(p: FourFingerTrial, seed: int, *, hook: ControlHook | None = None) -> TrialResult:
    """Run one trial and judge it (:func:`.judge.verdict`, ground truth only). ``hook``
    may replace the controller's 13 joint torques (:mod:`regrasp.experiments.control_hook`;
    measurements ``(joints, tip_forces)`` as the controller's update takes them). The
    control tick runs natively (:func:`_run_native`) unless a hook replaces the command
    or a fault wraps the sensors, or inside :func:`~regrasp.experiments.lockstep.python_tick`
    (:func:`_run_python`): the same record either way."""
    b = build(p, seed)
    if hook is not None:
        hook.attach(b.plant)
    faults = FaultSession(p.faults, CONTROL_PERIOD_NS, p.control_timing)
    n_ticks = int(round(p.duration * 1e9 / CONTROL_PERIOD_NS))
    recorder = Recorder(RAW, n_ticks)
    if hook is None and not faults.active and native_tick_allowed():
        run = _run_native(p, b, faults, recorder)
    else:
        run = _run_python(p, b, faults, recorder, hook)
    series = series_of(p, recorder.rows[: run.ticks])
    verdict = judge.verdict(p, series, stopped=run.stop == "fault")
    key = {
        "kind": "lift" if p.lift else "regrasp",
        "from": "".join(str(f + 1) for f in p.initial),
        "to": "".join(str(f + 1) for f in p.final),
        "mode": p.mode,
        "randomised": p.randomise,
        "seed": seed,
    }
    metrics = {"mass": b.mass, "friction": b.friction, "grasp_force_n": p.config.grasp_force, **verdict.metrics()}
    result = TrialResult(key=key, success=verdict.success, metrics=metrics, failure=verdict.failure, series=series)
    limit = HandParameters().torque_limit
    # The largest command per joint (the fault metrics' command against its limit).
    peak = np.abs(recorder.rows[: run.ticks, recorder.columns("tau0", 13)]).max(axis=0, initial=0.0)
    return faults.annotate(result, run, torque=peak[None, :], limit=limit, fault_phase=False)


def _release_tick_ns(p: FourFingerTrial) -> int:
    """The control instant after which the fixture lets go: the physics from there on runs
    without it (the first interval that reaches ``release_time``)."""
    release_ns = round(p.config.release_time * 1e9)
    return max(0, -(-release_ns // CONTROL_PERIOD_NS) - 1) * CONTROL_PERIOD_NS


def _advance(p: FourFingerTrial, plant: FourFingerPlant) -> Callable[[int, int], None]:
    """The Python tick's plant: whole physics steps over ``[t_prev, t)``, the fixture let
    go before the physics of the interval that reaches ``release_time``."""
    release_ns = round(p.config.release_time * 1e9)

    def advance(t_prev_ns: int, t_ns: int) -> None:
        if t_prev_ns < release_ns <= t_ns:
            plant.release()
        steps = (t_ns - t_prev_ns) // PHYSICS_STEP_NS
        if steps:
            plant.advance(steps)

    return advance


def _run_python(
    p: FourFingerTrial, b: Built, faults: FaultSession, recorder: Recorder, hook: ControlHook | None
) -> LockstepRun:
    """The trial's loop with its control tick in Python (a hook, or faults that wrap the
    sensors)."""
    encoders = faults.encoders(b.encoders)
    plant, controller = b.plant, b.controller
    strength = p.config.plant.actuator_scale  # the motors' torque per commanded torque
    n_ticks = recorder.capacity
    rows = recorder.rows
    qpos, sensordata = plant.data.qpos, plant.data.sensordata
    pipe = slice(plant.pipe_qpos, plant.pipe_qpos + 7)
    hand, ft = plant.joint_slice, plant.force_slice
    truth = plant.truth_index
    # The columns of each block of RAW in a row.
    c_pipe, c_truth = recorder.columns("pipe_qpos0", 7), recorder.columns("truth0", TRUTH_WIDTH)
    # The controller's reference then measured grasping parameters: 12 adjacent columns.
    c_q, c_h = recorder.columns("q0", 13), recorder.columns("href0_0", 12)
    c_ft, c_tau = recorder.columns("ft0_x", 12), recorder.columns("tau0", 13)
    # The last command computed (a refused tick repeats it: the controller has no fault phase).
    last = [np.zeros(13)]

    def control(k: int, t_ns: int) -> bool:
        joints = encoders.read(t_ns, qpos[hand])
        tip = b.forces.read(t_ns, sensordata[ft]).reshape(4, 3)
        try:
            last[0] = controller.update(t_ns, joints, tip)
        except (RegraspError, ValueError) as e:
            faults.refused(t_ns, e)
        if hook is not None:
            last[0] = hook.act(k, t_ns, (joints, tip), last[0])
        actuate(last[0] if strength == 1.0 else last[0] * strength)
        row = rows[k]
        row[c_pipe] = qpos[pipe]
        row[c_truth] = sensordata[truth]
        row[c_q] = joints
        row[c_h] = controller.grasping_parameters()
        row[c_ft] = tip.ravel()
        row[c_tau] = last[0]
        return k + 1 >= n_ticks

    driver = Lockstep(_advance(p, plant), control_period_ns=CONTROL_PERIOD_NS, timing=faults.timing)
    actuate = driver.actuator(plant.command)  # the plant holds a command until the next
    return driver.run(control, n_ticks * CONTROL_PERIOD_NS)


def _run_native(p: FourFingerTrial, b: Built, faults: FaultSession, recorder: Recorder) -> LockstepRun:
    """The trial's loop with the native tick (:meth:`Lockstep.run_kernel`): the same
    readings, commands and record as :func:`_run_python` without a hook. The kernel reads
    the encoders' bank then the F/T sensors' (their noise drawn before the run, after what
    the reset drew), the plant gets the command times the motors' strength, and the
    fixture lets go at the instant before the physics that reaches ``release_time``, as
    :func:`_run_python`'s ``advance`` releases it."""
    plant, n_ticks = b.plant, recorder.capacity
    views, joints, forces, command, recorded = plant.kernel_wiring()
    kernel = _native.TickKernel(
        views,
        joints,
        b.encoders.bank,
        b.encoders.predrawn_noise(n_ticks),
        command,
        0,
        recorded,
        0,
        n_ticks,
        b.controller,
        extra_width=12,
        banks=[(b.forces.bank, forces, b.forces.predrawn_noise(n_ticks))],
        command_gain=p.config.plant.actuator_scale,
        last_tick_ns=(n_ticks - 1) * CONTROL_PERIOD_NS,
    )
    # (The stepper is the plant here: ``_advance`` stays unused, the event releases.)
    driver = Lockstep(_advance(p, plant), control_period_ns=CONTROL_PERIOD_NS, timing=faults.timing)
    if round(p.config.release_time * 1e9) > 0:
        driver.add_event("fixture release", plant.release, _release_tick_ns(p))
    run = driver.run_kernel(kernel, plant.native_stepper(), n_ticks * CONTROL_PERIOD_NS)
    for t_ns, error in kernel.refusals():
        faults.refused(t_ns, error)
    out = kernel.rows()
    n, at = len(out), 2
    rows = recorder.rows
    for first, width in (("pipe_qpos0", 7), ("truth0", TRUTH_WIDTH), ("tau0", 13), ("q0", 13), ("ft0_x", 12)):
        rows[:n, recorder.columns(first, width)] = out[:, at : at + width]
        at += width
    rows[:n, recorder.columns("href0_0", 12)] = out[:, at : at + 12]
    return run
