"""Reading MuJoCo's own sensors as rows: what the plants share when a trial records its
ground truth as one copy of ``sensordata`` a tick and derives the judge's series after
the run (the four-finger hand, the spin disk, the throw scene).

* :func:`consecutive`: an index array of consecutive integers as the slice a tick reads
  (a slice of a view copies in one call; fancy indexing costs more after a step).
* :func:`contact_force_in_world`: a MuJoCo ``contact`` sensor's force, given in its
  contact frame (normal, first tangent, their cross product), in the world, for any
  number of rows at once; ``mj_contactForce``'s figure.
* :func:`cross`: ``np.cross`` over the last axis with its arithmetic, without its
  generic machinery.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["Gathers", "consecutive", "contact_force_in_world", "cross"]

Array = npt.NDArray[np.float64]
Gathers = list[tuple[int, int]]
"""(view, index) pairs: the floats of a plant's arrays a native tick kernel reads or
writes (:class:`regrasp._native.TickKernel`)."""


def consecutive(what: str, index: npt.ArrayLike) -> slice:
    """``index`` (consecutive integers) as a slice; ValueError naming ``what`` if not."""
    index = np.asarray(index)
    start = int(index[0])
    if not np.array_equal(index, np.arange(start, start + len(index))):
        raise ValueError(f"{what} must be consecutive, got {index.tolist()}")
    return slice(start, start + len(index))


def cross(a: Array, b: Array) -> Array:
    """``np.cross(a, b)`` over the last axis, broadcast, with np.cross's arithmetic
    (a1 b2 - a2 b1, ...)."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def contact_force_in_world(force: Array, normal: Array, tangent: Array) -> Array:
    """(..., 3): the force ``force`` (..., 3) of a contact sensor's frame (``normal`` and
    ``tangent`` (..., 3) in the world, the third axis their cross product) in the world."""
    bitangent = cross(normal, tangent)
    world: Array = force[..., :1] * normal + force[..., 1:2] * tangent + force[..., 2:3] * bitangent
    return world
