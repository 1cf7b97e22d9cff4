"""The ViperX 300 with a free object between its jaws: the plant of the throw and catch
("Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic
System").

The scene is the arm of :mod:`regrasp.plants.vx300s` (its MJCF, unchanged) with one more
body: a box with a free joint, written with MjSpec. Its contact settings, and why:

* ``condim = 4`` (sliding and torsional friction), like the finger pads: held between
  two pads the box can turn about the jaw axis only against torsional friction.
* friction ``(1.0, 0.005, 0.0001)`` by default: rubber pads on a cardboard or plastic
  box; MuJoCo takes the larger of the two geoms' coefficients, and the pads have 1.0.
* ``solref = (0.01, 1)``, ``solimp = (0.9, 0.95, 0.001)``: the pads' own values, a
  soft, critically damped contact that absorbs the jaws' impact at the catch.

Ground truth (the object's pose and twist, the pinch site's pose, the pads' normal
forces) is for sensors and the judge; the controller gets encoder readings and camera
estimates only.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from functools import lru_cache

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp.plants import vx300s
from regrasp.plants.sensor_rows import Gathers

__all__ = ["CONTACT_WIDTH", "ObjectBody", "ThrowScene", "build_model", "object_contacts_of"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class ObjectBody:
    """A box: ``size`` its full extents (m) along the gripper's x (the fingers), y (the
    jaw axis) and z when held level; ``mass`` (kg), uniform density."""

    size: tuple[float, float, float]
    mass: float
    friction: float = 1.0
    rgba: tuple[float, float, float, float] = (0.8, 0.2, 0.15, 1.0)

    def __post_init__(self) -> None:
        if len(self.size) != 3 or not all(np.isfinite(s) and s > 0 for s in self.size):
            raise ValueError(f"size must be three lengths > 0 (m), got {self.size}")
        if not (np.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"mass must be > 0 (kg), got {self.mass}")
        if not (np.isfinite(self.friction) and self.friction >= 0):
            raise ValueError(f"friction must be >= 0, got {self.friction}")


PAD_GEOMS = ("left_finger_pad", "right_finger_pad")
CONTACT_SENSORS = ("object_left_pad", "object_right_pad", "object_any")
# Contacts each sensor keeps (a box on a box makes at most 8); each slot holds the count
# of matching contacts (0 in an unused slot) and the force in the contact frame.
CONTACT_SLOTS = 8
CONTACT_WIDTH = len(CONTACT_SENSORS) * CONTACT_SLOTS * 4


def build_model(body: ObjectBody) -> mujoco.MjModel:
    """The arm's MJCF plus the object (named ``object``) and a side camera (``side``)."""
    spec = mujoco.MjSpec.from_file(vx300s.mjcf_path())
    obj = spec.worldbody.add_body(name="object", pos=[0.44, 0.0, 0.1])
    obj.add_freejoint(name="object")
    obj.add_geom(
        name="object",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[s / 2 for s in body.size],
        mass=body.mass,
        friction=[body.friction, 0.005, 0.0001],
        condim=4,
        solref=[0.01, 1.0],
        solimp=[0.9, 0.95, 0.001, 0.5, 2.0],
        rgba=list(body.rgba),
    )
    spec.worldbody.add_camera(name="side", pos=[0.44, -0.9, 0.25], xyaxes=[1, 0, 0, 0, 0, 1], fovy=40)
    # Ground truth for the recorder and the judge: MuJoCo contact sensors of the object
    # against each pad and against anything, CONTACT_SLOTS contacts each (found, force).
    for name, pad in zip(CONTACT_SENSORS, (*PAD_GEOMS, None)):
        sensor = spec.add_sensor(name=name, type=mujoco.mjtSensor.mjSENS_CONTACT)
        sensor.objtype, sensor.objname = mujoco.mjtObj.mjOBJ_GEOM, "object"
        if pad is not None:
            sensor.reftype, sensor.refname = mujoco.mjtObj.mjOBJ_GEOM, pad
        # data = found | force (mjtConDataField bits 0 and 1), no reduction, the slots.
        sensor.intprm[0], sensor.intprm[1], sensor.intprm[2] = 0b11, 0, CONTACT_SLOTS
    return spec.compile()


