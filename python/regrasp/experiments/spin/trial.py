"""One trial of the disk spin ("Nonprehensile Manipulation for Rapid Object Spinning via
Multisensory Learning from Demonstration"): the learned spin or the finger-gaiting
baseline, in the MuJoCo plant, on the lockstep driver.

Per trial, from :func:`regrasp.core.seeds.trial_rngs`: the tip-disk friction and
the bearing's damping (drawn from the config's ranges), the disk's initial angle, and
the sensors' noise. The controller (Rust) sees the encoders (1 kHz, 512 ppr through the
84:1 gear, quadrature) and the camera's frames of the disk's tag (``fps``, ``latency``,
Gaussian angle noise); the judge (:mod:`.judge`) reads the plant's ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp import RegraspError, _native
from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.fault_session import FaultSession
from regrasp.experiments.lockstep import Lockstep, LockstepRun, Recorder, native_tick_allowed
from regrasp.experiments.spin.config import SpinTrial
from regrasp.experiments.spin.demonstrations import ENCODER_COUNTS
from regrasp.experiments.spin.judge import judge
from regrasp.plants.spin_disk import CONTACT_WIDTH, SPIN_HAND, DiskParameters, SpinDiskPlant, tip_forces_of
from regrasp.plants.two_finger_hand import HandParameters
from regrasp.sensors.encoders import Encoder, counts_resolution
from regrasp.sensors.pose_camera import PoseCamera

__all__ = ["DiskTagEstimator", "SERIES", "SpinTrial", "run_trial"]

Array = npt.NDArray[np.float64]
SERIES = (
    "t",
    "phase",
    "disk_deg",
    "disk_rate",
    *(f"q{i}" for i in range(4)),
    *(f"tau{i}" for i in range(4)),
    "f_left",
    "f_right",
    # What the controller got: the encoder readings and the newest camera angle (NaN before one).
    *(f"enc{i}" for i in range(4)),
    "camera_angle",
)
CONTROL_PERIOD_NS = 1_000_000


class DiskTagEstimator:
    """The camera's estimate of the disk's orientation from its tag: the angle wrapped to
    (-pi, pi] with Gaussian noise of ``noise`` (rad). Width 1."""

    width = 1

    def __init__(self, noise: float, rng: np.random.Generator) -> None:
        self.noise = noise
        self._rng = rng

    def estimate(self, truth: Array, twist: Array | None = None, occluders: Array | None = None) -> Array | None:
        # (The tag on the disk's top face is seen past the fingers: no occluders.)
        a = float(truth[0]) + self.noise * float(self._rng.standard_normal())
        return np.array([math.remainder(a, 2 * math.pi)])


def build_controller(params: SpinTrial) -> Any:
    """The method's Rust controller (``SpinController`` or ``GaitingController``)."""
    if params.method == "spin":
        return _native.SpinController(params.controller)
    if params.method == "gaiting":
        return _native.GaitingController(params.controller)
    raise ValueError(f"method must be 'spin' or 'gaiting', got {params.method!r}")


def _tangential_forces(hand: _native.SpinHand, contacts: Array, tips: Array) -> dict[str, Array]:
    """``f_left`` and ``f_right``: each tip's force on the disk along its clockwise
    tangent, from the recorded contact sensors and tip centres (ticks x ...)."""
    forces = tip_forces_of(contacts)
    return {
        name: np.array([float(hand.clockwise_tangent(i, tips[k, i]) @ forces[k, i]) for k in range(len(tips))])
        for i, name in enumerate(("f_left", "f_right"))
    }


def _disk(params: SpinTrial, friction: float, damping: float) -> DiskParameters:
    """The trial's disk: its draws, moved by ``params.plant_factors`` (the robustness sweep)."""
    p, nominal = params.plant_factors, DiskParameters()
    return DiskParameters(
        tip_friction=friction,
        bearing_damping=damping * p.bearing_damping_scale,
        inertia=nominal.inertia * p.inertia_scale,
        bearing_friction=nominal.bearing_friction * p.bearing_friction_scale,
    )


def _plant_hand(params: SpinTrial) -> HandParameters:
    return replace(SPIN_HAND, torque_limit=SPIN_HAND.torque_limit * params.plant_factors.actuator_scale)


