"""Pose cameras: the one model of every camera that estimates an object's pose.

A :class:`PoseCamera` exposes a frame at its own rate (``fps`` from a phase
``offset_ns``), turns it into a pose estimate through its estimator, stamps the estimate
with the exposure instant and makes it visible ``latency_ns`` later (an
:class:`regrasp.rtloop.DelayLine`): :meth:`PoseCamera.latest` is what a controller may
see at a given instant. A frame in which the estimator loses the object gives no
estimate. Every frame's estimate is also kept (:attr:`PoseCamera.frames`) for the
record.

The estimators are the two vision pipelines of the strategies:

* :class:`PlanarPoseEstimator`: a high-speed camera looking down on a table, estimating
  a square object's centroid ``(x, y)`` and orientation ``theta`` by image moments, as
  the in-hand regrasping paper's vision does (binarised image, ~700 fps). The
  orientation is known modulo 90 deg and returned in (-45, 45] deg. Either from ground
  truth through a pixel-level noise model (``"model"``: centroid noise of
  ``centroid_noise_px`` pixels, orientation noise ``edge_noise_px * pixel_size /
  (size / 2)``, what the same pixel noise on the square's outline implies), or from a
  rendered image (``"image"``, :class:`regrasp.sensors.image_moments.ImageMoments`).
  With an ``occlusion`` model (:class:`regrasp.sensors.occlusion.FingertipOcclusion`)
  and the fingertips' image positions given to :meth:`PoseCamera.expose`, the
  ``"model"`` estimate is that of the visible part of the cube, and a frame in which the
  tips cover too much of it gives none (a rendered image shows its occlusion itself).
* :class:`SpatialPoseEstimator`: a slow RGB camera with a model-based 6-D pose tracker,
  as the throw-and-catch paper's RealSense D435 with FoundationPose. At rest, Gaussian
  noise of ``position_noise`` (m, per axis) and a rotation by a Gaussian rotation vector
  of ``rotation_noise`` (rad, per axis); in motion the image smears over the exposure
  (the object travels ``|v| exposure`` and turns ``|w| exposure``; half of each is added
  to the noise's standard deviation), and a smear longer than ``max_blur`` (m) loses the
  track. This keeps vision out of the flight, as in the paper: at the start and near the
  apex the object is (almost) still.

An estimate is a float vector: ``(x, y, theta)`` for the planar estimator,
``(x, y, z, qw, qx, qy, qz)`` (position, unit quaternion, world) for the spatial one.
"""

from __future__ import annotations

import math
from typing import Literal, Protocol

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp._native import DelayLine
from regrasp.sensors.image_moments import ImageMoments, wrap_quarter
from regrasp.sensors.occlusion import FingertipOcclusion

__all__ = ["PlanarPoseEstimator", "PoseCamera", "PoseEstimator", "SpatialPoseEstimator", "wrap_quarter"]

Array = npt.NDArray[np.float64]


class PoseEstimator(Protocol):
    """Turns a frame of the true object into an estimate (or None when it is lost)."""

    width: int
    """Length of an estimate vector."""

    def estimate(self, truth: Array, twist: Array | None, occluders: Array | None = None) -> Array | None:
        """The estimate of a frame showing the object at the true pose ``truth`` moving
        with ``twist`` (linear and angular velocity, world; None: at rest), with
        ``occluders`` (image positions of what may hide it; None: nothing) in front."""
        ...


class PlanarPoseEstimator:
    """Centroid and orientation of a square on a table (module docs). ``truth`` is
    ``(x, y, yaw)``; three normal deviates are drawn per frame that shows the object
    (in ``"model"`` mode, per frame)."""

    width = 3

    def __init__(
        self,
        *,
        pixel_size: float,
        centroid_noise_px: float,
        edge_noise_px: float,
        object_size: float,
        mode: Literal["model", "image"] = "model",
        rng: np.random.Generator | None = None,
        renderer: ImageMoments | None = None,
        occlusion: FingertipOcclusion | None = None,
    ) -> None:
        for name, value in (("pixel_size", pixel_size), ("object_size", object_size)):
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be finite and > 0, got {value}")
        for name, value in (("centroid_noise_px", centroid_noise_px), ("edge_noise_px", edge_noise_px)):
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"{name} must be finite and >= 0, got {value}")
        if mode not in ("model", "image"):
            raise ValueError(f"mode must be 'model' or 'image', got {mode!r}")
        if mode == "image" and renderer is None:
            raise ValueError("mode 'image' needs a renderer (ImageMoments)")
        self.pixel_size = pixel_size
        self.centroid_sigma = centroid_noise_px * pixel_size
        self.angle_sigma = edge_noise_px * pixel_size / (object_size / 2)
        self.mode = mode
        self._rng = rng if rng is not None else np.random.default_rng(0)
        self._renderer = renderer
        self.occlusion = occlusion
        self.occluded_frames = 0
        """Frames lost because the occluders covered too much of the object."""
        self.covered_frames = 0
        """Frames in which the occluders covered part of the object (lost or not)."""

    def estimate(self, truth: Array, twist: Array | None = None, occluders: Array | None = None) -> Array | None:
        if self._renderer is not None and self.mode == "image":
            x, y, theta = self._renderer.measure()
            if not math.isfinite(x):
                return None
        else:
            x, y, theta = float(truth[0]), float(truth[1]), float(truth[2])
        # Python floats: the same IEEE arithmetic as numpy's scalars, at less cost; the
        # standard normal is normal(0, 1) deviate for deviate, without its loc and scale.
        noise = self._rng.standard_normal(3).tolist()
        if self.mode == "model":
            if self.occlusion is not None and occluders is not None:
                hidden = self.occlusion.of((x, y, theta), occluders)
                self.covered_frames += hidden.covered > 0
                if hidden.lost:
                    self.occluded_frames += 1
                    return None
                x, y, theta = x + hidden.dx, y + hidden.dy, theta + hidden.dtheta
            x += self.centroid_sigma * noise[0]
            y += self.centroid_sigma * noise[1]
            theta += self.angle_sigma * noise[2]
        return np.array((x, y, wrap_quarter(theta)))


