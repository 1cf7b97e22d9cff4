"""MuJoCo plant of "Regrasping Control by Multi-fingered Robot Hand": a four-finger,
13-joint hand over a vertical PVC pipe, with 6-axis force/torque sensors in the
fingertips.

Frame: the world, z up, the pipe's axis on the z axis with its centre at the origin at
the start. The palm is above the pipe, facing down; the thumb (finger 1) hangs at
azimuth 180 deg, opposite the middle finger, the index (2), middle (3) and ring (4)
fingers at +35, 0 and -35 deg, all at ``base_radius`` from the axis, and they curl in
to touch the pipe's side at their contact heights ``contact_heights``: the thumb, index
and ring at 20 mm above the pipe's centre, the middle finger 20 mm higher (tip centres
at least 31 mm apart: the 24 mm tips do not overlap). Each finger's mount sits its
``elbow_drop`` above its contact, so the middle finger's is 20 mm higher (a real hand's
fingers are not in one plane either: the Allegro's first and ring bases sit 1.5 mm
behind the middle's and tilt by 5 deg, and a hand closing on a pipe touches it at
different heights). The paper's "lift 20 mm along X, upward" is a lift along the world
z axis here.

The hand (figures and why):

* Joints: the thumb 4 (``th_j0`` opposition about the vertical, held at its grasp
  angle by the controller: the redundant thumb's rule; ``th_j1`` ab/adduction, ``th_j2``,
  ``th_j3`` flexion), each finger 3 (``j1`` ab/adduction about the finger's radial axis,
  ``j2``, ``j3`` flexion). The reference four-finger hand (Allegro) has three parallel
  flexion joints per finger once its ab/adduction is removed; a finger of three parallel
  joints cannot push out of its plane (``J_f`` 3 x 3 is singular), while the paper's
  ``J_fi`` is invertible, so this hand keeps the ab/adduction and two flexion joints and
  makes the distal link rigid.
* Links (Allegro figures): base 16.4 mm, proximal 54 mm, distal (medial + distal,
  rigid) 67.4 mm to the tip centre, hemispherical tip radius 12 mm; link boxes
  19.6 x 27.5 mm. The hand spans about 0.18 m across the fingers' bases (thumb to
  middle) and 0.15 m from the palm to a straight fingertip; the paper gives 203.9 x
  222.2 mm for its human-like hand with its palm, whose layout it does not give.
* Drives: each joint is driven by a 70 g, 1.4 W AC servo through a 1/80 harmonic gear
  ("directly drives each joint"): the motor of joint k sits at joint k on the link
  before it (70 g point-like masses); the reflected rotor inertia is ``armature`` =
  3e-7 kg m^2 (a 17 g rotor of 6 mm radius) x 80^2 = 2e-3 kg m^2; the torque limit is
  three times the rated 4.5 mN m (1.4 W at 3000 rpm) x 80 x 70 % efficiency = 0.75 N m;
  joint friction 0.005 N m and damping 0.01 N m s/rad (a harmonic drive's losses,
  guessed: the paper gives none).
* F/T sensors: a ``force`` and a ``torque`` sensor at each fingertip's centre, on the tip
  body (10 g: the sensor's outer shell and the hemisphere). MuJoCo gives the force the
  finger exerts on the tip body through the sensor, in the sensor frame: what the
  sensor's force channels read (:meth:`FourFingerPlant.ft_forces`, the controller's
  input). At rest that is the tip's push on the object less the tip's weight; the
  controller adds the weight back with the tip's orientation from its own kinematics (an
  F/T driver's tool-weight compensation, ``tip_mass`` of its config), and
  :meth:`FourFingerPlant.tip_forces` gives the same from the true orientation (the
  tests' reference).
* Ground truth (the recorder's and the judge's, never the controller's): a MuJoCo
  ``contact`` sensor per fingertip against the pipe and the frame position and
  velocities of the tips and the pipe, after the F/T sensors. MuJoCo computes them inside
  the step, so a trial records one copy of them a tick and :func:`contact_state_of`
  turns the rows into contact forces, points and slip speeds afterwards, at once.

Why the contacts are not in one plane: with the four contacts in one horizontal plane
the vertical load each contact carries is fixed by statics (the grasping forces are
horizontal, and the weight's line must pass inside the contact triangle with fixed
barycentric shares). The weight's line cannot lie inside both triangles {1, 2, 3} and
{1, 3, 4} (the arcs from the middle finger to the thumb on either side add up to 360
deg, so one of them is at least 180 deg): one of the two grasps needs a downward
friction force or half the weight on the middle finger, and leaves its friction cone at
h_g = 1.5 N (0.62 to 0.80 rad > atan(0.686) = 0.60 for any azimuths). With the middle
finger's contact above the others, the grasping forces along the lines from the thumb
to the middle finger lean: they push the middle finger's contact down and the thumb's
up, and the weight's split is no longer fixed by the triangle. The figures (thumb 180
deg, fingers +-35 deg, middle 20 mm higher) come from a static search of the
controller's own forces (``B_g h_g + B_m (J_oᵀ B_m)⁻¹ T`` with its weights, h_g = 1.5 N
on the thumb's pairs) over azimuths and heights, with the pipe 10 % heavier: the
largest friction angle at rest is 0.52 rad in {1, 2, 3} and {1, 3, 4} and 0.50 rad in
{1, 2, 4} (0.58 with the campaign's contact randomisation), and the four contacts span
space, so eq. 22's directions from the thumb's contact are independent (|det| 0.16).
Computed before any simulation.

The pipe: 218.2 g, diameter 70 mm, 135 mm long; a PVC tube (1400 kg/m^3) of this mass
has a 5.7 mm wall, so its inertia is that of a thick tube: ``I_axis = m (r_o^2 +
r_i^2) / 2``, ``I_across = m (3 (r_o^2 + r_i^2) + L^2) / 12``. It collides as a solid
cylinder (only the fingertips touch it, on its outer face).

Contact settings, and why:

* timestep 1 ms (two steps per 2 ms control tick), ``implicitfast``.
* tip-pipe only (links and palm do not collide: the grasp is at the fingertips);
  ``condim = 3``: point contacts with sliding friction, the paper's assumption;
  friction ``mu`` (0.686 measured in the paper) on both geoms (MuJoCo takes the max).
* elliptic cone, ``impratio = 10``: the friction constraint is stiff, so a tip inside
  its cone does not creep (the test holds the pipe at 1.5 N and measures slip).
* ``solref = (0.004, 1)``, ``solimp = (0.95, 0.99, 0.001)``: stiff, critically damped
  contacts; penetration stays under 0.1 mm at the grasp forces.
* Fixture: a weld of the pipe to the world holds it while the grasp force builds up
  (``release_time``); the controller runs from t = 0 and never sees it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp import _native
from regrasp.plants import physics
from regrasp.plants.sensor_rows import Gathers, consecutive, contact_force_in_world, cross

__all__ = [
    "FINGER_NAMES",
    "JOINT_NAMES",
    "FourFingerPlant",
    "HandParameters",
    "PipeParameters",
    "build_model",
    "contact_state_of",
    "pipe_inertia",
]

Array = npt.NDArray[np.float64]

FINGER_NAMES = ("thumb", "index", "middle", "ring")
JOINT_NAMES = (
    "th_j0",
    "th_j1",
    "th_j2",
    "th_j3",
    *(f"{f}_j{k}" for f in FINGER_NAMES[1:] for k in (1, 2, 3)),
)
AZIMUTH_DEG = (180.0, 35.0, 0.0, -35.0)
# The ground-truth sensors after the F/T sensors: one MuJoCo contact sensor per fingertip
# (tip against pipe: found, force in the contact frame, position, the frame's normal and
# first tangent, 13 values), then the frame position, linear and angular velocity of each
# tip body and the pipe (9 values each).
CONTACT_DATA = ("found", "force", "pos", "normal", "tangent")
TRUTH_BODIES = (*(f"{f}_tip" for f in FINGER_NAMES), "pipe")
TRUTH_WIDTH = 4 * 13 + len(TRUTH_BODIES) * 9


@dataclass(frozen=True)
class HandParameters:
    """The hand and its drives (module docs state every figure)."""

    base_radius: float = 0.08
    base_link: float = 0.0164
    proximal: float = 0.054
    distal: float = 0.0674
    thumb_opposition_offset: float = 0.01
    tip_radius: float = 0.012
    link_half_width: tuple[float, float] = (0.0098, 0.01375)
    motor_mass: float = 0.070
    link_mass: float = 0.020
    tip_mass: float = 0.010
    armature: float = 2e-3
    damping: float = 0.01
    frictionloss: float = 0.005
    torque_limit: float = 0.75
    # Contact heights above the pipe's centre (m), thumb, index, middle, ring (module docs).
    contact_heights: tuple[float, float, float, float] = (0.02, 0.02, 0.04, 0.02)
    # Height of the flexion joint j2 above the contact: the finger meets the pipe with
    # its elbow at about 90 deg.
    elbow_drop: float = 0.0798


@dataclass(frozen=True)
class PipeParameters:
    """The PVC pipe of the paper's section 5.3 and the contact settings."""

    mass: float = 0.2182
    diameter: float = 0.070
    length: float = 0.135
    friction: float = 0.686
    density: float = 1400.0
    timestep: float = 1e-3
    impratio: float = 10.0
    noslip_iterations: int = 10
    solref: tuple[float, float] = (0.004, 1.0)
    solimp: tuple[float, float, float] = (0.95, 0.99, 0.001)

    @property
    def inner_radius(self) -> float:
        """The bore a PVC tube of this mass, diameter and length has (m)."""
        r = self.diameter / 2
        bore2 = r * r - self.mass / (self.density * math.pi * self.length)
        return math.sqrt(max(bore2, 0.0))