def run_trial(params: SpinTrial, seed: int, *, hook: ControlHook | None = None) -> TrialResult:
    """Runs one trial and judges it from ground truth. ``hook`` may replace the
    controller's four joint torques (:mod:`regrasp.experiments.control_hook`;
    measurements ``(joints, camera)`` as the controller's update takes them)."""
    r_plant, r_angle, r_encoder, r_camera = trial_rngs(seed, 4)
    friction = float(r_plant.uniform(*params.friction))
    damping = float(r_plant.uniform(*params.bearing_damping))
    phi0 = math.radians(float(r_angle.uniform(*params.initial_angle_deg)))
    plant = SpinDiskPlant(hand=_plant_hand(params), disk=_disk(params, friction, damping))
    hand = _native.SpinHand()
    controller = build_controller(params)
    # The fingers start open, 12 mm off the disk (where the teacher started).
    clearance = float(params.controller.get("open_clearance", 0.012))
    start = hand.pose(hand.contact_radius + clearance, 0.0)
    plant.place(start, phi0)
    if hook is not None:
        hook.attach(plant)
    faults = FaultSession(params.faults, CONTROL_PERIOD_NS, params.control_timing)
    encoders = faults.encoders(
        Encoder(counts_resolution(ENCODER_COUNTS), 4, noise_std=params.encoder_noise_counts, rng=r_encoder)
    )
    camera = faults.camera(
        PoseCamera(
            DiskTagEstimator(math.radians(params.camera_noise_deg), r_camera),
            fps=params.fps,
            latency_ns=int(round(params.latency * 1e9)),
        )
    )
    capacity = int(params.max_duration * 1e9 / CONTROL_PERIOD_NS) + 2
    recorder = Recorder(SERIES, capacity)
    truth = np.zeros(1)

    def expose(t_ns: int) -> None:
        truth[0] = plant.disk_angle
        camera.expose(t_ns, truth)

    # A recorded trial keeps the tips' contact sensors and centres a tick; the tangential
    # forces (f_left, f_right) come from them after the run.
    contacts = np.full((capacity, CONTACT_WIDTH), np.nan) if params.record else None
    tips = np.full((capacity, 2, 2), np.nan) if params.record else None

    # The native tick, unless a hook replaces the command, a fault wraps the sensors or the
    # caller watches the Python tick.
    parts = (params, plant, controller, encoders, camera, faults, recorder, contacts, tips, phi0, expose)
    native = hook is None and not faults.active and native_tick_allowed()
    run = _run_native(*parts) if native else _run_python(*parts, hook)
    series = recorder.series(run.ticks)
    if contacts is not None and tips is not None:
        series.update(_tangential_forces(hand, contacts[: run.ticks], tips[: run.ticks]))
    verdict = judge(
        series["t"],
        np.radians(series["disk_deg"]),
        series["disk_rate"],
        plant.touching(),
        math.radians(params.target_deg),
        math.radians(params.tolerance_deg),
    )
    metrics: dict[str, bool | int | float | str] = {
        **verdict.metrics(),
        "friction": friction,
        "bearing_damping": damping,
        "initial_angle_deg": math.degrees(phi0),
        "steps": int(getattr(controller, "steps", 0)),
        "catch_time": float(getattr(controller, "catch_time", None) or math.nan),
    }
    result = TrialResult(
        key={"method": params.method, "target_deg": params.target_deg},
        success=verdict.success,
        metrics=metrics,
        failure=verdict.failure,
        series=series if params.record else {},
    )
    torque = np.column_stack([series[f"tau{i}"] for i in range(4)])
    fault_phase = controller.phase == "fault"
    return faults.annotate(result, run, torque=torque, limit=plant.hand.torque_limit, fault_phase=fault_phase)


