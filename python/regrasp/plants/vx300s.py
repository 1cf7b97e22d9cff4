"""The ViperX 300 6-DoF arm with a parallel-jaw gripper as a MuJoCo plant.

The MJCF (``vx300s.xml`` beside this module) is written by the project with the figures
of Trossen Robotics' ViperX 300 6DOF description (link frames, masses, inertias, joint
axes, ranges, damping, armature, frictionloss, force ranges) and primitive collision
shapes. The six arm joints take torques within the description's force ranges; the jaws
are a position servo. Timestep 1 ms, ``implicitfast`` integration, ``invdiscrete`` on.

A plant steps the physics and gives ground truth to sensors and judges; controllers get
only what the sensors make of it.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib.resources import files
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp import _native
from regrasp.models import SerialChain, chain_from_mjcf, mjcf_tree
from regrasp.plants import physics

__all__ = [
    "ARM_JOINTS",
    "BASE_BODY",
    "GRIPPER_CLOSED",
    "GRIPPER_OPEN",
    "HOME",
    "TIP_SITE",
    "TORQUE_LIMITS",
    "ArmState",
    "Vx300s",
    "load_model",
    "mjcf_path",
]

ARM_JOINTS = ("waist", "shoulder", "elbow", "forearm_roll", "wrist_angle", "wrist_rotate")
BASE_BODY = "base_link"
TIP_SITE = "pinch"
#: Force ranges of the arm's motors (N m), joint order :data:`ARM_JOINTS`.
TORQUE_LIMITS = np.array([35.0, 57.0, 25.0, 10.0, 35.0, 35.0])
#: The description's home pose of the arm joints (rad).
HOME = np.array([0.0, -0.96, 1.16, 0.0, -0.3, 0.0])
#: Left-finger positions (m) of the open and closed jaws (the joint's range).
GRIPPER_OPEN = 0.057
GRIPPER_CLOSED = 0.021


def mjcf_path() -> str:
    """Path of the plant's MJCF file."""
    return str(files("regrasp.plants").joinpath("vx300s.xml"))


def load_model() -> mujoco.MjModel:
    """The compiled arm model (floor, arm, gripper; no objects)."""
    return mujoco.MjModel.from_xml_path(mjcf_path())


@dataclass(frozen=True)
class ArmState:
    """Ground-truth joint state of the arm (rad, rad/s), joint order :data:`ARM_JOINTS`."""

    q: npt.NDArray[np.float64]
    qd: npt.NDArray[np.float64]


