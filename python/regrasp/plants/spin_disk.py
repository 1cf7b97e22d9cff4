"""MuJoCo plant of the disk-spinning paper ("Nonprehensile Manipulation for Rapid Object
Spinning via Multisensory Learning from Demonstration", section 5.1): a planar
two-finger hand, 2 DoF a finger, over an aluminium disk on a table bearing.

Frame R of the hand is the world frame, z up: x away from the palm, y across it. Each
joint turns about -z, so a positive angle turns a link clockwise and ``qpos`` is the
controller's theta directly; the disk's hinge turns about -z too, so its angle is
positive clockwise, the direction of the paper's spin.

What was taken, and why:

* the disk: I = 0.057 kg m^2 as the paper says. An aluminium cylinder (2700 kg/m^3) of
  that inertia 30 mm thick has a radius of 145.5 mm and a mass of 5.4 kg
  (I = m r^2 / 2); it turns on a hinge (the table bearing) with viscous damping
  ``bearing_damping`` (N m s/rad) and a little dry friction.
* the fingers: the in-hand paper's planar finger scaled by 3 (links 190.5 and 109.5 mm,
  a 25.5 mm rubber tip), bases 230 mm off the centre line, the disk's centre 200 mm
  from the palm (:meth:`regrasp._native.SpinHand.defaults`): the paper gives no link
  lengths.
* the drive: 84:1 geared motors, rated 11.6 mN m, 9270 rpm: 0.97 N m and 11.6 rad/s at
  the joint. The torque limit is the actuators' ``ctrlrange``; the speed is limited by
  the rotor's reflected inertia (``armature``, 3.5e-4 kg m^2: a 0.5 g cm^2 rotor times
  84^2) and a back-EMF-like joint damping.
* contact: rubber tips that roll and grip, ``condim = 3`` with friction ``tip_friction``
  (the trial randomises it), soft ``solref`` (the rubber's give), elliptic cones with
  ``impratio = 10`` (a stiff friction constraint, so the tips roll rather than creep).
* the fingertip 3-axis force sensors: the contact force of each tip on the disk (world
  frame), before the sensor model's noise: a MuJoCo ``contact`` sensor per tip against
  the disk, ``mj_contactForce``'s figure, computed inside the step.

Time is kept in integer nanoseconds; the physics steps at ``timestep`` (0.5 ms, two
steps a control tick).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp import _native
from regrasp.plants import physics
from regrasp.plants.sensor_rows import Gathers, consecutive, contact_force_in_world
from regrasp.plants.two_finger_hand import HandParameters

__all__ = ["SPIN_HAND", "DiskParameters", "HandParameters", "SpinDiskPlant", "build_mjcf", "tip_forces_of"]

Array = npt.NDArray[np.float64]
JOINTS = ("left_theta1", "left_theta2", "right_theta1", "right_theta2")
TIPS = ("left_tip", "right_tip")
# Each tip's contact sensor: found, the force in the contact frame, the frame's normal
# (from the tip into the disk) and first tangent: 10 values a tip, 20 in all.
CONTACT_DATA = ("found", "force", "normal", "tangent")
CONTACT_WIDTH = 2 * 10


# The in-hand paper's finger scaled by 3 (lengths as ``SpinHand.defaults()``), on this
# plant's spacing, links and drive. Its ``finger_height`` is not used: the fingers move
# in the disk's mid-plane.
SPIN_HAND = replace(
    HandParameters().scaled(3.0),
    base_offset=0.23,
    link_radius=0.008,
    link1_mass=0.12,
    link2_mass=0.10,
    armature=3.5e-4,
    damping=0.01,
    torque_limit=0.97,
)


@dataclass(frozen=True)
class DiskParameters:
    """The disk on its bearing and the contact between tips and disk."""

    x: float = 0.20
    radius: float = 0.1455
    thickness: float = 0.03
    inertia: float = 0.057
    bearing_damping: float = 0.004
    bearing_friction: float = 0.015
    tip_friction: float = 1.0
    timestep: float = 5e-4
    tip_solref: tuple[float, float] = (0.006, 1.0)
    solimp: tuple[float, float, float] = (0.9, 0.99, 0.002)

    @property
    def mass(self) -> float:
        """The mass that gives a uniform cylinder of this radius the stated inertia (kg)."""
        return 2.0 * self.inertia / self.radius**2


def _fmt(*values: float) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def build_mjcf(hand: HandParameters, disk: DiskParameters) -> str:
    """The MJCF of the hand over the disk."""
    h, k = hand, disk
    z = k.thickness / 2
    fingers = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        fingers.append(
            f"""
    <body name="{side}_link1" pos="0 {_fmt(sign * h.base_offset)} {_fmt(z)}">
      <joint name="{side}_theta1" type="hinge" axis="0 0 -1" armature="{_fmt(h.armature)}" damping="{_fmt(h.damping)}"/>
      <geom name="{side}_link1" class="finger" type="capsule" fromto="0 0 0 {_fmt(h.l1)} 0 0" size="{_fmt(h.link_radius)}" mass="{_fmt(h.link1_mass)}"/>
      <body name="{side}_link2" pos="{_fmt(h.l1)} 0 0">
        <joint name="{side}_theta2" type="hinge" axis="0 0 -1" armature="{_fmt(h.armature)}" damping="{_fmt(h.damping)}"/>
        <geom name="{side}_link2" class="finger" type="capsule" fromto="0 0 0 {_fmt(h.l2 - h.tip_radius)} 0 0" size="{_fmt(h.link_radius)}" mass="{_fmt(h.link2_mass * 0.6)}"/>
        <geom name="{side}_tip" class="tip" type="sphere" pos="{_fmt(h.l2)} 0 0" size="{_fmt(h.tip_radius)}" mass="{_fmt(h.link2_mass * 0.4)}"/>
      </body>
    </body>"""
        )
    motors = "\n".join(
        f'    <motor name="{j}" joint="{j}" ctrlrange="{_fmt(-h.torque_limit, h.torque_limit)}"/>' for j in JOINTS
    )
    # The fingertip force sensors' truth: a MuJoCo contact sensor per tip against the disk.
    contacts = "\n".join(
        f'    <contact name="{t}_contact" geom1="{t}" geom2="disk" num="1" data="{" ".join(CONTACT_DATA)}"/>'
        for t in TIPS
    )
    return f"""<mujoco model="spin_disk">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{_fmt(k.timestep)}" integrator="implicitfast" cone="elliptic" impratio="10" gravity="0 0 -9.81"/>
  <visual><global offwidth="640" offheight="480"/></visual>
  <default>
    <default class="finger">
      <geom contype="0" conaffinity="0" rgba="0.6 0.6 0.65 1"/>
    </default>
    <default class="tip">
      <geom contype="2" conaffinity="0" condim="3" friction="{_fmt(k.tip_friction)} 0.005 0.0001"
            solref="{_fmt(*k.tip_solref)}" solimp="{_fmt(*k.solimp)}" rgba="0.15 0.15 0.15 1"/>
    </default>
  </default>
  <worldbody>
    <light pos="0.2 0 0.8" dir="0 0 -1" directional="true"/>
    <camera name="top" pos="{_fmt(k.x)} 0 0.9" xyaxes="0 -1 0 1 0 0" mode="fixed"/>
{"".join(fingers)}
    <body name="disk" pos="{_fmt(k.x)} 0 {_fmt(z)}">
      <joint name="disk" type="hinge" axis="0 0 -1" damping="{_fmt(k.bearing_damping)}" frictionloss="{_fmt(k.bearing_friction)}"/>
      <geom name="disk" type="cylinder" size="{_fmt(k.radius, z)}" mass="{_fmt(k.mass)}" contype="0" conaffinity="2"
            condim="3" friction="{_fmt(k.tip_friction)} 0.005 0.0001" solref="{_fmt(*k.tip_solref)}" solimp="{_fmt(*k.solimp)}" rgba="0.75 0.77 0.8 1"/>
      <geom name="tag" type="box" pos="{_fmt(0.6 * k.radius)} 0 {_fmt(z)}" size="0.02 0.01 0.0005" contype="0" conaffinity="0" mass="0" rgba="0.8 0.1 0.1 1"/>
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


