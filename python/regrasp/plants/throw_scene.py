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

__all__ = ["ObjectBody", "ThrowScene", "build_model"]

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
        self._pad_geoms = (self.model.geom("left_finger_pad").id, self.model.geom("right_finger_pad").id)
        self._pinch = int(self.model.site("pinch").id)
        self._force = np.empty(6)
        self._elliptic = int(self.model.opt.cone) == int(mujoco.mjtCone.mjCONE_ELLIPTIC)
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
        """Ground truth in one scan of the contacts: :meth:`pad_forces` (each pad's sum
        in contact order) and :meth:`object_contacts_other_than_pads`."""
        d = self.data
        if d.ncon == 0:
            return 0.0, 0.0, 0
        left_force = right_force = 0.0
        others = 0
        obj, (left, right) = self._object_geom, self._pad_geoms
        con = d.contact
        rows: list[int] | None = None
        for i, (g1, g2) in enumerate(con.geom.tolist()):
            if g1 == obj:
                other = g2
            elif g2 == obj:
                other = g1
            else:
                continue
            if other != left and other != right:
                others += 1
                continue
            # mj_contactForce's normal component: with elliptic cones a copy of the
            # contact's first constraint row (0 without one); read directly, it saves a
            # call per contact.
            if not self._elliptic:
                mujoco.mj_contactForce(self.model, d, i, self._force)
                force = float(self._force[0])
            else:
                if rows is None:
                    rows = con.efc_address.tolist()
                row = rows[i]
                force = float(d.efc_force[row]) if row >= 0 else 0.0
            if other == left:
                left_force += abs(force)
            else:
                right_force += abs(force)
        return left_force, right_force, others
