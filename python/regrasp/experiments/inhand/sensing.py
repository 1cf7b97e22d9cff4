"""What the in-hand controller senses, and when its torques act: the joint encoders, the
camera (with the fingertips in front of the cube) and the command delay, built once for
both engines' trials from the trial's config (every default stated there, in
:mod:`.config`)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from regrasp.core.calibration import Calibrated
from regrasp.experiments.actuation import CommandDelay
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.kinematics import PlanarFinger
from regrasp.sensors.encoders import Encoder, counts_resolution
from regrasp.sensors.image_moments import ImageMoments
from regrasp.sensors.occlusion import FingertipOcclusion
from regrasp.sensors.pose_camera import PlanarPoseEstimator, PoseCamera

__all__ = ["CONTROL_PERIOD_NS", "SENSING_CALIBRATION", "camera", "command_delay", "joint_encoders", "tip_centres"]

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
        FingertipOcclusion(trial.object.size, tip_radius, max_covered=c.occlusion_max_covered) if c.occlusion else None
    )
    return PoseCamera(
        PlanarPoseEstimator(
            pixel_size=c.pixel_size,
            centroid_noise_px=c.centroid_noise_px,
            edge_noise_px=c.edge_noise_px,
            object_size=trial.object.size,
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


SENSING_CALIBRATION: tuple[Calibrated, ...] = (
    Calibrated(
        "encoders.counts_per_rev", 65536, "counts/turn", "physical", "a 16-bit joint encoder (the paper gives none)"
    ),
    Calibrated("encoders.noise_counts", 1.0, "counts", "physical", "noise on the signal before it is digitised"),
    Calibrated("encoders.delay_steps", 1, "control periods", "physical", "the reading of the previous bus cycle"),
    Calibrated("command_delay_steps", 1, "control periods", "physical", "torques written at the next bus cycle"),
    Calibrated(
        "camera.occlusion_max_covered",
        0.25,
        "",
        "physical",
        "covered share of the blob beyond which a binarised tracker loses the cube (seldom reached: see "
        "regrasp.sensors.occlusion)",
    ),
    # Refitted for the realistic timing (2 ms from sampling to acting): with the ideal loop's
    # servo (kp 8, kd 0.08, 300 Hz velocity filter, 10 ms catch lead) seed 0 gives 0/60.
    # 17 settings tried on seed 0 only; the best, 52/60 (max completion 0.210 s), is kept.
    # Then the prediction over the known delay (compensate_delay) on seeds 0-3: 214/240 with
    # it, 210/240 without, lower max completion with it; kept on.
    Calibrated("controller.kp", 3.0, "N m/rad", "fitted", "joint servo P gain under the loop delay", (0,)),
    Calibrated("controller.kd", 0.05, "N m s/rad", "fitted", "joint servo D gain under the loop delay", (0,)),
    Calibrated("controller.velocity_filter_hz", 1000.0, "Hz", "fitted", "joint velocity filter cut-off", (0,)),
    # Then, with kp 3 the grip preload and the catch lead on seeds 0-3 (240 trials a setting;
    # the rule fixed before: most successes with every completion under 0.2 s): squeeze
    # 0.004 / 0.006 / 0.008 / 0.010 m gave 214 / 224 / 223 / 225 (max completion 0.268 /
    # 0.186 / 0.173 / 0.249 s); at 0.008 the lead 0.03 / 0.02 / 0.01 / 0.005 / 0 s gave
    # 223 / 224 / 231 / 232 / 235 (max completion 0.173 / 0.179 / 0.192 / 0.195 / 0.213 s).
    Calibrated(
        "controller.squeeze",
        0.008,
        "m",
        "fitted",
        "grip preload: with kp 3 the ideal loop's 0.004 grips under half as hard and the heavy cube slips",
        (0, 1, 2, 3),
    ),
    Calibrated(
        "controller.catch_lead_time",
        0.005,
        "s",
        "fitted",
        "lead of the predicted catch over the servo's travel",
        (0, 1, 2, 3),
    ),
    Calibrated(
        "controller.max_joint_rate",
        100.0,
        "rad/s",
        "physical",
        "twice the fastest joint rate of the simulated hand in a regrasp (54 rad/s at the release): encoder glitches beyond",
    ),
    Calibrated(
        "controller.compensate_delay",
        True,
        "",
        "fitted",
        "servo on the joints predicted over the known 2 ms loop delay (its length is physical, its use was chosen)",
        (0, 1, 2, 3),
    ),
)
