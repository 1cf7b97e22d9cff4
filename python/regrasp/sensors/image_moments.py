"""Image moments of a rendered frame: the in-hand regrasping paper's vision (a binarised
image of a blue square on a table seen from above) on a MuJoCo render of the plant's top
camera. The centroid comes from the first moments; the orientation of the square from
its fourth-order complex moment, ``arg(sum (x + i y)^4) / 4`` (second moments of a square
are isotropic and say nothing about its orientation), known modulo 90 deg.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["QUARTER", "ImageMoments", "wrap_quarter"]

QUARTER = np.pi / 2


def wrap_quarter(angle: float) -> float:
    """`angle` modulo 90 deg, in (-45, 45] deg (radians in and out)."""
    return float(-((-angle + QUARTER / 2) % QUARTER - QUARTER / 2))


class ImageMoments:
    """Renders a plant's top camera and measures the blue cube by image moments."""

    def __init__(self, model: Any, data: Any, *, camera: str = "top", width: int = 528, height: int = 490) -> None:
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