def pipe_inertia(p: PipeParameters) -> tuple[float, float, float]:
    """Principal moments (kg m^2) about the centre: across, across, along the axis."""
    ro2, ri2 = (p.diameter / 2) ** 2, p.inner_radius**2
    axis = p.mass * (ro2 + ri2) / 2
    across = p.mass * (3 * (ro2 + ri2) + p.length**2) / 12
    return (across, across, axis)


def _box_inertia(mass: float, half: tuple[float, float, float]) -> str:
    a, b, c = (2 * h for h in half)
    return f"{mass * (b * b + c * c) / 12:.6g} {mass * (a * a + c * c) / 12:.6g} {mass * (a * a + b * b) / 12:.6g}"


def _finger_xml(index: int, h: HandParameters) -> str:
    name = FINGER_NAMES[index]
    phi = math.radians(AZIMUTH_DEG[index])
    hw = h.link_half_width
    # Frame of the finger: x radial outward, y tangential, z up; it hangs down (-z).
    base_xyz = (h.base_radius * math.cos(phi), h.base_radius * math.sin(phi))
    z_j2 = h.contact_heights[index] + h.elbow_drop
    quat = (math.cos(phi / 2), 0.0, 0.0, math.sin(phi / 2))
    mj = h.motor_mass
    motor = h.motor_mass
    prox_half = (hw[0], hw[1], h.proximal / 2)
    dist_half = (hw[0], hw[1], (h.distal - h.tip_radius) / 2)
    base_half = (hw[0], hw[1], h.base_link / 2)
    joints = (
        f'<joint name="{name}_j1" axis="1 0 0" range="-0.6 0.6"/>'
        if index
        else '<joint name="th_j1" axis="1 0 0" range="-0.6 0.6"/>'
    )
    j2 = "th_j2" if index == 0 else f"{name}_j2"
    j3 = "th_j3" if index == 0 else f"{name}_j3"
    inner = f"""
      <body name="{name}_base" pos="0 0 0">
        {joints}
        <inertial pos="0 0 {-h.base_link:.6g}" mass="{motor:.6g}" diaginertia="{_box_inertia(motor, base_half)}"/>
        <geom type="box" size="{base_half[0]} {base_half[1]} {base_half[2]:.6g}" pos="0 0 {-h.base_link / 2:.6g}"
              contype="0" conaffinity="0" rgba="0.3 0.3 0.35 1"/>
        <body name="{name}_proximal" pos="0 0 {-h.base_link:.6g}">
          <joint name="{j2}" axis="0 1 0" range="-1.6 2.4"/>
          <inertial pos="0 0 {-0.8 * h.proximal:.6g}" mass="{mj + h.link_mass:.6g}"
                    diaginertia="{_box_inertia(mj + h.link_mass, prox_half)}"/>
          <geom type="box" size="{prox_half[0]} {prox_half[1]} {prox_half[2]:.6g}" pos="0 0 {-h.proximal / 2:.6g}"
                contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
          <body name="{name}_distal" pos="0 0 {-h.proximal:.6g}">
            <joint name="{j3}" axis="0 1 0" range="-1.6 2.4"/>
            <inertial pos="0 0 {-(h.distal - h.tip_radius) / 2:.6g}" mass="{h.link_mass:.6g}"
                      diaginertia="{_box_inertia(h.link_mass, dist_half)}"/>
            <geom type="box" size="{dist_half[0]} {dist_half[1]} {dist_half[2]:.6g}"
                  pos="0 0 {-(h.distal - h.tip_radius) / 2:.6g}" contype="0" conaffinity="0" rgba="0.5 0.5 0.55 1"/>
            <body name="{name}_tip" pos="0 0 {-h.distal:.6g}">
              <inertial pos="0 0 0" mass="{h.tip_mass:.6g}" diaginertia="5e-7 5e-7 5e-7"/>
              <geom name="{name}_tip" type="sphere" size="{h.tip_radius:.6g}" contype="1" conaffinity="0"
                    rgba="0.9 0.6 0.2 1"/>
              <site name="{name}_ft" pos="0 0 0"/>
            </body>
          </body>
        </body>
      </body>"""
    if index == 0:
        # The thumb's opposition joint above its ab/adduction, about the vertical.
        return f"""
    <body name="thumb_mount" pos="{base_xyz[0]:.6g} {base_xyz[1]:.6g} {z_j2 + h.base_link + h.thumb_opposition_offset:.6g}"
          quat="{quat[0]:.9g} 0 0 {quat[3]:.9g}">
      <joint name="th_j0" axis="0 0 1" range="-0.5 0.5"/>
      <inertial pos="0 0 0" mass="{motor:.6g}" diaginertia="1e-5 1e-5 1e-5"/>
      <body name="thumb_root" pos="0 0 {-h.thumb_opposition_offset:.6g}">{inner}
      </body>
    </body>"""
    return f"""
    <body name="{name}_mount" pos="{base_xyz[0]:.6g} {base_xyz[1]:.6g} {z_j2 + h.base_link:.6g}"
          quat="{quat[0]:.9g} 0 0 {quat[3]:.9g}">{inner}
    </body>"""