@lru_cache(maxsize=8)
def _compiled(body: ObjectBody) -> mujoco.MjModel:
    # Compiled once per object in a process; each scene gets its own copy.
    return build_model(body)


def _quat(rotation: Array) -> Array:
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, np.asarray(rotation, dtype=float).reshape(9))
    return q


class ThrowScene(vx300s.Vx300s):
    """The arm and the object, in one MuJoCo model."""

    def __init__(self, body: ObjectBody) -> None:
        super().__init__(copy.copy(_compiled(body)))
        self.body = body
        joint = self.model.joint("object")
        self._object_qpos = int(joint.qposadr[0])
        self._object_dof = int(joint.dofadr[0])
        self._object_geom = self.model.geom("object").id
        self._pad_geoms = tuple(self.model.geom(g).id for g in PAD_GEOMS)
        first = int(self.model.sensor_adr[self.model.sensor(CONTACT_SENSORS[0]).id])
        self.contact_slice = slice(first, first + CONTACT_WIDTH)
        if self.contact_slice.stop != self.model.nsensordata:
            raise ValueError("the object's contact sensors must be the model's last sensors")
        self._pinch = int(self.model.site("pinch").id)
        pad = self.model.geom("left_finger_pad")
        # Left-finger position at which the pads touch a box of the object's width: the
        # pad's inner face is at finger - (|pad y offset| + half thickness).
        self.contact_opening = body.size[1] / 2 + abs(float(pad.pos[1])) + float(pad.size[1])
        if not vx300s.GRIPPER_CLOSED < self.contact_opening < vx300s.GRIPPER_OPEN:
            raise ValueError(
                f"an object {body.size[1]} m wide does not fit the jaws: they hold widths "
                f"{2 * (vx300s.GRIPPER_CLOSED - self.contact_opening + body.size[1] / 2):.3f} to "
                f"{2 * (vx300s.GRIPPER_OPEN - self.contact_opening + body.size[1] / 2):.3f} m"
            )

    def place(
        self, q: npt.ArrayLike, object_in_gripper: tuple[Array, Array], grip: float = vx300s.GRIPPER_CLOSED
    ) -> None:
        """Arm at rest at `q`, the object held at `object_in_gripper` = (position,
        quaternion w x y z) in the pinch frame, the jaws on its faces and their servo
        squeezing toward `grip`."""
        self.reset(q, gripper=self.contact_opening)
        pinch_p, pinch_r = self.pinch_pose()
        offset_p, offset_q = (np.asarray(a, dtype=float) for a in object_in_gripper)
        position = pinch_p + pinch_r @ offset_p
        quaternion = np.empty(4)
        mujoco.mju_mulQuat(quaternion, _quat(pinch_r), offset_q / np.linalg.norm(offset_q))
        self.data.qpos[self._object_qpos : self._object_qpos + 3] = position
        self.data.qpos[self._object_qpos + 3 : self._object_qpos + 7] = quaternion
        self.data.ctrl[self.gripper_actuator] = grip
        mujoco.mj_forward(self.model, self.data)

    def object_pose(self) -> tuple[Array, Array]:
        """Ground truth: the object's position and quaternion (w x y z), world."""
        qp = self.data.qpos[self._object_qpos : self._object_qpos + 7]
        return qp[:3].copy(), qp[3:].copy()

    def object_velocity(self) -> tuple[Array, Array]:
        """Ground truth: the object's linear and angular velocity, world, at the current
        state. Read from the free joint's qvel (linear in the world frame, angular in the
        body frame), not from mj_objectVelocity, whose cvel lags one step after mj_step."""
        qv = self.data.qvel[self._object_dof : self._object_dof + 6]
        rotation = np.empty(9)
        mujoco.mju_quat2Mat(rotation, self.data.qpos[self._object_qpos + 3 : self._object_qpos + 7])
        return qv[:3].copy(), rotation.reshape(3, 3) @ qv[3:]

    def kernel_wiring(self) -> tuple[list[Array], Gathers, Gathers, Gathers]:
        """What a native tick kernel reads and writes here: the views (``qpos``, ``qvel``,
        ``ctrl``, ``sensordata``, ``site_xpos``, ``site_xmat``, flat) and, as (view,
        index) pairs, the encoders' truth (the arm's ``qpos`` then ``qvel``), the command
        (the motors' ``ctrl``, then the gripper's) and the recorded state: the object's
        contact sensors, the whole ``qpos``, ``qvel``, ``site_xpos`` and ``site_xmat``."""
        d = self.data
        views = [d.qpos, d.qvel, d.ctrl, d.sensordata, d.site_xpos.reshape(-1), d.site_xmat.reshape(-1)]
        sensed = [(0, int(i)) for i in self.qpos_index] + [(1, int(i)) for i in self.dof_index]
        command = [(2, int(i)) for i in self.motor_index] + [(2, int(self.gripper_actuator))]
        contacts = range(self.contact_slice.start, self.contact_slice.stop)
        recorded = [(3, i) for i in contacts]
        for view, size in (
            (0, self.model.nq),
            (1, self.model.nv),
            (4, 3 * self.model.nsite),
            (5, 9 * self.model.nsite),
        ):
            recorded += [(view, i) for i in range(size)]
        return views, sensed, command, recorded

    @property
    def pinch_site(self) -> int:
        """The pinch site's id (``data.site_xpos[pinch_site]``)."""
        return self._pinch

    def object_slices(self) -> tuple[slice, slice]:
        """Where the object's free joint is in ``data.qpos`` (position, quaternion) and
        ``data.qvel`` (linear velocity, world; angular velocity, body frame)."""
        return slice(self._object_qpos, self._object_qpos + 7), slice(self._object_dof, self._object_dof + 6)

    def pinch_pose(self) -> tuple[Array, Array]:
        """Ground truth: the pinch site's position and rotation matrix, world."""
        return self.data.site_xpos[self._pinch].copy(), self.data.site_xmat[self._pinch].reshape(3, 3).copy()

    def pad_forces(self) -> tuple[float, float]:
        """Ground truth: normal force (N) of the left and the right pad on the object."""
        left, right, _ = self.object_contacts()
        return left, right

    def object_contacts_other_than_pads(self) -> int:
        """How many contacts the object has with anything but the pads (floor, arm)."""
        return self.object_contacts()[2]

    def object_contacts(self) -> tuple[float, float, int]:
        """Ground truth: :meth:`pad_forces` and :meth:`object_contacts_other_than_pads`
        now, :func:`object_contacts_of` of the contact sensors."""
        left, right, others = object_contacts_of(self.data.sensordata[self.contact_slice][None])
        return float(left[0]), float(right[0]), int(others[0])