class SpatialPoseEstimator:
    """A 6-D pose tracker with motion blur (module docs). ``truth`` is ``(x, y, z, qw,
    qx, qy, qz)``; six normal deviates are drawn per frame, lost or not, so that one lost
    frame does not shift the noise of the next."""

    width = 7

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

    def estimate(self, truth: Array, twist: Array | None = None, occluders: Array | None = None) -> Array | None:
        """(``occluders`` are not modelled for this camera: a gripper's jaws seen from the
        side are the tracker's business, in its blur and noise.)"""
        noise = self._rng.standard_normal(6)  # normal(0, 1), deviate for deviate
        velocity = np.zeros(3) if twist is None else twist[:3]
        angular_velocity = np.zeros(3) if twist is None else twist[3:6]
        smear = float(np.linalg.norm(velocity)) * self.exposure
        turn = float(np.linalg.norm(angular_velocity)) * self.exposure
        if smear > self.max_blur:
            return None
        sigma_p = self.position_noise + 0.5 * smear
        sigma_r = self.rotation_noise + 0.5 * turn
        out = np.empty(7)
        out[:3] = np.asarray(truth[:3], dtype=float) + sigma_p * noise[:3]
        quaternion = np.asarray(truth[3:7], dtype=float)
        # Rotate by the noise rotation vector in the world frame: q <- exp(r) q.
        world = np.empty(4)
        length = float(np.linalg.norm(noise[3:]))
        mujoco.mju_axisAngle2Quat(world, noise[3:] / max(length, 1e-300), sigma_r * length)
        rotated = np.empty(4)
        mujoco.mju_mulQuat(rotated, world, quaternion / np.linalg.norm(quaternion))
        out[3:] = rotated / np.linalg.norm(rotated)
        return out


class PoseCamera:
    """A camera at ``fps`` from phase ``offset_ns`` whose estimates become visible
    ``latency_ns`` after exposure (module docs).

    Args:
        estimator: what a frame gives.
        fps: frame rate (Hz); the loop releases :meth:`expose` at it.
        latency_ns: exposure to visibility (>= 0).
        offset_ns: exposure instant of the first frame.
        capacity: estimates the delay line keeps (more than ``latency * fps``).
    """

    def __init__(
        self, estimator: PoseEstimator, *, fps: float, latency_ns: int, offset_ns: int = 0, capacity: int = 64
    ) -> None:
        if not np.isfinite(fps) or fps <= 0:
            raise ValueError(f"fps must be finite and > 0, got {fps}")
        if isinstance(latency_ns, bool) or not isinstance(latency_ns, (int, np.integer)) or latency_ns < 0:
            raise ValueError(f"latency_ns must be an int >= 0 (ns), got {latency_ns!r}")
        if isinstance(offset_ns, bool) or not isinstance(offset_ns, (int, np.integer)) or offset_ns < 0:
            raise ValueError(f"offset_ns must be an int >= 0 (ns), got {offset_ns!r}")
        self.estimator = estimator
        self.fps = float(fps)
        self.latency_ns = int(latency_ns)
        self.offset_ns = int(offset_ns)
        self._line = DelayLine(self.latency_ns, estimator.width, capacity)
        self.frames: list[tuple[int, Array]] = []
        """Every estimate made, with its exposure instant (ns), in order."""

    def expose(
        self, t_ns: int, truth: Array, twist: Array | None = None, occluders: Array | None = None
    ) -> Array | None:
        """A frame exposed at ``t_ns`` of the object at ``truth`` behind ``occluders``
        (see the estimator): its estimate, queued until it is visible, or None when the
        object was lost."""
        if occluders is None:
            estimate = self.estimator.estimate(truth, twist)
        else:
            estimate = self.estimator.estimate(truth, twist, occluders)
        if estimate is not None:
            self._line.push(t_ns, estimate)
            self.frames.append((t_ns, estimate))
        return estimate

    @property
    def line(self) -> DelayLine:
        """The delay line of the estimates (a native tick kernel reads it)."""
        return self._line

    def latest(self, t_ns: int) -> tuple[int, Array] | None:
        """The newest estimate visible at ``t_ns``: (exposure instant, estimate), or None."""
        return self._line.latest(t_ns)