def build_model(hand: HandParameters | None = None, pipe: PipeParameters | None = None) -> mujoco.MjModel:
    """The hand over the pipe (module docs), the pipe welded to the world until released."""
    h = hand or HandParameters()
    p = pipe or PipeParameters()
    inertia = " ".join(f"{v:.9g}" for v in pipe_inertia(p))
    palm_z = max(h.contact_heights) + h.elbow_drop + h.base_link + h.thumb_opposition_offset + 0.01
    fingers = "".join(_finger_xml(i, h) for i in range(4))
    actuators = "\n    ".join(
        f'<motor name="{j}" joint="{j}" ctrllimited="true" ctrlrange="{-h.torque_limit} {h.torque_limit}"/>'
        for j in JOINT_NAMES
    )
    # The four force sensors first: their 12 readings are one slice of sensordata.
    sensors = "\n    ".join(
        [
            *(f'<force name="{f}_force" site="{f}_ft"/>' for f in FINGER_NAMES),
            *(f'<torque name="{f}_torque" site="{f}_ft"/>' for f in FINGER_NAMES),
        ]
    )
    # Ground truth for the recorder and the judge, never for the controller (module docs).
    truth = "\n    ".join(
        [
            *(
                f'<contact name="{f}_contact" geom1="{f}_tip" geom2="pipe" num="1" reduce="mindist" '
                f'data="{" ".join(CONTACT_DATA)}"/>'
                for f in FINGER_NAMES
            ),
            *(
                f'<framepos name="{b}_pos" objtype="xbody" objname="{b}"/>'
                f'<framelinvel name="{b}_linvel" objtype="xbody" objname="{b}"/>'
                f'<frameangvel name="{b}_angvel" objtype="xbody" objname="{b}"/>'
                for b in TRUTH_BODIES
            ),
        ]
    )
    sr, si = p.solref, p.solimp
    xml = f"""
<mujoco model="four_finger_hand">
  <compiler angle="radian"/>
  <option timestep="{p.timestep}" integrator="implicitfast" cone="elliptic" impratio="{p.impratio}" noslip_iterations="{p.noslip_iterations}" gravity="0 0 -9.81"/>
  <default>
    <joint armature="{h.armature}" damping="{h.damping}" frictionloss="{h.frictionloss}" limited="true"/>
    <geom solref="{sr[0]} {sr[1]}" solimp="{si[0]} {si[1]} {si[2]}" condim="3" friction="{p.friction} 0.005 0.0001"/>
  </default>
  <worldbody>
    <body name="palm" pos="0 0 {palm_z:.6g}">
      <geom type="box" size="0.1 0.07 0.01" contype="0" conaffinity="0" rgba="0.2 0.2 0.25 1"/>
    </body>
    {fingers}
    <body name="pipe" pos="0 0 0">
      <freejoint name="pipe"/>
      <inertial pos="0 0 0" mass="{p.mass}" diaginertia="{inertia}"/>
      <geom name="pipe" type="cylinder" size="{p.diameter / 2} {p.length / 2}" contype="0" conaffinity="1"
            rgba="0.85 0.85 0.9 1"/>
    </body>
  </worldbody>
  <equality>
    <weld name="fixture" body1="pipe" active="true"/>
  </equality>
  <actuator>
    {actuators}
  </actuator>
  <sensor>
    {sensors}
    {truth}
  </sensor>
</mujoco>"""
    return mujoco.MjModel.from_xml_string(xml)