def object_contacts_of(contacts: Array) -> tuple[Array, Array, npt.NDArray[np.int64]]:
    """Over ``n`` ticks of the object's contact sensors (n, CONTACT_WIDTH)
    (``data.sensordata[ThrowScene.contact_slice]``), at once: the sum of the normal
    forces' magnitudes (N) of the left and of the right pad's contacts, in contact order
    (``mj_contactForce``'s figure), and how many contacts the object has with anything
    but the pads. A pad with more contacts than the sensor keeps raises ValueError."""
    n = len(contacts)
    blocks = contacts.reshape(n, len(CONTACT_SENSORS), CONTACT_SLOTS, 4)
    found = blocks[:, :, 0, 0]  # every used slot holds the count; slot 0 is used if any
    if np.any(found[:, :2] > CONTACT_SLOTS):
        raise ValueError(f"a pad touches the object at more than {CONTACT_SLOTS} points (CONTACT_SLOTS)")
    sums = []
    for pad in range(2):
        total = np.zeros(n)
        for slot in range(CONTACT_SLOTS):  # in order, as a scan of the contacts adds them
            used = blocks[:, pad, slot, 0] > 0
            total = total + np.where(used, np.abs(blocks[:, pad, slot, 1]), 0.0)
        sums.append(total)
    others = (found[:, 2] - found[:, 0] - found[:, 1]).astype(np.int64)
    return sums[0], sums[1], others
