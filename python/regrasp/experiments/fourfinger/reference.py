"""The pipe's reference motion, as the controller's: the minimum-jerk lift of section 5.3
(the trial's series, the judge's lift error and Fig. 8 read it)."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from regrasp.experiments.fourfinger.config import FourFingerTrial

__all__ = ["reference_position"]

Array = npt.NDArray[np.float64]


def reference_position(p: FourFingerTrial, t: float | Array) -> Array:
    """The pipe's reference position at `t` (the minimum-jerk lift, as the controller's):
    (3,) at one time, (n, 3) at ``n``."""
    t = np.asarray(t, dtype=float)
    out = np.zeros((*t.shape, 3))
    if p.lift:
        lift = p.config.lift
        x = np.minimum(np.maximum((t - lift.start) / lift.duration, 0.0), 1.0)
        out[..., 2] = lift.height * (10 * x**3 - 15 * x**4 + 6 * x**5)
    return out
