"""MuJoCo plant of the in-hand regrasping paper ("Dynamic In-Hand Regrasping Using a
High-Speed Robot Hand and High-Speed Vision", section 4.1): two planar 2-DoF fingers
with hemispherical tips and a cube on a low-friction table.

Frame R of the paper is the world frame, z up: x away from the palm, y across it, the
table at z = 0. Each joint turns about -z, so a positive angle turns a link clockwise as
in the paper's eq. 5, and ``qpos`` is the paper's theta directly. The fingers move in
the plane z = ``finger_height``; only their links and tips collide, and only with the
cube (no palm, no finger-finger contact).

Actuation: one torque motor per joint, saturated at ``torque_limit``. The joint servo
(velocity control while rotating, position control while releasing and catching) runs in
the Rust controller at 1 kHz from encoder readings, as on the real hand; MuJoCo holds
each torque for the whole control period.

Contact settings, and why:
* timestep 0.1 ms, ``implicitfast``: ten physics steps per control tick; the fingertips
  sweep up to ~3 m/s, i.e. 0.3 mm a step, well under the 8.5 mm tip radius.
* elliptic friction cone with ``impratio = 10``: a stiffer friction constraint, so the
  tips roll on the cube instead of creeping (the rolling kinematics assume no slip).
* tip-cube: ``condim = 3`` (sliding friction only: the hemispheres are free to roll, as
  point contacts in the paper), friction 1.0 (rubber tips).
* cube-table: friction 0.07 (the paper's low-friction table, e.g. a PTFE sheet). MuJoCo
  combines geom frictions by their maximum, so the cube's own friction is set to the
  table's and the tips carry the high value.
* ``solref = (0.002, 1)``, ``solimp = (0.95, 0.99, 0.001)``: stiff, critically damped
  contacts (time constant 20 timesteps) that keep penetration to a fraction of a mm.
* tips: ``solref = (0.01, 1)`` on the finger geoms (MuJoCo averages the two geoms'
  solref, so tip-cube contacts get ~0.006 s): rubber tips that absorb the catch impact
  instead of kicking the cube on by several degrees.

Ground truth for the record: a MuJoCo ``contact`` sensor per finger (the cube against
the finger's subtree: both links and the tip), ``FINGER_CONTACT_SLOTS`` contacts each,
in contact order (:func:`finger_forces_of`: the fingers' normal forces as a scan of the
contacts sums them, :meth:`TwoFingerHandPlant.finger_forces_pair`). Sensors change no
physics; they let a native tick record the forces as one copy of ``sensordata``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp import _native
from regrasp.kinematics import PlanarFinger
from regrasp.plants import physics
from regrasp.plants.sensor_rows import Gathers

JOINTS = ("left_theta1", "left_theta2", "right_theta1", "right_theta2")
TIPS = ("left_tip", "right_tip")
SIDES = ("left", "right")
#: Contacts each finger's sensor keeps (two capsules and a sphere on a box make at most 5);
#: each slot holds the count of matching contacts (0 in an unused slot) and the force in
#: the contact frame.
FINGER_CONTACT_SLOTS = 8
CONTACT_WIDTH = len(SIDES) * FINGER_CONTACT_SLOTS * 4


@dataclass(frozen=True)
class HandParameters:
    """A planar two-finger hand and its drive; the defaults are the in-hand regrasping
    paper's geometry, masses and limits chosen here. Other hands are this finger
    :meth:`scaled` with a drive of their own (the disk-spinning plant's)."""

    l1: float = 0.0635
    l2: float = 0.0365
    tip_radius: float = 0.0085
    base_offset: float = 0.045
    link_radius: float = 0.005
    link1_mass: float = 0.040
    link2_mass: float = 0.025
    # Reflected rotor inertia of a geared high-speed joint (kg m^2): it dominates the
    # joint inertia and sets how high the 1 kHz servo gains can go.
    armature: float = 2e-4
    damping: float = 0.002
    torque_limit: float = 2.0
    finger_height: float = 0.025

    def scaled(self, k: float) -> HandParameters:
        """This finger ``k`` times larger: links and tip radius times ``k``. Spacing,
        masses and drive stay as they are (they do not follow from the shape); give
        the new hand's with :func:`dataclasses.replace`."""
        return replace(self, l1=k * self.l1, l2=k * self.l2, tip_radius=k * self.tip_radius)


@dataclass(frozen=True)
class ContactParameters:
    timestep: float = 1e-4
    impratio: float = 10.0
    tip_friction: float = 1.0
    table_friction: float = 0.07
    solref: tuple[float, float] = (0.002, 1.0)
    # Rubber fingertips: a softer, damped contact (MuJoCo averages the two geoms' solref).
    tip_solref: tuple[float, float] = (0.01, 1.0)
    solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)