def finger_ik(h: HandParameters, finger: int, tip_target: Array) -> Array:
    """The joint angles (thumb 4, others 3) that put finger `finger`'s tip centre at
    `tip_target` (world, m) with its ab/adduction in the radial plane through the target
    (the thumb's opposition at 0): two-link inverse kinematics in that plane. Raises
    ValueError naming the finger and the target when it is out of reach."""
    phi = math.radians(AZIMUTH_DEG[finger])
    target = np.asarray(tip_target, dtype=float)
    base = np.array([h.base_radius * math.cos(phi), h.base_radius * math.sin(phi)])
    # In the finger frame: x radial outward, y tangential (rotation by -phi).
    c, s = math.cos(phi), math.sin(phi)
    rel = target[:2] - base
    x_loc, y_loc = c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1]
    z_j2 = h.contact_heights[finger] + h.elbow_drop
    # j1 about the radial x axis tilts the finger's plane: the tip's y and z below j1.
    z_rel = target[2] - (z_j2 + h.base_link)
    r_yz = math.hypot(y_loc, z_rel)
    j1 = math.atan2(y_loc, -z_rel)
    # In the tilted plane: down by r_yz - base_link from j2, across by x_loc.
    down = r_yz - h.base_link
    d = math.hypot(x_loc, down)
    l1, l2 = h.proximal, h.distal
    cos3 = (d * d - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    name = FINGER_NAMES[finger]
    if not -1.0 < cos3 < 1.0:
        raise ValueError(
            f"contact of finger {finger + 1} ({name}) is unreachable: tip target {target.round(4).tolist()} m is "
            f"{d:.4f} m from its flexion joint, outside ({abs(l1 - l2):.4f}, {l1 + l2:.4f}) m"
        )
    # Elbow bent toward the pipe (-x): flexion about +y turns -z toward -x.
    j3 = math.acos(cos3)
    # Angle of the target from straight down (-z), positive toward -x (about +y).
    gamma = math.atan2(-x_loc, down)
    j2 = gamma - math.atan2(l2 * math.sin(j3), l1 + l2 * math.cos(j3))
    # Rotation about +y by a positive angle turns -z toward -x: qpos = angle.
    q = [j1, j2, j3]
    return np.array([0.0, *q] if finger == 0 else q)


@dataclass
class FourFingerPlant:
    """The MuJoCo hand and pipe of one trial: torques in, ground truth and sensor
    signals out."""

    model: mujoco.MjModel
    hand: HandParameters = field(default_factory=HandParameters)
    pipe: PipeParameters = field(default_factory=PipeParameters)

    def __post_init__(self) -> None:
        m = self.model
        self.data = mujoco.MjData(m)
        jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in JOINT_NAMES]
        self.qpos_index = m.jnt_qposadr[jid].copy()
        self.dof_index = m.jnt_dofadr[jid].copy()
        self.pipe_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "pipe")
        self.pipe_geom = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "pipe")
        self.tip_geoms = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{f}_tip") for f in FINGER_NAMES]
        self.tip_bodies = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"{f}_tip") for f in FINGER_NAMES]
        self.sites = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{f}_ft") for f in FINGER_NAMES]
        self.force_adr = [
            m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, f"{f}_force")] for f in FINGER_NAMES
        ]
        self.torque_adr = [
            m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, f"{f}_torque")] for f in FINGER_NAMES
        ]
        self.fixture = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_EQUALITY, "fixture")
        pipe_jnt = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "pipe")
        self.pipe_qpos = int(m.jnt_qposadr[pipe_jnt])
        # Per-tick reads as slices of views taken once (a MuJoCo array attribute builds a
        # new view at each access, and a Python loop per finger costs more than the
        # physics): the 13 joints, the 12 force readings, the 4 sensor sites' rotations.
        d = self.data
        self._qpos, self._ctrl, self._sensordata, self._site_xmat = d.qpos, d.ctrl, d.sensordata, d.site_xmat
        self.joint_slice = consecutive("the hand's joints in qpos", self.qpos_index)
        self.force_slice = consecutive(
            "the force sensors' readings", np.concatenate([np.arange(a, a + 3) for a in self.force_adr])
        )
        self._sites = consecutive("the F/T sensor sites", np.array(self.sites))
        gravity = m.opt.gravity
        if gravity[0] != 0.0 or gravity[1] != 0.0:
            raise ValueError(f"the F/T tare takes gravity along z, got {list(gravity)}")
        # rotᵀ (m g) with g = (0, 0, g_z) is m g_z times the rotation's last row.
        # Each row of the tip's weight repeated across the row: an elementwise product
        # (numpy's broadcasting costs more than the arithmetic here).
        self._tip_weight_z = np.repeat((m.body_mass[self.tip_bodies] * gravity[2])[:, None], 3, axis=1)
        self._raw_forces = self._sensordata[self.force_slice].reshape(4, 3)  # views, read each tick
        self._rotation_rows = self._site_xmat[self._sites, 6:9]
        first = m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, f"{FINGER_NAMES[0]}_contact")]
        self.truth_index = slice(int(first), int(first) + TRUTH_WIDTH)
        if self.truth_index.stop != m.nsensordata:
            raise ValueError("the ground-truth sensors must be the model's last sensors")

    def place(self, joints: Array) -> None:
        """The hand at `joints` (13,), the pipe upright at the origin in its fixture, at rest."""
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self.qpos_index] = joints
        self.data.eq_active[self.fixture] = 1
        mujoco.mj_forward(self.model, self.data)

    def release(self) -> None:
        """Removes the fixture: from now on only the fingers hold the pipe."""
        self.data.eq_active[self.fixture] = 0

    def command(self, torques: Array) -> None:
        """The joint torques (13,) the drives hold from now on (N m)."""
        self._ctrl[:] = torques

    def advance(self, nstep: int = 1) -> None:
        """``nstep`` physics steps under the torques commanded last."""
        physics.step(self.model, self.data, nstep)

    def native_stepper(self) -> _native.MjStepper:
        """This plant's physics stepped natively, as :meth:`advance` steps it (whole steps of
        the model's timestep an interval)."""
        return physics.native_stepper(self.model, self.data, round(self.model.opt.timestep * 1e9))

    def kernel_wiring(self) -> tuple[list[Array], Gathers, Gathers, Gathers, Gathers]:
        """What a native tick kernel reads and writes here: the views (``qpos``, ``ctrl``,
        ``sensordata``) and, as (view, index) pairs, the encoders' truth (the joints'
        ``qpos``), the F/T force channels (:meth:`ft_forces`), the command (the 13 motors'
        ``ctrl``, :meth:`command`) and the recorded truth: the pipe's ``qpos`` (position,
        quaternion) then the ground-truth sensors (:meth:`truth`)."""
        views = [self._qpos, self._ctrl, self._sensordata]
        joints = [(0, i) for i in range(self.joint_slice.start, self.joint_slice.stop)]
        forces = [(2, i) for i in range(self.force_slice.start, self.force_slice.stop)]
        command = [(1, i) for i in range(self.model.nu)]
        recorded = [(0, self.pipe_qpos + i) for i in range(7)]
        recorded += [(2, i) for i in range(self.truth_index.start, self.truth_index.stop)]
        return views, joints, forces, command, recorded

    def step(self, torques: Array, nstep: int = 1) -> None:
        """:meth:`command` then :meth:`advance`."""
        self.command(torques)
        self.advance(nstep)

    # --- ground truth -------------------------------------------------------------
    @property
    def time(self) -> float:
        return float(self.data.time)

    def joints(self) -> Array:
        joints: Array = self._qpos[self.joint_slice].copy()
        return joints

    def pipe_pose(self) -> tuple[Array, Array]:
        """Pipe position (m) and orientation (w, x, y, z)."""
        q = self.data.qpos[self.pipe_qpos : self.pipe_qpos + 7]
        return q[:3].copy(), q[3:].copy()

    def tip_centres(self) -> Array:
        return np.array([self.data.site_xpos[s] for s in self.sites])

    def truth(self) -> Array:
        """(TRUTH_WIDTH,): the ground-truth sensors now (a copy; module docs), the input of
        :func:`contact_state_of`."""
        truth: Array = self._sensordata[self.truth_index].copy()
        return truth

    def contact_state(self) -> tuple[Array, Array, Array]:
        """The fingertips' contacts with the pipe now: :func:`contact_state_of` of
        :meth:`truth` (one tick)."""
        forces, points, slip = contact_state_of(self.truth()[None])
        return forces[0], points[0], slip[0]

    def contact_forces(self) -> Array:
        """(4, 3): the force each fingertip applies to the pipe (see :meth:`contact_state`)."""
        return self.contact_state()[0]

    def contact_points(self) -> tuple[Array, Array]:
        """(4, 3) contact positions (world; NaN where a tip does not touch) and (4, 3)
        inward normals of the pipe there (horizontal, toward the axis)."""
        pts = self.contact_state()[1]
        centre, quat = self.pipe_pose()
        axis = np.zeros(3)
        mujoco.mju_rotVecQuat(axis, np.array([0.0, 0.0, 1.0]), quat)
        rel = pts - centre
        radial = rel - np.outer(rel @ axis, axis)
        normals = -radial / np.linalg.norm(radial, axis=1, keepdims=True)
        return pts, normals

    def slip_speeds(self) -> Array:
        """(4,): each contact's tangential sliding speed (m/s; see :meth:`contact_state`)."""
        return self.contact_state()[2]

    def ft_forces(self) -> Array:
        """(12,): what the fingertip sensors' force channels read, thumb first (N, each in
        its sensor frame): the force the finger exerts on its tip body (module docs)."""
        forces: Array = self._sensordata[self.force_slice].copy()
        return forces

    def tip_forces(self) -> Array:
        """(4, 3): the force each tip applies to the object in its sensor frame (N): the
        F/T reading with the tip body's weight added back by its true orientation."""
        # MuJoCo's force sensor gives the force the finger exerts on the tip body
        # (parent on child) in the site frame. With the tip at rest it balances the
        # object's push and the tip's weight, so the tip's push on the object is the
        # reading plus the weight (the tare), rotated into the site frame (rotᵀ w: with
        # gravity along z, m g_z times the last row of the site's rotation).
        out: Array = self._rotation_rows * self._tip_weight_z
        out += self._raw_forces
        return out


