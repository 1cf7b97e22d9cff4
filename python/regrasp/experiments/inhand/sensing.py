"""What the in-hand controller senses, and when its torques act: the joint encoders, the
camera (with the fingertips in front of the cube) and the command delay, built once for
both engines' trials from the trial's config (every default stated there, in
:mod:`.config`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp._native import InHandController
from regrasp.experiments.actuation import CommandDelay
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.lockstep import Lockstep
from regrasp.faults.timing import TickTiming
from regrasp.kinematics import PlanarFinger
from regrasp.sensors.encoders import Encoder, counts_resolution
from regrasp.sensors.image_moments import ImageMoments
from regrasp.sensors.occlusion import FingertipOcclusion
from regrasp.sensors.pose_camera import PlanarPoseEstimator, PoseCamera

__all__ = [
    "CONTROL_PERIOD_NS",
    "camera",
    "command_delay",
    "estimate_of",
    "exposure",
    "lockstep",
    "joint_encoders",
    "tip_centres",
]

CONTROL_PERIOD_NS = 1_000_000
Array = npt.NDArray[np.float64]


def joint_encoders(trial: InHandTrial, rng: np.random.Generator) -> Encoder:
    """The four joint encoders: quantised to ``encoders.counts_per_rev``, noise on the
    signal, read ``encoders.delay_steps`` control periods late."""
    e = trial.encoders
    return Encoder(
        counts_resolution(e.counts_per_rev),
        4,
        noise_std=e.noise_counts,
        noise_at="signal",
        latency_ns=e.delay_steps * CONTROL_PERIOD_NS,
        capacity=e.delay_steps + 2,
        rng=rng,
    )


def camera(
    trial: InHandTrial, rng: np.random.Generator, tip_radius: float, renderer: ImageMoments | None = None
) -> PoseCamera:
    """The high-speed camera: image moments of the cube (modelled, or of a render), the
    fingertips' discs of ``tip_radius`` hiding it when ``camera.occlusion``."""
    c = trial.camera
    occlusion = (
        FingertipOcclusion(trial.plant_size, tip_radius, max_covered=c.occlusion_max_covered) if c.occlusion else None
    )
    return PoseCamera(
        PlanarPoseEstimator(
            pixel_size=c.pixel_size,
            centroid_noise_px=c.centroid_noise_px,
            edge_noise_px=c.edge_noise_px,
            object_size=trial.plant_size,  # the camera sees the real cube
            mode=c.mode,
            rng=rng,
            renderer=renderer,
            occlusion=occlusion,
        ),
        fps=c.fps,
        latency_ns=int(round(c.latency * 1e9)),
    )


def command_delay(trial: InHandTrial) -> CommandDelay[Array]:
    """The torques' line to the joints: ``command_delay_steps`` periods, zero torque before
    the first command."""
    return CommandDelay(trial.command_delay_steps, np.zeros(4))


def tip_centres(fingers: dict[str, PlanarFinger], q: Array) -> Array:
    """The fingertips' centres (rows: left, right; world x and y) at true joint angles
    ``q`` (left theta1, theta2, right theta1, theta2): where the top camera images them."""
    return np.array([fingers["left"].tip_center(q[0], q[1]), fingers["right"].tip_center(q[2], q[3])])


def estimate_of(seen: tuple[int, Array] | None) -> tuple[int, float, float, float] | None:
    """The newest visible camera estimate ``(exposure t_ns, (x, y, theta))`` as the
    controller's update takes it, or None before the first frame."""
    if seen is None:
        return None
    e = seen[1]
    return (seen[0], float(e[0]), float(e[1]), float(e[2]))


def exposure(camera: PoseCamera, plant: Any, fingers: dict[str, PlanarFinger]) -> Callable[[int], None]:
    """The camera's exposure at ``t_ns`` of either engine's plant: the cube's planar pose,
    the fingertips (at the true joints) as occluders."""

    def expose(t_ns: int) -> None:
        x, y, _z, yaw = plant.cube_pose()
        camera.expose(t_ns, (x, y, yaw), occluders=tip_centres(fingers, plant.joint_positions()))  # type: ignore[arg-type]

    return expose


def lockstep(
    plant: Any, trial: InHandTrial, timing: TickTiming, delay_ticks: int, expose: Callable[[int], None]
) -> tuple[Lockstep, Callable[..., None]]:
    """The lockstep driver of either engine's plant (physics stepped to each tick, the
    camera exposed at its rate) and the actuator its torques go through, ``delay_ticks``
    periods late."""

    def advance(_t_prev_ns: int, t_ns: int) -> None:
        plant.advance(t_ns)

    driver = Lockstep(advance, control_period_ns=CONTROL_PERIOD_NS, timing=timing)
    actuate = driver.actuator(plant.set_torque, delay_ticks=delay_ticks)
    driver.add_sensor("camera", expose, rate_hz=trial.camera.fps)
    return driver, actuate


def readings(
    k: int, t_ns: int, plant: Any, encoders: Encoder, camera: PoseCamera, controller: InHandController
) -> tuple[Array, tuple[int, float, float, float] | None]:
    """What the controller is given at tick ``k``: the encoder readings of the true joints
    and the newest visible camera estimate; at the first tick it is reset with them."""
    joints = encoders.read(t_ns, plant.joint_positions())
    if k == 0:
        controller.reset(t_ns, joints)
    return joints, estimate_of(camera.latest(t_ns))
