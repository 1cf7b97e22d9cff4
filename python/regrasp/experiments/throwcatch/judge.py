"""The judge of a throw and catch: success and the failure's class from ground truth
only, apart from the controller (it reads the recorded plant state; from the
controller it takes only the instants it planned, to know when to look).

Success: at the end of the trial (``hold_time`` after the planned apex)
  * the object is held: each pad presses on it with at least ``min_force``, nothing
    else touches it, and it moves with the gripper (relative speed under
    ``max_relative_speed``);
  * with the desired grasp change: the object's pose in the gripper frame is the one
    before the throw (measured when the throw starts) changed by ``Δ``, within
    ``position_tolerance`` along the gripper's x and z and ``angle_tolerance_deg`` about
    its jaw axis.

The flight error (``flight_err_*``) is where the object would have been at the planned
apex had nothing touched it, against the desired apex (the release point raised by
``v^2 / 2g``, the orientation it started with), read in the throw frame (x forward, z
up, y the jaw axis): the free-flight state when the jaws were commanded closed (they are
still open then), carried on ballistically to the apex instant.

Failures are classed as in the throw-and-catch paper's Fig. 4, by the flight error's largest component
relative to its tolerance: ``drift_x``, ``short_z`` (or ``over_z``, too high) and
``rotation`` (about y). A flight within tolerance that still failed is ``dropped`` (not
held at the end) or ``grasp`` (held, but not with the desired change); a throw that never
started is ``plan`` (the controller refused or faulted).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from regrasp.experiments.throwcatch.config import ThrowCatchTrial
from regrasp.experiments.trial import Scalar
from regrasp.experiments.verdict import Verdict
from regrasp.plants import vx300s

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
class Instants:
    """When the controller planned to act (ns of the loop's clock, -1 where it did not):
    the judge looks at the ground truth at these instants."""

    throw_start_ns: int
    release_ns: int
    apex_ns: int
    close_command_ns: int

    @classmethod
    def from_diagnostics(cls, d: Mapping[str, object]) -> Instants:
        return cls(*(int(d[k]) for k in ("throw_start_ns", "release_ns", "apex_ns", "close_command_ns")))  # type: ignore[call-overload]


def _pose(s: Series, prefix: str, k: int) -> tuple[Array, Array]:
    p = np.array([s[f"{prefix}_{a}"][k] for a in "xyz"])
    q = np.array([s[f"{prefix}_{a}"][k] for a in ("qw", "qx", "qy", "qz")])
    return p, quat_to_matrix(q)


def _tick(t: Array, t_ns: int) -> int | None:
    if t_ns < 0:
        return None
    k = int(np.searchsorted(t, t_ns * 1e-9 - 1e-12))
    return k if k < len(t) else None


def judge(s: Series, trial: ThrowCatchTrial, instants: Instants) -> Verdict:
    """The verdict on one trial's recorded series (see the module docstring)."""
    j = trial.judge
    t = s["t"]
    nan = math.nan
    joints = vx300s.ARM_JOINTS
    k0 = _tick(t, instants.throw_start_ns)
    k_apex = _tick(t, instants.apex_ns)
    k_close = _tick(t, instants.close_command_ns)
    torque = np.stack([s[f"torque_{n}"] for n in joints], axis=1)
    max_torque_ratio = float(np.max(np.abs(torque) / vx300s.TORQUE_LIMITS))
    if k0 is None or k_apex is None:
        return Verdict(
            False,
            "plan",
            _measured(
                held=False,
                grasp_err=(nan, nan, nan),
                flight_err=(nan, nan, nan, nan),
                forces=(float(s["force_left"][-1]), float(s["force_right"][-1])),
                instants=(nan, nan),
                joint_errors=np.full(6, nan),
                max_torque_ratio=max_torque_ratio,
            ),
        )

    # Tracking of the throw and the catch: true joints against the reference.
    q = np.stack([s[f"q_{n}"] for n in joints], axis=1)
    q_ref = np.stack([s[f"q_ref_{n}"] for n in joints], axis=1)
    joint_errors = np.abs(q - q_ref)[k0 : k_apex + 1].max(axis=0)

    # The true grasp when the throw starts: the object's pose in the pinch frame.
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

    # The flight: free-flight state at the close command, carried to the apex instant.
    kf = k_close if k_close is not None and k_close <= k_apex else k_apex
    fp, fr_ = _pose(s, "object", kf)
    fv = np.array([s[f"object_v{a}"][kf] for a in "xyz"])
    fw = np.array([s[f"object_w{a}"][kf] for a in "xyz"])
    dt = instants.apex_ns * 1e-9 - float(t[kf])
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
    release_s = instants.release_ns * 1e-9
    apex_s = instants.apex_ns * 1e-9
    return Verdict(
        success,
        failure,
        _measured(
            held=held,
            grasp_err=(float(err_p[0]), float(err_p[2]), err_pitch),
            flight_err=(ex, ey, ez, epitch),
            forces=(fl, fr),
            instants=(release_s, apex_s),
            joint_errors=joint_errors,
            max_torque_ratio=max_torque_ratio,
        ),
    )


def _measured(
    *,
    held: bool,
    grasp_err: tuple[float, float, float],
    flight_err: tuple[float, float, float, float],
    forces: tuple[float, float],
    instants: tuple[float, float],
    joint_errors: Array,
    max_torque_ratio: float,
) -> dict[str, Scalar]:
    """The judge's measurements as the trial's metric columns: grasp error (x, z, pitch),
    flight error (x, y, z, pitch), pad forces (left, right), release and apex instants."""
    finite = bool(np.all(np.isfinite(joint_errors)))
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
        "max_joint_error": float(np.max(joint_errors)) if finite else math.nan,
        "max_torque_ratio": max_torque_ratio,
    }
    for j, e in zip(vx300s.ARM_JOINTS, joint_errors):
        out[f"joint_error_{j}"] = float(e)
    return out