def _run_python(
    params: SpinTrial,
    plant: SpinDiskPlant,
    controller: Any,
    encoders: Any,
    camera: Any,
    faults: FaultSession,
    recorder: Recorder,
    contacts: Array | None,
    tips: Array | None,
    phi0: float,
    expose: Callable[[int], None],
    hook: ControlHook | None,
) -> LockstepRun:
    """The trial's loop with its control tick in Python (a hook, or faults that wrap the
    sensors)."""
    rows = recorder.rows
    c_q, c_tau, c_enc = recorder.columns("q0", 4), recorder.columns("tau0", 4), recorder.columns("enc0", 4)
    c_camera = recorder.column("camera_angle")
    hold_index = type(controller).PHASES.index("hold")
    end: dict[str, float] = {}

    def control(k: int, t_ns: int) -> bool:
        joints = plant.joint_positions  # the truth, read once: the encoders' and the record's
        q = encoders.read(t_ns, joints)
        seen = camera.latest(t_ns)
        frame = (int(seen[0]), float(seen[1][0])) if seen is not None else None
        try:
            tau, _ = controller.update(t_ns, q, frame)
        except (RegraspError, ValueError) as e:
            # A refused tick: the plant keeps the last command this period; the controller,
            # now in its fault phase, commands its hold from the next tick.
            faults.refused(t_ns, e)
            tau = rows[k - 1, c_tau] if k else np.zeros(4)
        if hook is not None:
            tau = hook.act(k, t_ns, (q, frame), tau)
        actuate(tau)
        t = t_ns * 1e-9
        row = rows[k]
        row[0] = t
        row[1] = controller.phase_index
        row[2] = math.degrees(plant.disk_angle - phi0)
        row[3] = plant.disk_rate
        row[c_q] = joints
        row[c_tau] = tau
        row[c_enc] = q
        row[c_camera] = frame[1] if frame is not None else math.nan
        if contacts is not None and tips is not None:
            contacts[k] = plant.contact_sensors()
            tips[k] = plant.tip_centers()
        if controller.phase_index == hold_index:
            end.setdefault("hold", t)
            if t - end["hold"] >= params.hold_time:
                return True
        return False

    loop = Lockstep(plant.advance, control_period_ns=CONTROL_PERIOD_NS, timing=faults.timing)
    actuate = loop.actuator(plant.set_torques)
    loop.add_sensor("camera", expose, rate_hz=params.fps)
    run = loop.run(control, int(params.max_duration * 1e9))
    return run


def _run_native(
    params: SpinTrial,
    plant: SpinDiskPlant,
    controller: Any,
    encoders: Encoder,
    camera: PoseCamera,
    faults: FaultSession,
    recorder: Recorder,
    contacts: Array | None,
    tips: Array | None,
    phi0: float,
    expose: Callable[[int], None],
) -> LockstepRun:
    """The trial's loop with the native tick (:meth:`Lockstep.run_kernel`): the same
    readings, commands and record as :func:`_run_python` without a hook."""
    capacity = recorder.capacity
    views, sensed, command, recorded = plant.kernel_wiring(record=contacts is not None)
    kernel = _native.TickKernel(
        views,
        sensed,
        encoders.bank,
        encoders.predrawn_noise(capacity),
        command,
        0,
        recorded,
        1,
        capacity,
        controller,
        hold_phase=type(controller).PHASES.index("hold"),
        hold_time=params.hold_time,
        camera=camera.line,
    )
    loop = Lockstep(plant.advance, control_period_ns=CONTROL_PERIOD_NS, timing=faults.timing)
    loop.add_sensor("camera", expose, rate_hz=params.fps)
    stepper = plant.native_stepper()
    run = loop.run_kernel(kernel, stepper, int(params.max_duration * 1e9))
    plant.t_ns = int(stepper.t_ns)
    for t_ns, error in kernel.refusals():
        faults.refused(t_ns, error)
    out = kernel.rows()
    n = len(out)
    rows = recorder.rows
    rows[:n, 0:2] = out[:, 0:2]
    rows[:n, recorder.column("disk_deg")] = np.degrees(out[:, 2] - phi0)
    rows[:n, recorder.column("disk_rate")] = out[:, 3]
    rows[:n, recorder.columns("q0", 4)] = out[:, 4:8]
    at = 8
    if contacts is not None and tips is not None:
        contacts[:n] = out[:, at : at + CONTACT_WIDTH]
        tips[:n] = out[:, at + CONTACT_WIDTH : at + CONTACT_WIDTH + 4].reshape(n, 2, 2)
        at += CONTACT_WIDTH + 4
    rows[:n, recorder.columns("tau0", 4)] = out[:, at : at + 4]
    rows[:n, recorder.columns("enc0", 4)] = out[:, at + 4 : at + 8]
    rows[:n, recorder.column("camera_angle")] = out[:, at + 8]
    return run
