"""A high-speed camera looking down on the table that estimates a cube's centroid and
orientation, as seed 000's vision does (binarised image, image moments, ~700 fps).

Two ways to make an estimate:

* ``"model"`` (default): from ground truth through a pixel-level noise model. The
  centroid gets Gaussian noise of ``centroid_noise_px`` pixels; the orientation gets the
  noise that the same pixel noise on the square's outline implies,
  ``angle_noise = edge_noise_px * pixel_size / (size / 2)``.
* ``"image"``: renders the scene from the model's top camera, binarises it by colour
  and takes image moments: the centroid from first moments; the orientation of the
  square from its fourth-order complex moment, ``arg(sum (x + i y)^4) / 4`` (second
  moments of a square are isotropic and say nothing about its orientation).

Either way the orientation is known only modulo 90 deg and is returned in (-45, 45] deg;
the controller unwraps it. Estimates are stamped with the exposure time; the loop delays
them by the camera's latency before the controller sees them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

QUARTER = np.pi / 2


def wrap_quarter(angle: float) -> float:
    """`angle` modulo 90 deg, in (-45, 45] deg (radians in and out)."""
    return float(-((-angle + QUARTER / 2) % QUARTER - QUARTER / 2))


@dataclass(frozen=True)
class CameraEstimate:
    t_ns: int
    x: float
    y: float
    theta: float


class ObjectCamera:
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

    def capture(self, t_ns: int, true_x: float, true_y: float, true_theta: float) -> CameraEstimate | None:
        """An estimate from a frame exposed at ``t_ns`` of a cube at the true pose given, or
        None when the image shows no cube (it left the field of view)."""
        if self.mode == "image":
            assert self._renderer is not None
            x, y, theta = self._renderer.measure()
            if not np.isfinite(x):
                return None
        else:
            x, y, theta = true_x, true_y, true_theta
        noise = self._rng.normal(0.0, 1.0, size=3)
        if self.mode == "model":
            x += self.centroid_sigma * noise[0]
            y += self.centroid_sigma * noise[1]
            theta += self.angle_sigma * noise[2]
        return CameraEstimate(t_ns, float(x), float(y), wrap_quarter(theta))


class ImageMoments:
    """Renders a plant's top camera and measures the blue cube by image moments."""

    def __init__(
        self, model: object, data: object, *, camera: str = "top", width: int = 528, height: int = 490
    ) -> None:
        import mujoco

        self._mujoco = mujoco
        self._renderer = mujoco.Renderer(model, height=height, width=width)
        self._data = data
        self._camera = camera
        cam = model.camera(camera)
        self._extent = float(model.cam_fovy[cam.id])  # orthographic: metres across the image height
        self._width, self._height = width, height
        self._cam_id = cam.id

    def measure(self) -> tuple[float, float, float]:
        self._renderer.update_scene(self._data, camera=self._camera)
        rgb = self._renderer.render().astype(np.int16)
        mask = rgb[..., 2] - rgb[..., 0] > 60  # binarise: the cube is the only blue thing
        rows, cols = np.nonzero(mask)
        if rows.size < 10:
            return float("nan"), float("nan"), float("nan")
        m_per_px = self._extent / self._height
        # Image axes: columns run along -y of the world, rows along -x (camera xyaxes "0 -1 0 1 0 0").
        cam = self._data.cam_xpos[self._cam_id]
        u = cols - (self._width - 1) / 2
        v = rows - (self._height - 1) / 2
        wx = cam[0] - v * m_per_px
        wy = cam[1] - u * m_per_px
        cx, cy = wx.mean(), wy.mean()
        z = (wx - cx) + 1j * (wy - cy)
        m4 = np.sum(z**4)
        theta = (np.angle(m4) - np.pi) / 4
        return float(cx), float(cy), wrap_quarter(float(theta))

    def close(self) -> None:
        self._renderer.close()