class SpinDiskPlant:
    """The simulated hand and disk. Ground truth (``joint_positions``, ``disk_angle``,
    ``tip_forces``) is for the sensors and the judge; a controller gets measurements."""

    def __init__(self, hand: HandParameters | None = None, disk: DiskParameters | None = None) -> None:
        self.hand = hand or SPIN_HAND
        self.disk = disk or DiskParameters()
        self.model = mujoco.MjModel.from_xml_string(build_mjcf(self.hand, self.disk))
        self.data = mujoco.MjData(self.model)
        self.timestep_ns = int(round(self.disk.timestep * 1e9))
        self.t_ns = 0
        self._joint_qpos = np.array([self.model.joint(j).qposadr[0] for j in JOINTS])
        self._joint_dof = np.array([self.model.joint(j).dofadr[0] for j in JOINTS])
        self._disk_qpos = int(self.model.joint("disk").qposadr[0])
        self._disk_dof = int(self.model.joint("disk").dofadr[0])
        self._disk_geom = self.model.geom("disk").id
        self._tip_geoms = [self.model.geom(t).id for t in TIPS]
        # Views taken once (a MuJoCo array attribute builds a new view at each access).
        self._qpos, self._qvel, self._ctrl = self.data.qpos, self.data.qvel, self.data.ctrl
        self._sensordata, self._geom_xpos = self.data.sensordata, self.data.geom_xpos
        self._joints = consecutive("the joints' qpos", self._joint_qpos)
        if self.model.nsensordata != CONTACT_WIDTH:
            raise ValueError(f"the plant's sensors are the tips' contact sensors, {CONTACT_WIDTH} values")

    def place(self, q: Array, disk_angle: float) -> None:
        """Puts the fingers at joint angles ``q`` (4,) and the disk at ``disk_angle``, at rest."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self._joint_qpos] = q
        self.data.qpos[self._disk_qpos] = disk_angle
        mujoco.mj_forward(self.model, self.data)
        self.t_ns = 0

    def set_torques(self, tau: Array) -> None:
        """Joint torques (4,) (N m), clipped by the actuators' range."""
        self._ctrl[:] = tau

    def advance(self, t_prev_ns: int, t_ns: int) -> None:
        """Steps the physics from ``t_prev_ns`` to ``t_ns`` holding the torques."""
        n = (t_ns - t_prev_ns) // self.timestep_ns
        if n > 0:
            physics.step(self.model, self.data, int(n))
        self.t_ns = t_ns

    def native_stepper(self) -> _native.MjStepper:
        """This plant's physics stepped natively, as :meth:`advance` steps it."""
        return physics.native_stepper(self.model, self.data, self.timestep_ns)

    def kernel_wiring(self, *, record: bool) -> tuple[list[Array], Gathers, Gathers, Gathers]:
        """What a native tick kernel reads and writes here: the views (``qpos``, ``qvel``,
        ``ctrl``, ``sensordata``, ``geom_xpos``) and, as (view, index) pairs, the
        encoders' truth (the joints' ``qpos``), the command (the torques' ``ctrl``) and
        the recorded truth: the disk's angle and rate, the joints, and with ``record``
        the contact sensors (:meth:`contact_sensors`) and the tip centres
        (:meth:`tip_centers`, row-major)."""
        views = [self._qpos, self._qvel, self._ctrl, self._sensordata, self._geom_xpos]
        joints = [(0, int(i)) for i in self._joint_qpos]
        command = [(2, i) for i in range(self.model.nu)]
        recorded = [(0, self._disk_qpos), (1, self._disk_dof), *joints]
        if record:
            recorded += [(3, i) for i in range(CONTACT_WIDTH)]
            recorded += [(4, 3 * int(g) + axis) for g in self._tip_geoms for axis in (0, 1)]
        return views, joints, command, recorded

    @property
    def joint_positions(self) -> Array:
        positions: Array = self._qpos[self._joints].copy()
        return positions

    @property
    def joint_velocities(self) -> Array:
        return np.array(self.data.qvel[self._joint_dof])

    @property
    def disk_angle(self) -> float:
        """The disk's angle (rad, clockwise, not wrapped)."""
        return float(self.data.qpos[self._disk_qpos])

    @property
    def disk_rate(self) -> float:
        return float(self.data.qvel[self._disk_dof])

    def tip_forces(self) -> Array:
        """Force of each tip on the disk (2, 2), world x and y (N): the 3-axis sensors'
        truth (their z, along the hinge, carries nothing here): :func:`tip_forces_of`
        of the contact sensors now."""
        forces: Array = tip_forces_of(self.contact_sensors()[None])[0]
        return forces

    def contact_sensors(self) -> Array:
        """(CONTACT_WIDTH,): the tips' contact sensors now (a copy), the input of
        :func:`tip_forces_of`."""
        values: Array = self._sensordata.copy()
        return values

    def touching(self) -> tuple[bool, bool]:
        """Whether each tip touches the disk."""
        d = self.data
        seen = [False, False]
        for i in range(d.ncon):
            g1, g2 = int(d.contact[i].geom1), int(d.contact[i].geom2)
            for side, tip in enumerate(self._tip_geoms):
                if {g1, g2} == {tip, self._disk_geom}:
                    seen[side] = True
        return seen[0], seen[1]

    def tip_centers(self) -> Array:
        """The tip centres (2, 2) from the simulator (m)."""
        centres: Array = self._geom_xpos[self._tip_geoms, :2]
        return centres


