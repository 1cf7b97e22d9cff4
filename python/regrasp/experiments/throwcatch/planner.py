"""The typed face of the throw-and-catch planner and controller ("Dynamic Regrasping
with Asynchronous Vision Feedback using a Minimalist Robotic System"; Algorithm 1 and
the phase machine live in Rust, ``regrasp_control::throwcatch``).

* :class:`ThrowCatchController`: observe, plan, throw, catch, hold; ``update`` once per
  control tick with encoder readings and the newest camera estimate.
* :func:`preview`: what the controller would plan from a given start, as a :class:`Plan`.
* :func:`throw_error` and :func:`refine_residual`: section III-C's error and update.
* :class:`PlanInfeasible`: the arm cannot make the throw (reach, singularity, rates,
  torques by the controller's model).

Poses are ``(position (3,), quaternion (4,) w x y z)`` in the world frame; the throw
frame has y along the gripper's jaw axis, z up, x = y × z.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from regrasp._native import PlanInfeasible, ThrowCatchController, refine_residual, throw_error

__all__ = ["Plan", "PlanInfeasible", "ThrowCatchController", "preview", "refine_residual", "throw_error"]

Array = npt.NDArray[np.float64]
Pose = tuple[Array, Array]


@dataclass(frozen=True)
class Plan:
    """A throw-and-catch plan, sampled every control period from the start of the throw.

    t:                 plan time (s), shape (n,).
    q, qd, qdd:        joint references q_d, q̇_d = J† v, q̈_d = J† (a - J̇ q̇_d), (n, dof).
    ee_position, ee_velocity, ee_quaternion: the end-effector trajectory (world).
    object_desired_position:   x_d^O(t): the throw, then straight up, held at the apex.
    object_commanded_position: the same with the refinement's residual in the aim.
    release_time, apex_time:   plan times of the release and of the desired apex (s).
    desired_start, desired_apex: X_d^O(0) and X_d^O(t_apex).
    grasp, desired_grasp:      the gripper's pose in the object frame before the throw
                               (G0, from vision) and after the catch (G0 Δ).
    catch_pose:                the gripper's pose at the apex.
    frame_axes:                rows: the throw frame's x, y, z axes in the world.
    stats:                     largest torque ratio (by the controller's model) and where,
                               smallest Jacobian singular value, largest joint rate, IK
                               iterations and residual.
    """

    t: Array
    q: Array
    qd: Array
    qdd: Array
    ee_position: Array
    ee_velocity: Array
    ee_quaternion: Array
    object_desired_position: Array
    object_desired_quaternion: Array
    object_commanded_position: Array
    release_time: float
    apex_time: float
    desired_start: Pose
    desired_apex: Pose
    grasp: Pose
    desired_grasp: Pose
    catch_pose: Pose
    frame_axes: Array
    stats: Mapping[str, float]

    @classmethod
    def from_dict(cls, d: Mapping[str, object]) -> Plan:
        return cls(**{name: d[name] for name in cls.__dataclass_fields__})  # type: ignore[arg-type]


def preview(
    controller: ThrowCatchController,
    q_start: npt.ArrayLike,
    object_position: npt.ArrayLike,
    object_quaternion: npt.ArrayLike,
) -> Plan:
    """The plan `controller` would run with the arm at `q_start` holding the object at the
    given pose (outside the loop; the controller is not changed). Raises PlanInfeasible."""
    return Plan.from_dict(
        controller.preview(
            np.asarray(q_start, float), np.asarray(object_position, float), np.asarray(object_quaternion, float)
        )
    )