class Vx300s:
    """The arm plant: a model, its data, and the indices of the arm's joints and motors.

    ``model`` may be any model that contains the arm (a scene with objects built on
    :func:`mjcf_path`, say); it defaults to :func:`load_model`.
    """

    def __init__(self, model: mujoco.MjModel | None = None) -> None:
        self.model = load_model() if model is None else model
        self.data = mujoco.MjData(self.model)
        joint_ids = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, n) for n in ARM_JOINTS]
        if min(joint_ids) < 0:
            raise ValueError(f"model lacks one of the arm joints {ARM_JOINTS}")
        self.qpos_index = self.model.jnt_qposadr[joint_ids].copy()
        self.dof_index = self.model.jnt_dofadr[joint_ids].copy()
        self.motor_index = np.array(
            [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in ARM_JOINTS]
        )
        self.gripper_actuator = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, "gripper")
        finger = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, "left_finger")
        self.finger_qpos = int(self.model.jnt_qposadr[finger])
        # Adjacent entries are read with a slice instead of a gather.
        self._qpos_read = _as_slice(self.qpos_index)
        self._qvel_read = _as_slice(self.dof_index)
        self._motor_write = _as_slice(self.motor_index)
        self._steps = 0
        self._step_ns = int(round(float(self.model.opt.timestep) * 1e9))

    @property
    def timestep(self) -> float:
        """Physics step (s)."""
        return float(self.model.opt.timestep)

    @property
    def time(self) -> float:
        return float(self.data.time)

    def chain(self, gripper: float = GRIPPER_OPEN) -> SerialChain:
        """The true serial-chain model of the arm, base to the pinch site, the fingers
        welded at the jaw position `gripper` (m): the judge's and the identification's
        reference, not the controller's model."""
        return chain_from_mjcf(self.model, BASE_BODY, TIP_SITE, self._fingers_at(gripper))

    def chain_tree(self, gripper: float = GRIPPER_OPEN) -> dict[str, Any]:
        """The MJCF body tree :meth:`chain` is built from (the fingers held at `gripper`),
        with its base body and tip site: what the controller host builds the chain from."""
        return {"tree": mjcf_tree(self.model, self._fingers_at(gripper)), "base_body": BASE_BODY, "tip_site": TIP_SITE}

    def _fingers_at(self, gripper: float) -> npt.NDArray[np.float64]:
        qpos: npt.NDArray[np.float64] = self.model.qpos0.copy()
        qpos[self.finger_qpos] = gripper
        qpos[self.finger_qpos + 1] = -gripper
        return qpos

    def reset(self, q: npt.ArrayLike = HOME, gripper: float = GRIPPER_OPEN) -> None:
        """Arm at rest at `q`, jaws at `gripper` (left-finger position, m)."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self.qpos_index] = np.asarray(q, dtype=float)
        self.data.qpos[self.finger_qpos] = gripper
        self.data.qpos[self.finger_qpos + 1] = -gripper
        self.data.ctrl[self.gripper_actuator] = gripper
        mujoco.mj_forward(self.model, self.data)
        self._steps = 0

    def arm_state(self) -> ArmState:
        """Ground truth: the arm's joint positions and velocities."""
        return ArmState(self.data.qpos[self._qpos_read].copy(), self.data.qvel[self._qvel_read].copy())

    def arm_slices(self) -> tuple[slice | npt.NDArray[np.int_], slice | npt.NDArray[np.int_]]:
        """Where the arm's joints are in ``data.qpos`` and ``data.qvel`` (slices when
        adjacent, else index arrays), for readers that copy them every tick."""
        return self._qpos_read, self._qvel_read

    def set_controls(self, torque: npt.NDArray[np.float64], gripper: float) -> None:
        """Holds arm motor torques `torque` (N m) and the jaw target `gripper` (m) until
        they are set again."""
        self.data.ctrl[self._motor_write] = torque
        self.data.ctrl[self.gripper_actuator] = gripper

    def advance(self, t_ns: int) -> None:
        """Steps the physics, holding the controls, by as many whole timesteps as fit
        between the last :meth:`reset` (t = 0) and ``t_ns``."""
        steps = t_ns // self._step_ns - self._steps
        if steps > 0:
            physics.step(self.model, self.data, steps)
            self._steps += steps

    def native_stepper(self) -> _native.MjStepper:
        """This arm's physics stepped natively, as :meth:`advance` steps it (whole steps
        since t = 0); after the run, :meth:`steps_done` takes its count back."""
        return physics.native_stepper(self.model, self.data, self._step_ns, steps_done=self._steps)

    def steps_done(self, stepper: _native.MjStepper) -> None:
        """The steps a :meth:`native_stepper` made, counted here."""
        done = stepper.steps_done
        if done is None:
            raise ValueError("the stepper counts no steps: make it with native_stepper()")
        self._steps = int(done)

    def step(self, torque: npt.ArrayLike, gripper: float | None = None) -> None:
        """One physics step with arm motor torques `torque` (N m; MuJoCo clips them to
        :data:`TORQUE_LIMITS`) and, when given, the jaw target `gripper` (m)."""
        self.data.ctrl[self.motor_index] = np.asarray(torque, dtype=float)
        if gripper is not None:
            self.data.ctrl[self.gripper_actuator] = gripper
        physics.step(self.model, self.data)
        self._steps += 1

    def gripper_opening(self) -> float:
        """Left-finger position (m): half the travel of the jaws."""
        return float(self.data.qpos[self.finger_qpos])


def _as_slice(index: npt.NDArray[np.int_]) -> slice | npt.NDArray[np.int_]:
    """``index`` as a slice when its entries are adjacent and ascending, else itself."""
    first = int(index[0])
    if np.array_equal(index, np.arange(first, first + len(index))):
        return slice(first, first + len(index))
    return index
