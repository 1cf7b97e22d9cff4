"""Fingertips in front of the in-hand camera's cube: what the binarised image loses.

The in-hand regrasping paper's camera looks down on the table and binarises the cube's
blue top (its "marker"); the centroid and orientation come from the image moments of the
blob. A fingertip between the camera and the cube hides part of the blob. The camera of
the plant is orthographic and looks straight down (``top`` in
:mod:`regrasp.plants.two_finger_hand`), so a point's image is its world ``(x, y)``: a
hemispherical tip of radius ``r`` centred at ``(x_t, y_t)`` hides the disc of radius
``r`` there, and the cube shows as its square.

:class:`FingertipOcclusion` samples the square on a fixed ``grid x grid`` lattice of
cell centres (in the cube's own frame), marks the points inside any tip's disc as hidden
and gives:

* the covered fraction of the square;
* the bias of the moments of the visible points against those of the whole square:
  the centroid's shift, and the orientation's change (the fourth-order complex moment,
  as :class:`regrasp.sensors.image_moments.ImageMoments` measures it), so that a small
  occlusion moves the estimate as the real blob's moments would move;
* lost, when the covered fraction exceeds ``max_covered`` (the blob no longer passes for
  the cube).

Why this rarely triggers in this hand (the geometric argument): the tips and links move
in the plane ``z = finger_height`` (25 mm), which every cube of the paper spans (sides
50.2 to 66.2 mm, tops at 25.1 to 33.1 mm). The widest horizontal section of a sphere
(or capsule) is at its centre's height, so the disc it shows from above is its section
at 25 mm; the cube's square is its section at every height up to its top. The two
discs-from-above overlap only if these sections overlap, i.e. only if the tip presses
into the cube: MuJoCo's soft contacts allow a fraction of a millimetre, which covers a
sliver (well under 1 % of the square). A tip off the cube and higher than its top (a
smaller cube, a finger plane above it) does cover it, and this model then applies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

__all__ = ["FingertipOcclusion", "Occlusion"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Occlusion:
    """What the tips hide in one frame: the covered fraction of the square, the bias of
    the visible blob's centroid (m, world) and orientation (rad), and whether the frame is
    lost (covered fraction > ``max_covered``)."""

    covered: float
    dx: float
    dy: float
    dtheta: float
    lost: bool


NONE = Occlusion(0.0, 0.0, 0.0, 0.0, False)


class FingertipOcclusion:
    """The occlusion of a square of side ``object_size`` by discs of radius
    ``tip_radius`` (module docs).

    Args:
        object_size: side of the cube's square (m, > 0).
        tip_radius: radius of a tip's disc seen from above (m, > 0).
        max_covered: covered fraction beyond which the frame is lost, in (0, 1].
        grid: lattice points per side of the square (>= 4).
    """

    def __init__(self, object_size: float, tip_radius: float, *, max_covered: float, grid: int = 32) -> None:
        for name, value in (("object_size", object_size), ("tip_radius", tip_radius)):
            if not math.isfinite(value) or value <= 0:
                raise ValueError(f"{name} must be finite and > 0 (m), got {value}")
        if not math.isfinite(max_covered) or not 0 < max_covered <= 1:
            raise ValueError(f"max_covered must be in (0, 1], got {max_covered}")
        if isinstance(grid, bool) or not isinstance(grid, int) or grid < 4:
            raise ValueError(f"grid must be an int >= 4, got {grid!r}")
        self.half = object_size / 2
        self.tip_radius = tip_radius
        self.max_covered = max_covered
        cells = (np.arange(grid) + 0.5) / grid * object_size - self.half
        u, v = np.meshgrid(cells, cells)
        self._points = np.stack((u.ravel(), v.ravel()), axis=1)  # the square's lattice, cube frame
        z = self._points[:, 0] + 1j * self._points[:, 1]
        self._m4_full = complex(np.sum(z**4))

    def of(self, pose: Array | tuple[float, float, float], tips: Array) -> Occlusion:
        """The occlusion of the cube at ``pose = (x, y, theta)`` (world) by tips centred at
        the rows of ``tips`` (shape ``(n, 2)``, world x and y)."""
        x, y, theta = float(pose[0]), float(pose[1]), float(pose[2])
        c, s = math.cos(theta), math.sin(theta)
        rel = np.asarray(tips, dtype=float).reshape(-1, 2) - (x, y)
        local = np.stack((c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]), axis=1)
        # A disc reaches the square iff the square's nearest point to its centre is within r.
        nearest = np.clip(local, -self.half, self.half)
        reach = np.hypot(*(local - nearest).T) < self.tip_radius
        if not np.any(reach):
            return NONE
        hidden = np.zeros(len(self._points), dtype=bool)
        for centre in local[reach]:
            hidden |= np.hypot(*(self._points - centre).T) < self.tip_radius
        covered = float(hidden.mean())
        if covered == 0.0:
            return NONE
        if covered > self.max_covered or covered == 1.0:
            return Occlusion(covered, math.nan, math.nan, math.nan, True)
        visible = self._points[~hidden]
        mu = visible.mean(axis=0)
        z = (visible[:, 0] - mu[0]) + 1j * (visible[:, 1] - mu[1])
        # The orientation's change: arg of the visible blob's fourth moment against the whole square's.
        dtheta = float(np.angle(complex(np.sum(z**4)) / self._m4_full)) / 4
        return Occlusion(covered, c * mu[0] - s * mu[1], s * mu[0] + c * mu[1], dtheta, False)
