"""A slow RGB camera with a model-based 6-D pose tracker, as seed 001's RealSense D435
with FoundationPose: an estimate of the object's pose per frame, stamped with the frame's
exposure instant; the loop delays it by the camera's latency before anyone sees it.

The noise model:

* at rest, Gaussian noise of ``position_noise`` (m, per axis) on the position and a
  rotation by a Gaussian rotation vector of ``rotation_noise`` (rad, per axis);
* in motion the image smears: over the exposure the object travels ``|v| exposure``
  and turns ``|w| exposure``; half of each is added to the noise's standard deviation;
* a smear longer than ``max_blur`` (m) loses the track: no estimate. This is what keeps
  vision out of the flight, as in the paper ("the object has a non-zero velocity
  elsewhere, leading to blurry images"): at the start and near the apex the object is
  (almost) still.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]

__all__ = ["PoseCamera", "PoseFrame"]


@dataclass(frozen=True)
class PoseFrame:
    """One frame's estimate: exposure instant (ns), position (3,), quaternion (4,) w x y z."""

    t_ns: int
    position: Array
    quaternion: Array


class PoseCamera:
    def __init__(
        self,
        *,
        position_noise: float,
        rotation_noise: float,
        exposure: float,
        max_blur: float,
        rng: np.random.Generator | None = None,
    ) -> None:
        for name, value in (
            ("position_noise", position_noise),
            ("rotation_noise", rotation_noise),
            ("exposure", exposure),
        ):
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"{name} must be finite and >= 0, got {value}")
        if not np.isfinite(max_blur) or max_blur <= 0:
            raise ValueError(f"max_blur must be finite and > 0, got {max_blur}")
        self.position_noise = position_noise
        self.rotation_noise = rotation_noise
        self.exposure = exposure
        self.max_blur = max_blur
        self._rng = rng if rng is not None else np.random.default_rng(0)

    def capture(
        self, t_ns: int, position: Array, quaternion: Array, velocity: Array, angular_velocity: Array
    ) -> PoseFrame | None:
        """The estimate from a frame exposed at `t_ns` of an object at the true pose and
        twist given (world), or None when motion blur loses it. Draws the same number of
        random numbers either way, so that one lost frame does not shift the noise of the
        next."""
        noise = self._rng.normal(0.0, 1.0, size=6)
        smear = float(np.linalg.norm(velocity)) * self.exposure
        turn = float(np.linalg.norm(angular_velocity)) * self.exposure
        if smear > self.max_blur:
            return None
        sigma_p = self.position_noise + 0.5 * smear
        sigma_r = self.rotation_noise + 0.5 * turn
        estimate_p = np.asarray(position, dtype=float) + sigma_p * noise[:3]
        estimate_q = np.asarray(quaternion, dtype=float).copy()
        # Rotate by the noise rotation vector in the world frame: q <- exp(r) q.
        world = np.empty(4)
        length = float(np.linalg.norm(noise[3:]))
        mujoco.mju_axisAngle2Quat(world, noise[3:] / max(length, 1e-300), sigma_r * length)
        out = np.empty(4)
        mujoco.mju_mulQuat(out, world, estimate_q / np.linalg.norm(estimate_q))
        return PoseFrame(t_ns, estimate_p, out / np.linalg.norm(out))
