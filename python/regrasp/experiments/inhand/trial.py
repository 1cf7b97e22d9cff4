"""One in-hand regrasp trial (seed 000) in MuJoCo, run by the rtloop scheduler.

The loop runs two tasks on a simulated clock in lockstep with the plant:

* ``camera`` at ``camera.fps`` (first at equal instants): a frame exposed at ``t`` is an
  estimate of the cube's centroid and orientation, pushed into a delay line that makes
  it visible at ``t + camera.latency``;
* ``control`` at 1 kHz: encoder readings and the newest visible camera estimate go to
  the Rust controller, whose joint torques the plant holds until the next tick.

Loop time 0 is the start of grasping; rotating starts ``controller.grasp_duration``
later, and every time reported (series, completion) counts from there, as the paper's
figures do. The controller never sees the simulator's state; the judge
(:mod:`regrasp.experiments.inhand.judge`) reads only ground truth.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from regrasp import rtloop
from regrasp._native import InHandController
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.inhand.judge import judge
from regrasp.experiments.trial import TrialResult, trial_rngs
from regrasp.plants.two_finger_hand import ContactParameters, HandParameters, TwoFingerHandPlant
from regrasp.sensors.encoders import Encoders
from regrasp.sensors.object_camera import ImageMoments, ObjectCamera

CONTROL_PERIOD_NS = 1_000_000

SERIES = (
    "t",
    "x",
    "y",
    "z",
    "theta",
    "omega",
    "speed",
    "q_left1",
    "q_left2",
    "q_right1",
    "q_right2",
    "tau_left1",
    "tau_left2",
    "tau_right1",
    "tau_right2",
    "phase",
    "force_left",
    "force_right",
    "camera_x",
    "camera_y",
    "camera_theta",
    "belief_theta",
)


def build_plant(trial: InHandTrial, rng: np.random.Generator) -> tuple[TwoFingerHandPlant, tuple[float, float, float]]:
    """The plant with this repetition's frictions, and the cube's randomised initial pose."""
    p, r = trial.plant, trial.randomization
    spread = lambda: 1.0 + rng.uniform(-r.friction_spread, r.friction_spread)
    contact = ContactParameters(
        timestep=p.timestep,
        table_friction=p.table_friction * spread(),
        tip_friction=p.tip_friction * spread(),
        tip_solref=(p.tip_solref, 1.0),
    )
    hand = HandParameters(armature=p.armature, torque_limit=trial.controller.torque_limit)
    plant = TwoFingerHandPlant(trial.object.size, trial.object.mass, hand=hand, contact=contact)
    pose = (
        trial.setting.cog_x + rng.uniform(-r.position, r.position),
        rng.uniform(-r.position, r.position),
        np.radians(rng.uniform(-r.angle_deg, r.angle_deg)),
    )
    return plant, pose


def run_trial(
    trial: InHandTrial, seed: int, *, on_tick: Callable[[TwoFingerHandPlant, int], None] | None = None
) -> TrialResult:
    """Runs one regrasp and judges it. ``on_tick(plant, t_ns)`` is called after every
    control tick (for videos); it must not change the plant."""
    plant_rng, camera_rng, encoder_rng = trial_rngs(seed, 3)
    plant, (x0, y0, th0) = build_plant(trial, plant_rng)
    grasp_x = trial.setting.cog_x + trial.setting.grasp_offset
    plant.place((x0, y0), th0, grasp_x)

    encoders = Encoders(trial.encoders.counts_per_rev, trial.encoders.noise_counts, rng=encoder_rng)
    renderer = ImageMoments(plant.model, plant.data) if trial.camera.mode == "image" else None
    camera = ObjectCamera(
        pixel_size=trial.camera.pixel_size,
        centroid_noise_px=trial.camera.centroid_noise_px,
        edge_noise_px=trial.camera.edge_noise_px,
        object_size=trial.object.size,
        mode=trial.camera.mode,
        rng=camera_rng,
        renderer=renderer,
    )
    latency_ns = int(round(trial.camera.latency * 1e9))
    frames = rtloop.DelayLine(latency_ns, 4, 64)
    controller = InHandController({"object_size": trial.object.size, **trial.controller.native_kwargs()})  # type: ignore[typeddict-item]
    grasp_ns = int(round(trial.controller.grasp_duration * 1e9))
    total_ns = grasp_ns + int(round(trial.duration * 1e9))
    n = total_ns // CONTROL_PERIOD_NS + 1
    rec = {name: np.full(n, np.nan) for name in SERIES}
    tick = [0]
    theta_unwrapped = [th0]

    def advance(_t_prev_ns: int, t_ns: int) -> None:
        plant.advance(t_ns)

    def capture(t_ns: int, _period_ns: int) -> None:
        x, y, _z, yaw = plant.cube_pose()
        e = camera.capture(t_ns, x, y, yaw)
        if e is not None:  # a frame without the cube gives no estimate
            frames.push(t_ns, (float(t_ns), e.x, e.y, e.theta))

    def control(t_ns: int, _period_ns: int) -> None:
        joints = encoders.read(plant.joint_positions())
        if tick[0] == 0:
            controller.reset(t_ns, joints)
        seen = frames.latest(t_ns)
        estimate = None if seen is None else (int(seen[1][0]), float(seen[1][1]), float(seen[1][2]), float(seen[1][3]))
        torque = controller.update(t_ns, joints, estimate)
        plant.set_torque(torque)
        _record(tick[0], t_ns, torque, estimate)
        if on_tick is not None:
            on_tick(plant, t_ns)
        tick[0] += 1

    def _record(k: int, t_ns: int, torque: np.ndarray, estimate: tuple[int, float, float, float] | None) -> None:
        x, y, z, yaw = plant.cube_pose()
        theta_unwrapped[0] += (yaw - theta_unwrapped[0] + np.pi) % (2 * np.pi) - np.pi
        v = plant.cube_velocity()
        q = plant.joint_positions()
        f = plant.finger_forces()
        row = (
            (t_ns - grasp_ns) * 1e-9,
            x,
            y,
            z,
            theta_unwrapped[0],
            v[5],
            float(np.hypot(v[0], v[1])),
            *q,
            *torque,
            controller.phase_index,
            f["left"],
            f["right"],
            *(estimate[1:] if estimate is not None else (np.nan, np.nan, np.nan)),
            controller.theta_obj,
        )
        for name, value in zip(SERIES, row):
            rec[name][k] = value

    loop = rtloop.Loop("sim")
    loop.add_task("camera", callback=capture, rate_hz=trial.camera.fps, order=0)
    loop.add_task("control", callback=control, period_ns=CONTROL_PERIOD_NS, order=1)
    loop.run(total_ns + 1, plant=advance)
    if renderer is not None:
        renderer.close()

    series = {k: v[: tick[0]] for k, v in rec.items()}
    verdict = judge(series, trial)
    diag = controller.diagnostics()
    starts = {k: (v - grasp_ns) * 1e-9 if v >= 0 else float("nan") for k, v in diag["phase_start_ns"].items()}
    metrics = {
        **verdict.metrics(),
        "release_s": starts["releasing"],
        "catch_s": starts["catching"],
        "hold_s": starts["holding"],
        "release_theta_deg": float(np.degrees(diag["release_theta_obj"])),
        "singular_ticks": int(diag["singular_ticks"]),
    }
    key = {"object": trial.object.name, "setting": trial.setting.name}
    return TrialResult(key=key, success=verdict.success, metrics=metrics, failure=verdict.failure, series=series)
