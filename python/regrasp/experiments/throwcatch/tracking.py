"""How well the arm followed the controller's reference during the throw and the catch:
the controller's own performance, recorded beside the verdict (the judge never reads
it: it compares the true joints with the controller's reference, between the instants
the controller planned)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import numpy.typing as npt

from regrasp.core.trial import Scalar
from regrasp.plants import vx300s

__all__ = ["tracking"]


def tracking(s: Mapping[str, npt.NDArray[np.float64]], throw_start_ns: int, apex_ns: int) -> dict[str, Scalar]:
    """The largest |q - q_ref| per joint from the throw's start to its apex as the
    controller planned them (NaN when it planned none), and the largest commanded torque
    against the servos' limits, as metric columns."""
    joints = vx300s.ARM_JOINTS
    torque = np.stack([s[f"torque_{n}"] for n in joints], axis=1)
    out: dict[str, Scalar] = {}
    errors = np.full(len(joints), math.nan)
    t = s["t"]
    k0, k_apex = _tick(t, throw_start_ns), _tick(t, apex_ns)
    if k0 is not None and k_apex is not None:
        q = np.stack([s[f"q_{n}"] for n in joints], axis=1)
        q_ref = np.stack([s[f"q_ref_{n}"] for n in joints], axis=1)
        errors = np.abs(q - q_ref)[k0 : k_apex + 1].max(axis=0)
    out["max_joint_error"] = float(np.max(errors)) if bool(np.all(np.isfinite(errors))) else math.nan
    out["max_torque_ratio"] = float(np.max(np.abs(torque) / vx300s.TORQUE_LIMITS))
    for j, e in zip(joints, errors):
        out[f"joint_error_{j}"] = float(e)
    return out


def _tick(t: npt.NDArray[np.float64], t_ns: int) -> int | None:
    """The first tick at or after ``t_ns`` (None for a negative instant: never planned)."""
    if t_ns < 0:
        return None
    k = int(np.searchsorted(t, t_ns * 1e-9 - 1e-12))
    return k if k < len(t) else None
