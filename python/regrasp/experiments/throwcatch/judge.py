"""The judge of a throw and catch: success and the failure's class from ground truth
only, apart from the controller: it reads the recorded plant state (the object's and the
pinch's poses and velocities, the pads' contact forces, the other contacts), never the
controller's phase, plan, commands or planned instants.

When it looks, from the ground truth:
  * the release is the first tick after the object was held at which it touches nothing
    (no pad force, no other contact): its free flight runs from there to the first tick
    that touches it again (the catch), or to the end;
  * the throw started the schedule's ``throw.throw_duration`` (fixed by the config before
    the run) before the release: the grasp *before the throw* is the object's pose in the
    pinch frame at the last tick at or before that instant (the arm is not at rest before
    a throw, but the grasp changes by tens of micrometres over the ticks around it);
  * the apex is where the free flight's true vertical velocity crosses zero: the
    free-flight state at its last tick, carried on ballistically to ``v_z = 0``.

Success: at the end of the trial
  * the object is held: each pad presses on it with at least ``min_force``, nothing
    else touches it, and it moves with the gripper (relative speed under
    ``max_relative_speed``);
  * with the desired grasp change: the object's pose in the gripper frame is the one
    before the throw changed by ``Δ``, within ``position_tolerance`` along the gripper's
    x and z and ``angle_tolerance_deg`` about its jaw axis.

The flight error (``flight_err_*``) is where the object was at the apex of its free
flight, against the desired apex (the release point raised by ``v^2 / 2g``, the
orientation it started with), read in the throw frame (x forward, z up, y the jaw axis).

Failures are classed as in the throw-and-catch paper's Fig. 4, by the flight error's largest component
relative to its tolerance: ``drift_x``, ``short_z`` (or ``over_z``, too high) and
``rotation`` (about y). A flight within tolerance that still failed is ``dropped`` (not
held at the end) or ``grasp`` (held, but not with the desired change); a throw that never
launched the object (it never flew free of the gripper) is
``plan``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from regrasp.core.trial import Scalar
from regrasp.core.verdict import Verdict
from regrasp.experiments.throwcatch.config import ThrowCatchTrial

Series = Mapping[str, npt.NDArray[np.float64]]
Array = npt.NDArray[np.float64]
GRAVITY = 9.81


def quat_to_matrix(q: Array) -> Array:
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotation_vector(r: Array) -> Array:
    """Axis times angle of the rotation matrix `r` (angles below pi)."""
    s = 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    sin = float(np.linalg.norm(s))
    angle = math.atan2(sin, 0.5 * (np.trace(r) - 1.0))
    return s if sin < 1e-300 else s * (angle / sin)


def exp_rotation(w: Array) -> Array:
    angle = float(np.linalg.norm(w))
    if angle < 1e-300:
        return np.eye(3)
    k = w / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    out: Array = np.eye(3) + math.sin(angle) * kx + (1 - math.cos(angle)) * kx @ kx
    return out


@dataclass(frozen=True)
class Flight:
    """The ticks the judge looks at, found in the ground truth (module docs): the throw's
    start, the release (the first free tick), the last free tick, and the apex instant
    (s), each None (NaN) where the trial has none."""

    start: int | None
    release: int | None
    last_free: int | None
    apex_s: float

    @classmethod
    def of(cls, s: Series, throw_duration: float) -> Flight:
        t = s["t"]
        touching = (s["force_left"] > 0.0) | (s["force_right"] > 0.0) | (s["other_contacts"] > 0)
        held = np.flatnonzero(touching)
        free = np.flatnonzero(~touching)
        free = free[free > held[0]] if held.size else free[:0]
        if not free.size:
            return cls(None, None, None, math.nan)
        release = int(free[0])
        touched_again = np.flatnonzero(touching[release:])
        last_free = release + int(touched_again[0]) - 1 if touched_again.size else len(t) - 1
        start = int(np.searchsorted(t, t[release] - throw_duration + 1e-12)) - 1
        apex_s = float(t[last_free] + s["object_vz"][last_free] / GRAVITY)
        return cls(start if start >= 0 else None, release, last_free, apex_s)


def _pose(s: Series, prefix: str, k: int) -> tuple[Array, Array]:
    p = np.array([s[f"{prefix}_{a}"][k] for a in "xyz"])
    q = np.array([s[f"{prefix}_{a}"][k] for a in ("qw", "qx", "qy", "qz")])
    return p, quat_to_matrix(q)


def judge(s: Series, trial: ThrowCatchTrial) -> Verdict:
    """The verdict on one trial's recorded series (see the module docstring)."""
    j = trial.judge
    t = s["t"]
    nan = math.nan
    flight = Flight.of(s, trial.throw.throw_duration)
    k0, k_release, kf = flight.start, flight.release, flight.last_free
    if k0 is None or k_release is None or kf is None:
        return Verdict(
            False,
            "plan",
            _measured(
                held=False,
                grasp_err=(nan, nan, nan),
                flight_err=(nan, nan, nan, nan),
                forces=(float(s["force_left"][-1]), float(s["force_right"][-1])),
                instants=(nan, nan),
            ),
        )

    # The true grasp before the throw: the object's pose in the pinch frame.
    pinch_p, pinch_r = _pose(s, "pinch", k0)
    obj_p, obj_r = _pose(s, "object", k0)
    h0_p, h0_r = pinch_r.T @ (obj_p - pinch_p), pinch_r.T @ obj_r
    g = trial.throw.grasp_change
    d_r = exp_rotation(np.array([0.0, math.radians(g.pitch_deg), 0.0]))
    d_p = np.array([g.dx, 0.0, g.dz])
    # H = G^-1 (object in gripper); G1 = G0 Δ  =>  H1 = Δ^-1 H0.
    h1_r = d_r.T @ h0_r
    h1_p = d_r.T @ (h0_p - d_p)

    # At the end: held, and with what grasp.
    k_end = len(t) - 1
    pe, re = _pose(s, "pinch", k_end)
    oe, roe = _pose(s, "object", k_end)
    hf_p, hf_r = re.T @ (oe - pe), re.T @ roe
    err_p = hf_p - h1_p
    err_pitch = math.degrees(rotation_vector(h1_r.T @ hf_r)[1])
    k_prev = max(k_end - 5, 0)
    pinch_v = (pe - _pose(s, "pinch", k_prev)[0]) / max(t[k_end] - t[k_prev], 1e-9)
    obj_v = np.array([s[f"object_v{a}"][k_end] for a in "xyz"])
    fl, fr = float(s["force_left"][-1]), float(s["force_right"][-1])
    held = bool(
        fl >= j.min_force
        and fr >= j.min_force
        and s["other_contacts"][-1] == 0
        and np.linalg.norm(obj_v - pinch_v) < j.max_relative_speed
    )
    within = (
        abs(err_p[0]) <= j.position_tolerance
        and abs(err_p[2]) <= j.position_tolerance
        and abs(err_pitch) <= j.angle_tolerance_deg
    )
    success = held and within

    # The flight: the free-flight state at its last tick, carried to its apex.
    fp, fr_ = _pose(s, "object", kf)
    fv = np.array([s[f"object_v{a}"][kf] for a in "xyz"])
    fw = np.array([s[f"object_w{a}"][kf] for a in "xyz"])
    dt = flight.apex_s - float(t[kf])
    gravity = np.array([0.0, 0.0, -GRAVITY])
    apex_p = fp + fv * dt + 0.5 * gravity * dt * dt
    apex_r = exp_rotation(fw * dt) @ fr_
    v = trial.throw.vertical_speed
    desired_p = np.asarray(trial.throw.release_position, dtype=float) + np.array([0.0, 0.0, v * v / (2 * GRAVITY)])
    y_axis = pinch_r[:, 1]
    z_axis = np.array([0.0, 0.0, 1.0]) - y_axis * y_axis[2]
    z_axis /= np.linalg.norm(z_axis)
    x_axis = np.cross(y_axis, z_axis)
    miss = apex_p - desired_p
    turn = rotation_vector(apex_r @ obj_r.T)
    ex, ey, ez = float(miss @ x_axis), float(miss @ y_axis), float(miss @ z_axis)
    epitch = math.degrees(float(turn @ y_axis))

    failure = None
    if not success:
        scores = {
            "drift_x": abs(ex) / j.position_tolerance,
            ("short_z" if ez < 0 else "over_z"): abs(ez) / j.position_tolerance,
            "rotation": abs(epitch) / j.angle_tolerance_deg,
        }
        worst = max(scores, key=lambda k: scores[k])
        if scores[worst] >= 1.0:
            failure = worst
        else:
            failure = "dropped" if not held else "grasp"
    release_s = float(t[k_release])
    apex_s = flight.apex_s
    return Verdict(
        success,
        failure,
        _measured(
            held=held,
            grasp_err=(float(err_p[0]), float(err_p[2]), err_pitch),
            flight_err=(ex, ey, ez, epitch),
            forces=(fl, fr),
            instants=(release_s, apex_s),
        ),
    )


def _measured(
    *,
    held: bool,
    grasp_err: tuple[float, float, float],
    flight_err: tuple[float, float, float, float],
    forces: tuple[float, float],
    instants: tuple[float, float],
) -> dict[str, Scalar]:
    """The judge's measurements as the trial's metric columns: grasp error (x, z, pitch),
    flight error (x, y, z, pitch), pad forces (left, right), release and apex instants."""
    out: dict[str, Scalar] = {
        "held": held,
        "grasp_err_x": grasp_err[0],
        "grasp_err_z": grasp_err[1],
        "grasp_err_pitch_deg": grasp_err[2],
        "flight_err_x": flight_err[0],
        "flight_err_y": flight_err[1],
        "flight_err_z": flight_err[2],
        "flight_err_pitch_deg": flight_err[3],
        "force_left_n": forces[0],
        "force_right_n": forces[1],
        "release_s": instants[0],
        "apex_s": instants[1],
    }
    return out