def tip_forces_of(contacts: Array) -> Array:
    """(n, 2, 2): each tip's force on the disk (N, world x and y) from ``n`` rows of the
    tips' contact sensors (n, CONTACT_WIDTH) (:meth:`SpinDiskPlant.contact_sensors`),
    at once; zero where a tip does not touch. The sensor's frame is its normal (from
    the tip into the disk), first tangent and their cross product, and its force is the
    tip's push on the disk in that frame (``mj_contactForce``'s figure)."""
    n = len(contacts)
    c = contacts.reshape(n, 2, 10)
    force, normal, tangent = c[..., 1:4], c[..., 4:7], c[..., 7:10]
    world = contact_force_in_world(force, normal, tangent)
    out = np.zeros((n, 2, 2))
    out += np.where((c[..., 0] > 0)[..., None], world[..., :2], 0.0)
    return out


def disk_mass(radius: float, inertia: float) -> float:
    """Mass of a uniform cylinder of ``radius`` with polar inertia ``inertia`` (kg)."""
    return 2.0 * inertia / radius**2


def aluminium_radius(inertia: float, thickness: float, density: float = 2700.0) -> float:
    """Radius of an aluminium cylinder ``thickness`` thick with polar inertia ``inertia`` (m)."""
    return float((2.0 * inertia / (density * math.pi * thickness)) ** 0.25)