def _yaw(w: Any, qx: Any, qy: Any, qz: Any) -> Any:
    """The rotation about z of quaternion (w, qx, qy, qz), in (-pi, pi]: floats or arrays,
    element by element the same operations (numpy's arctan2 either way: its SIMD kernels
    may differ from libm's in the last bit)."""
    return np.arctan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))


def _fmt(*values: float) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def build_mjcf(hand: HandParameters, contact: ContactParameters, cube_size: float, cube_mass: float) -> str:
    """The MJCF of the hand and a cube of side ``cube_size`` (m) and mass ``cube_mass`` (kg)."""
    h = hand
    fingers = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        fingers.append(
            f"""
    <body name="{side}_link1" pos="0 {_fmt(sign * h.base_offset)} {_fmt(h.finger_height)}">
      <joint name="{side}_theta1" type="hinge" axis="0 0 -1" armature="{_fmt(h.armature)}" damping="{_fmt(h.damping)}"/>
      <geom name="{side}_link1" class="finger" type="capsule" fromto="0 0 0 {_fmt(h.l1)} 0 0" size="{_fmt(h.link_radius)}" mass="{_fmt(h.link1_mass)}"/>
      <body name="{side}_link2" pos="{_fmt(h.l1)} 0 0">
        <joint name="{side}_theta2" type="hinge" axis="0 0 -1" armature="{_fmt(h.armature)}" damping="{_fmt(h.damping)}"/>
        <geom name="{side}_link2" class="finger" type="capsule" fromto="0 0 0 {_fmt(h.l2)} 0 0" size="{_fmt(h.link_radius)}" mass="{_fmt(h.link2_mass * 0.6)}"/>
        <geom name="{side}_tip" class="finger" type="sphere" pos="{_fmt(h.l2)} 0 0" size="{_fmt(h.tip_radius)}" mass="{_fmt(h.link2_mass * 0.4)}" rgba="0.9 0.5 0.2 1"/>
      </body>
    </body>"""
        )
    motors = "\n".join(
        f'    <motor name="{j}" joint="{j}" ctrlrange="{_fmt(-h.torque_limit, h.torque_limit)}"/>' for j in JOINTS
    )
    contacts = "\n".join(
        f'    <contact name="{side}_contact" geom1="cube" subtree2="{side}_link1" num="{FINGER_CONTACT_SLOTS}"'
        ' data="found force"/>'
        for side in SIDES
    )
    half = cube_size / 2
    return f"""<mujoco model="two_finger_hand">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{_fmt(contact.timestep)}" integrator="implicitfast" cone="elliptic" impratio="{_fmt(contact.impratio)}" gravity="0 0 -9.81"/>
  <visual><quality shadowsize="0"/><global offwidth="640" offheight="490"/></visual>
  <default>
    <geom solref="{_fmt(*contact.solref)}" solimp="{_fmt(*contact.solimp)}"/>
    <default class="finger">
      <geom contype="2" conaffinity="0" condim="3" friction="{_fmt(contact.tip_friction)} 0.005 0.0001" solref="{_fmt(*contact.tip_solref)}" rgba="0.6 0.6 0.65 1"/>
    </default>
  </default>
  <worldbody>
    <light pos="0.1 0 0.6" dir="0 0 -1" directional="true"/>
    <camera name="top" pos="0.09 0 0.5" xyaxes="0 -1 0 1 0 0" mode="fixed" projection="orthographic" fovy="0.16"/>
    <geom name="table" type="plane" pos="0.09 0 0" size="0.2 0.2 0.01" contype="1" conaffinity="1" condim="3"
          friction="{_fmt(contact.table_friction)} 0.005 0.0001" rgba="0.85 0.85 0.8 1"/>
{"".join(fingers)}
    <body name="cube" pos="0.1 0 {_fmt(half)}">
      <freejoint name="cube"/>
      <geom name="cube" type="box" size="{_fmt(half, half, half)}" mass="{_fmt(cube_mass)}" contype="1" conaffinity="3"
            condim="3" friction="{_fmt(contact.table_friction)} 0.005 0.0001" rgba="0.15 0.35 0.8 1"/>
    </body>
  </worldbody>
  <actuator>
{motors}
  </actuator>
  <sensor>
{contacts}
  </sensor>
</mujoco>
"""


