"""The judge of a four-finger trial, from ground truth only (the plant's pipe pose,
``mj_contactForce`` contact forces, contact points and slip speeds); it never reads the
controller's phase or estimates.

* held: from the fixture's release to the end, the pipe stays within ``DROP_DISTANCE`` of
  its reference pose and at least two fingertips touch it at every tick.
* displacement and rotation: the largest distance (mm) and angle (deg) of the pipe from
  its reference pose (the start pose, lifted by the lift's reference) after the release.
* slip: the tangential distance each contact slid, integrated from the slip speeds.
* friction angle: each contact force's angle from the pipe's inward normal.
* vibration: the RMS (N) of the true contact forces' oscillation (each |f| less its
  moving median over :data:`DETREND_S`, which follows the shift's ramp and a switch's
  step but not an oscillation) of every finger of either grasp, over the same window in
  both modes: ``vibration_window`` seconds from the start of the transition (the
  instantaneous switch, or t0), which covers the whole smooth shift and what follows it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import numpy.typing as npt
from scipy.ndimage import median_filter

from regrasp import _native
from regrasp.core.trial import Scalar
from regrasp.core.verdict import Verdict
from regrasp.experiments.fourfinger.config import FourFingerTrial
from regrasp.experiments.fourfinger.reference import reference_position
from regrasp.plants.four_finger_hand import FINGER_NAMES

__all__ = [
    "DROP_DISTANCE",
    "displacement",
    "friction_angles",
    "grasping_parameters",
    "held",
    "verdict",
    "vibration_rms",
    "DETREND_S",
]

Array = npt.NDArray[np.float64]
DROP_DISTANCE = 0.005  # m: farther from its reference pose, the pipe counts as dropped
#: The control period of the recorded series (s): the slip is integrated over it.
TICK_S = 2_000_000 * 1e-9  # (as the trial computed it: the same float)
#: The vibration's trend: a moving median over this long (s, 51 ticks), longer than the
#: contact forces' oscillations after a switch and far shorter than the 2 s shift.
DETREND_S = 0.1


def verdict(p: FourFingerTrial, series: Mapping[str, Array], *, stopped: bool = False) -> Verdict:
    """The trial's verdict from its ground-truth series: held (else ``"dropped"``) after
    the fixture's release to the end of the trial (a run the loop's safe stop ended,
    ``stopped``, is ``"stopped"``), and what was measured (displacement, rotation, slip, the
    largest friction angle of the acting fingers, the lift error or the vibration RMS)."""
    after = p.config.release_time
    ok = held(series, after)
    disp_mm, rot_deg = displacement(series, after)
    late = series["t"] >= after
    measured: dict[str, Scalar] = {
        "object_displacement_mm": disp_mm,
        "object_rotation_deg": rot_deg,
        **{f"slip_{FINGER_NAMES[k]}_mm": float(1e3 * np.nansum(series[f"slip{k}"][late]) * TICK_S) for k in range(4)},
    }
    fingers = p.initial if p.lift else tuple(sorted(set(p.initial) | set(p.final)))
    # A run the loop's safe stop ended before the release has no tick to judge.
    angles = friction_angles(series)
    measured["max_friction_angle_rad"] = float(np.nanmax(angles[late][:, list(fingers)])) if late.any() else math.nan
    if p.lift:
        final = np.array([series[f"pipe_{a}"][-1] for a in "xyz"])
        measured["lift_error_mm"] = float(1e3 * np.linalg.norm(final - reference_position(p, p.duration)))
        measured["grasp_force_vibration_rms_n"] = math.nan
    else:
        window = p.config.vibration_window
        measured["grasp_force_vibration_rms_n"] = vibration_rms(series, fingers, p.transition_start, window)
        measured["lift_error_mm"] = math.nan
    # A run the loop's safe stop ended (``stopped``) left the pipe to a hand that no longer
    # commands: no success, whatever the pipe did until then.
    failure = "stopped" if stopped else None if ok else "dropped"
    return Verdict(success=failure is None, failure=failure, measured=measured)


def displacement(series: Mapping[str, Array], after: float) -> tuple[float, float]:
    """Largest displacement (mm) and rotation (deg) of the pipe from its reference after
    `after` (s)."""
    t = series["t"]
    sel = t >= after
    err = np.stack([series[f"pipe_{a}"] - series[f"ref_{a}"] for a in "xyz"], axis=1)[sel]
    rot = series["pipe_angle"][sel]
    if not len(err):
        return math.nan, math.nan
    return float(1e3 * np.max(np.linalg.norm(err, axis=1))), float(math.degrees(np.max(rot)))


def held(series: Mapping[str, Array], after: float) -> bool:
    """The pipe held throughout (module docs)."""
    t = series["t"]
    sel = t >= after
    err = np.stack([series[f"pipe_{a}"] - series[f"ref_{a}"] for a in "xyz"], axis=1)[sel]
    touching = np.stack([np.isfinite(series[f"cp{k}_x"]) for k in range(4)], axis=1)[sel].sum(axis=1)
    return bool(np.all(np.linalg.norm(err, axis=1) < DROP_DISTANCE) and np.all(touching >= 2))


def _forces(series: Mapping[str, Array], k: int) -> Array:
    return np.stack([series[f"f{k}_{a}"] for a in "xyz"], axis=1)


def _points(series: Mapping[str, Array], k: int) -> Array:
    return np.stack([series[f"cp{k}_{a}"] for a in "xyz"], axis=1)


def friction_angles(series: Mapping[str, Array]) -> Array:
    """(n, 4): each contact force's friction angle (rad; NaN where a tip does not touch
    or pushes less than 0.05 N), the angle of :func:`regrasp._native.grasp_friction_angle`
    (eq. 10) over every tick at once."""
    n = len(series["t"])
    out = np.full((n, 4), np.nan)
    centre = np.stack([series[f"pipe_{a}"] for a in "xyz"], axis=1)
    for k in range(4):
        f, p = _forces(series, k), _points(series, k)
        rows = np.isfinite(p[:, 0]) & (np.linalg.norm(f, axis=1) >= 0.05)
        f, rel = f[rows], p[rows] - centre[rows]
        normal = np.stack([-rel[:, 0], -rel[:, 1], np.zeros(len(rel))], axis=1)
        # As the native angle: both scaled to unit size first, then atan2 of the
        # tangential and normal parts (accurate near 0 where acos is not).
        f = f / np.max(np.abs(f), axis=1, keepdims=True)
        normal = normal / np.max(np.abs(normal), axis=1, keepdims=True)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        along = np.einsum("ni,ni->n", f, normal)
        out[rows, k] = np.arctan2(np.linalg.norm(f - normal * along[:, None], axis=1), along)
    return out


def _filled(points: Array) -> Array:
    """Contact points with the gaps of a tip off the pipe filled by its nearest known
    point (the last one, or the first for a tip not yet arrived)."""
    known = np.isfinite(points[:, 0])
    if not known.any():
        return points.copy()
    # The index of the last known row at or before each row, else the first known one.
    last = np.maximum.accumulate(np.where(known, np.arange(len(points)), -1))
    return points[np.where(last >= 0, last, np.argmax(known))]


def grasping_parameters(series: Mapping[str, Array], fingers: Sequence[int], sel: npt.NDArray[np.bool_]) -> Array:
    """(m, 3): the grasping parameters of the grasp of `fingers` at the selected ticks,
    from the true contact forces on the true contacts (NaN where a finger does not touch)."""
    centre = np.stack([series[f"pipe_{a}"] for a in "xyz"], axis=1)[sel]
    # A tip off the pipe has no contact point: it keeps its nearest one, with no force.
    pts = np.stack([_filled(_points(series, k))[sel] for k in fingers], axis=1) - centre[:, None, :]
    forces = np.concatenate([_forces(series, k)[sel] for k in fingers], axis=1)
    weights = _native.FourFingerController.MANIPULATING_WEIGHTS
    out = np.full((len(centre), 3), np.nan)
    for i in range(len(centre)):
        if not np.all(np.isfinite(pts[i])):
            continue
        try:
            out[i] = _native.ThreeContactGrasp(pts[i]).decompose(weights, forces[i])[0]
        except ValueError:
            continue
    return out


def vibration_rms(series: Mapping[str, Array], fingers: Sequence[int], start: float, window: float) -> float:
    """RMS (N) over the fingers `fingers` and the ticks of [start, start + window] of each
    true contact force's magnitude less its moving median over :data:`DETREND_S` (a tip
    off the pipe pushes 0 N)."""
    t = series["t"]
    sel = (t >= start) & (t <= start + window)
    if not sel.any():
        return math.nan
    size = 2 * round(DETREND_S / TICK_S / 2) + 1
    parts = []
    for k in fingers:
        f = np.nan_to_num(np.linalg.norm(_forces(series, k), axis=1))
        parts.append((f - median_filter(f, size=size, mode="nearest"))[sel])
    dev = np.concatenate(parts)
    return float(np.sqrt(np.mean(dev**2)))
