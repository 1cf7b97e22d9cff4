"""Frames of an episode's plant: MuJoCo's offscreen renderer (headless: ``MUJOCO_GL=egl``
or ``osmesa``, set by ``import regrasp`` where no display is), one per plant model."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

__all__ = ["Render"]


class Render:
    """RGB frames (height, width, 3; uint8) of a plant's ``model`` and ``data`` from a
    free camera ``view`` (lookat x, y, z, distance, elevation, azimuth) or the model's
    default view."""

    def __init__(self, view: tuple[float, float, float, float, float, float] | None, width: int, height: int) -> None:
        if width < 1 or height < 1:
            raise ValueError(f"the frame's size must be positive, got {width} x {height}")
        self.view, self.width, self.height = view, width, height
        self._renderer: mujoco.Renderer | None = None
        self._model: Any = None
        self._camera = mujoco.MjvCamera()

    def frame(self, plant: Any) -> npt.NDArray[np.uint8]:
        model, data = plant.model, plant.data
        if model is not self._model:
            self.close()
            self._renderer = mujoco.Renderer(model, height=self.height, width=self.width)
            self._model = model
            self._camera = self._free_camera(model)
        assert self._renderer is not None
        self._renderer.update_scene(data, camera=self._camera)
        frame: npt.NDArray[np.uint8] = self._renderer.render().copy()
        return frame

    def _free_camera(self, model: Any) -> mujoco.MjvCamera:
        camera = mujoco.MjvCamera()
        mujoco.mjv_defaultFreeCamera(model, camera)
        if self.view is not None:
            x, y, z, distance, elevation, azimuth = self.view
            camera.lookat[:] = (x, y, z)
            camera.distance, camera.elevation, camera.azimuth = distance, elevation, azimuth
        return camera

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
            self._model = None