class TwoFingerHandPlant:
    """The simulated hand and cube. Time is kept in integer nanoseconds.

    Ground truth (``joint_positions``, ``cube_pose``, ``tip_forces``) is for sensors and
    the judge; controllers get measurements from :mod:`regrasp.sensors`.
    """

    def __init__(
        self,
        cube_size: float,
        cube_mass: float,
        hand: HandParameters | None = None,
        contact: ContactParameters | None = None,
    ) -> None:
        self.hand = hand or HandParameters()
        self.contact = contact or ContactParameters()
        self.cube_size = cube_size
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(self.hand, self.contact, cube_size, cube_mass))
        self.data = mujoco.MjData(self.model)
        self.timestep_ns = int(round(self.contact.timestep * 1e9))
        self.t_ns = 0
        self._joint_qpos = np.array([self.model.joint(j).qposadr[0] for j in JOINTS])
        self._joint_dof = np.array([self.model.joint(j).dofadr[0] for j in JOINTS])
        cube = self.model.joint("cube")
        self._cube_qpos = int(cube.qposadr[0])
        self._cube_dof = int(cube.dofadr[0])
        self._cube_geom = self.model.geom("cube").id
        self._tip_geoms = [self.model.geom(t).id for t in TIPS]
        self._finger_geoms = {
            side: {self.model.geom(f"{side}_{part}").id for part in ("link1", "link2", "tip")}
            for side in ("left", "right")
        }
        self.fingers = {
            side: PlanarFinger(self.hand.l1, self.hand.l2, self.hand.tip_radius, self.hand.base_offset, side)
            for side in ("left", "right")
        }
        self._force = np.zeros(6)
        self._elliptic = int(self.model.opt.cone) == int(mujoco.mjtCone.mjCONE_ELLIPTIC)
        # The geom of each finger part -> 0 (left) or 1 (right), for the contact scans.
        self._side_of_geom = {g: i for i, side in enumerate(("left", "right")) for g in self._finger_geoms[side]}
        # The joints' qpos entries are adjacent: one slice reads them without a gather.
        first = int(self._joint_qpos[0])
        contiguous = np.array_equal(self._joint_qpos, np.arange(first, first + len(JOINTS)))
        self._joint_slice = slice(first, first + len(JOINTS)) if contiguous else None
        if self.model.nsensordata != CONTACT_WIDTH:
            raise ValueError(f"the plant's sensors are the fingers' contact sensors, {CONTACT_WIDTH} values")

    # ----- state -----------------------------------------------------------------
    def place(
        self, cube_xy: tuple[float, float], cube_theta: float, grasp_x: float, t_ns: int = 0
    ) -> npt.NDArray[np.float64]:
        """Puts the cube at ``cube_xy`` turned by ``cube_theta`` and both fingertips on its
        side faces at the contact abscissa ``grasp_x``; returns the joint angles."""
        mujoco.mj_resetData(self.model, self.data)
        half = self.cube_size / 2
        x, y = cube_xy
        q = np.zeros(4)
        c, s = np.cos(cube_theta), np.sin(cube_theta)
        along = grasp_x - x
        for i, (side, sign) in enumerate((("left", 1.0), ("right", -1.0))):
            normal = sign * np.array([-s, c])
            point = np.array([x, y]) + along * np.array([c, s]) + half * normal
            q[2 * i : 2 * i + 2] = self.fingers[side].tip_center_ik(point + self.hand.tip_radius * normal)
        self.data.qpos[self._joint_qpos] = q
        self.data.qpos[self._cube_qpos : self._cube_qpos + 7] = [
            x,
            y,
            half,
            np.cos(cube_theta / 2),
            0,
            0,
            np.sin(cube_theta / 2),
        ]
        mujoco.mj_forward(self.model, self.data)
        self.t_ns = t_ns
        return q

    def set_torque(self, torque: npt.ArrayLike) -> None:
        self.data.ctrl[:] = torque

    def advance(self, t_ns: int) -> None:
        """Steps the physics by as many whole timesteps as fit before ``t_ns``."""
        steps = (t_ns - self.t_ns) // self.timestep_ns
        if steps > 0:
            physics.step(self.model, self.data, steps)
            self.t_ns += steps * self.timestep_ns

    def native_stepper(self) -> _native.MjStepper:
        """This plant's physics stepped natively, as :meth:`advance` steps it (whole steps
        since t = 0); after the run, :meth:`steps_done` takes its count back."""
        steps = self.t_ns // self.timestep_ns
        return physics.native_stepper(self.model, self.data, self.timestep_ns, steps_done=steps)

    def steps_done(self, stepper: _native.MjStepper) -> None:
        """The time a :meth:`native_stepper` reached, counted here in its whole steps."""
        done = stepper.steps_done
        if done is None:
            raise ValueError("the stepper counts no steps: make it with native_stepper()")
        self.t_ns = int(done) * self.timestep_ns

    def kernel_wiring(self) -> tuple[list[npt.NDArray[np.float64]], Gathers, Gathers, Gathers]:
        """What a native tick kernel reads and writes here: the views (``qpos``, ``qvel``,
        ``ctrl``, ``sensordata``) and, as (view, index) pairs, the encoders' truth (the
        joints' ``qpos``), the command (the motors' ``ctrl``) and the recorded state: the
        whole ``qpos`` and ``qvel``, then the fingers' contact sensors."""
        d = self.data
        views = [d.qpos, d.qvel, d.ctrl, d.sensordata]
        sensed = [(0, int(i)) for i in self._joint_qpos]
        command = [(2, i) for i in range(self.model.nu)]
        recorded = [(0, i) for i in range(self.model.nq)] + [(1, i) for i in range(self.model.nv)]
        recorded += [(3, i) for i in range(CONTACT_WIDTH)]
        return views, sensed, command, recorded

    def joint_positions(self) -> npt.NDArray[np.float64]:
        q: npt.NDArray[np.float64] = self.data.qpos[
            self._joint_qpos if self._joint_slice is None else self._joint_slice
        ].copy()
        return q

    def joint_velocities(self) -> npt.NDArray[np.float64]:
        qd: npt.NDArray[np.float64] = self.data.qvel[self._joint_dof].copy()
        return qd

    def cube_pose(self) -> tuple[float, float, float, float]:
        """(x, y, z, yaw) of the cube, yaw in (-pi, pi]."""
        x, y, z, w, qx, qy, qz = self.data.qpos[self._cube_qpos : self._cube_qpos + 7].tolist()
        # Python floats: the same IEEE operations as numpy's scalars, without their cost.
        return x, y, z, float(_yaw(w, qx, qy, qz))

    def cube_poses(self, qpos: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """:meth:`cube_pose` of each row of recorded ``qpos`` (n, nq): (n, 4) x, y, z, yaw."""
        c = qpos[:, self._cube_qpos : self._cube_qpos + 7]
        out = np.empty((len(qpos), 4))
        out[:, :3] = c[:, :3]
        out[:, 3] = _yaw(c[:, 3], c[:, 4], c[:, 5], c[:, 6])
        return out

    def cube_velocities(self, qvel: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """:meth:`cube_velocity` of each row of recorded ``qvel`` (n, nv): (n, 6)."""
        twist: npt.NDArray[np.float64] = qvel[:, self._cube_dof : self._cube_dof + 6]
        return twist

    def joint_positions_of(self, qpos: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """:meth:`joint_positions` of each row of recorded ``qpos`` (n, nq): (n, 4)."""
        q: npt.NDArray[np.float64] = qpos[:, self._joint_qpos if self._joint_slice is None else self._joint_slice]
        return q

    def cube_velocity(self) -> npt.NDArray[np.float64]:
        """(vx, vy, vz, wx, wy, wz) of the cube in the world frame."""
        v = self.data.qvel[self._cube_dof : self._cube_dof + 6]
        return np.array(v, dtype=float)

    def tip_contact_points(self) -> dict[str, npt.NDArray[np.float64] | None]:
        """Where each fingertip touches the cube now (world x, y), or None."""
        out: dict[str, npt.NDArray[np.float64] | None] = {"left": None, "right": None}
        for i in range(self.data.ncon):
            con = self.data.contact[i]
            for side, tip in zip(("left", "right"), self._tip_geoms):
                if {con.geom1, con.geom2} == {tip, self._cube_geom}:
                    out[side] = np.array(con.pos[:2])
        return out

    def finger_forces(self) -> dict[str, float]:
        """Total normal force (N) each finger exerts on the cube now."""
        left, right = self.finger_forces_pair()
        return {"left": left, "right": right}

    def finger_forces_pair(self) -> tuple[float, float]:
        """(left, right): :meth:`finger_forces` as a pair, summed in contact order."""
        total = [0.0, 0.0]
        d = self.data
        if d.ncon == 0:
            return 0.0, 0.0
        cube, side_of = self._cube_geom, self._side_of_geom
        con = d.contact
        rows: list[int] | None = None
        for i, (g1, g2) in enumerate(con.geom.tolist()):
            if g1 == cube:
                side = side_of.get(g2)
            elif g2 == cube:
                side = side_of.get(g1)
            else:
                continue
            if side is None:
                continue
            # mj_contactForce's normal component: with elliptic cones a copy of the
            # contact's first constraint row (0 without one), read directly.
            if self._elliptic:
                if rows is None:
                    rows = con.efc_address.tolist()
                row = rows[i]
                total[side] += float(d.efc_force[row]) if row >= 0 else 0.0
            else:
                mujoco.mj_contactForce(self.model, d, i, self._force)
                total[side] += float(self._force[0])
        return total[0], total[1]


def finger_forces_of(contacts: npt.NDArray[np.float64]) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Over ``n`` ticks of the fingers' contact sensors (n, CONTACT_WIDTH) (``sensordata``),
    at once: each finger's total normal force on the cube (N), summed in contact order
    (:meth:`TwoFingerHandPlant.finger_forces_pair`'s figure). A finger with more contacts
    than its sensor keeps raises ValueError."""
    n = len(contacts)
    blocks = contacts.reshape(n, len(SIDES), FINGER_CONTACT_SLOTS, 4)
    if np.any(blocks[:, :, 0, 0] > FINGER_CONTACT_SLOTS):
        raise ValueError(f"a finger touches the cube at more than {FINGER_CONTACT_SLOTS} points (FINGER_CONTACT_SLOTS)")
    sums = []
    for side in range(len(SIDES)):
        total = np.zeros(n)
        for slot in range(FINGER_CONTACT_SLOTS):  # in order, as a scan of the contacts adds them
            total = total + np.where(blocks[:, side, slot, 0] > 0, blocks[:, side, slot, 1], 0.0)
        sums.append(total)
    return sums[0], sums[1]