def contact_state_of(truth: Array) -> tuple[Array, Array, Array]:
    """The fingertips' contacts with the pipe over ``n`` ticks, from the ground-truth
    sensors' rows ``truth`` (n, TRUTH_WIDTH) (:meth:`FourFingerPlant.truth`), at once:
    (n, 4, 3) the force each tip applies to the pipe (N, world; MuJoCo's contact sensor,
    ``mj_contactForce``'s figure; zero where a tip does not touch), (n, 4, 3) the contact
    positions (world; NaN where a tip does not touch) and (n, 4) the speed (m/s) at which
    each tip's material point at its contact slides over the pipe's, tangentially (from
    the two bodies' frame velocities; zero where a tip does not touch)."""
    n = len(truth)
    contact = truth[:, : 4 * 13].reshape(n, 4, 13)
    frames = truth[:, 4 * 13 :].reshape(n, len(TRUTH_BODIES), 9)
    found = contact[:, :, 0] > 0
    force, pos, normal, tangent = (contact[:, :, i : i + 3] for i in (1, 4, 7, 10))
    # The sensor's frame: normal from the tip (geom1) into the pipe, first tangent, and
    # their cross product; its force is the tip's push on the pipe in that frame.
    forces = contact_force_in_world(force, normal, tangent)
    origin, linear, angular = frames[..., 0:3], frames[..., 3:6], frames[..., 6:9]
    tips, pipe = slice(0, 4), slice(4, 5)
    # A body's material point at p moves at v + w x (p - origin).
    rel = (linear[:, tips] + cross(angular[:, tips], pos - origin[:, tips])) - (
        linear[:, pipe] + cross(angular[:, pipe], pos - origin[:, pipe])
    )
    tangential = rel - np.einsum("nki,nki->nk", rel, normal)[..., None] * normal
    slip = np.sqrt(np.einsum("nki,nki->nk", tangential, tangential))
    forces[~found] = 0.0
    points = np.where(found[..., None], pos, np.nan)
    slip[~found] = 0.0
    return forces, points, slip
