"""The plant of the scooping paper ("High-Speed Scooping through Dynamic Manipulation:
Model and Practice", Cha, Lee, Seo): a direct-drive two-digit gripper on a vertical
slide, and a thin card on a hard table that can be tilted by beta.

Gripper. Each digit is a coaxial five-bar linkage: two motors on one axis drive two
proximal links, two distal links close the loop at the distal joint (an MuJoCo
``connect`` equality), all four links of length ``link``; the fingertip is rigid on
distal link 0 and extends it by ``tip_length``. This is the kinematics of
:class:`regrasp._native.FiveBarDigit`, which the controller uses. A digit weighs 33 g,
the paper's figure. The fingertip is either fixed or a swivel: a hinge about the tip's
lengthwise axis with a torsional spring (section IV-A). The thumb's tip is a chisel (a
convex wedge whose sharp edge is the lowest point), the finger's a flat plate. The two
digits hang from a carriage on a vertical slide driven by a stiff position servo with
velocity feedforward: the "motion-controlled arm".

Frames. World z is up; the gripper works in the world xz-plane, the thumb on the -x side
striking toward +x. Joint angles follow :class:`FiveBarDigit`: a link at angle theta points
along (cos theta, -sin theta) in (x, z), the sense of MuJoCo hinges about +y.

Contact settings (stated here once, each with its reason):

* ``timestep`` 0.1 ms: the fastest tip moves at about 2 m/s, 0.2 mm per step, a quarter of
  the card's thickness; and the stiff contacts below want at least ten steps per time
  constant.
* ``integrator="implicitfast"``: the drives' damping and the slide servo's damping are
  integrated implicitly, so the stiff slide servo stays stable.
* ``cone="elliptic"`` with ``impratio=10``: the friction cone is modelled exactly and its
  constraints are ten times stiffer than the normal ones, so that a pinched card does
  not creep out of the pinch (MuJoCo's advice for grasping with elliptic cones).
* ``speculative`` contacts enabled: a geom that would pass through the 0.76 mm card within
  a step is stopped at its surface (MuJoCo 4's conservative advancement).
* Every contact pair is explicit (``<pair>``), ``condim=3`` (sliding friction), margin and
  gap 0 (a margin would float the card on its own contact layer).
* All pairs: ``solref=(0.0005, 1)`` (critically damped, 0.5 ms: five steps, MuJoCo's
  floor is two) and ``solimp=(0.99, 0.9999, 0.0001)``: near-rigid, impedance at its
  maximum within 0.1 mm. ``tests/strategies/scoop/test_scoop_plant.py`` slams a stiffly held fingertip onto
  the card at 0.5 and 2 m/s (the arm's and the thumb's speeds) and presses it with about
  8 N: the tip never reaches the card's far side, the transient penetration stays below
  25 % of the card's thickness and the sustained one below 5 %; a dropped card rests
  with less than 10 %.

The plant exposes ground truth (:meth:`motor_angles`, :meth:`card_pose`, contacts, ...) for
sensors and the judge; the controller never sees it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp.plants import physics
from regrasp.plants.sensor_rows import Gathers

__all__ = ["CardPose", "Friction", "ScoopGripperModel", "ScoopGripperPlant", "DIGITS", "MOTORS"]

Array = npt.NDArray[np.float64]

DIGITS = ("thumb", "finger")
#: Motor order everywhere: thumb motors 0 and 1, then finger motors 0 and 1.
MOTORS = ("thumb_m0", "thumb_m1", "finger_m0", "finger_m1")

_CONTACT_SOLREF = "0.0005 1"
_CONTACT_SOLIMP = "0.99 0.9999 0.0001"


@dataclass(frozen=True)
class Friction:
    """Sliding friction coefficients of the contact pairs (the experiment draws them per
    trial; these are the middles of its ranges)."""

    card_table: float = 0.4
    card_tip: float = 0.35
    tip_table: float = 0.3
    tip_tip: float = 0.5


@dataclass(frozen=True)
class ScoopGripperModel:
    """Physical parameters of the plant (SI units, radians). The digit geometry must be
    the one the controller's :class:`FiveBarDigit` is given."""

    link: float = 0.075
    tip_length: float = 0.015
    #: Distance between the thumb's and the finger's motor axes along x.
    base_separation: float = 0.03
    tip_width: float = 0.016
    tip_thickness: float = 0.002
    #: Angle between the thumb chisel's two faces at its edge.
    tip_wedge: float = math.radians(20.0)
    #: Masses of proximal links 0 and 1, distal links 0 and 1 and the fingertip: 33 g.
    link_masses: tuple[float, float, float, float, float] = (0.007, 0.007, 0.006, 0.005, 0.008)
    #: Rotor inertia of each direct-drive motor (kg m^2) and its viscous friction.
    motor_armature: float = 4e-5
    motor_damping: float = 1e-4
    swivel: bool = True
    swivel_stiffness: float = 0.02
    swivel_damping: float = 2e-4
    swivel_range: float = 0.8
    carriage_mass: float = 0.8
    slide_stiffness: float = 2e4
    slide_damping: float = 300.0
    card_width: float = 0.057
    card_length: float = 0.086
    card_thickness: float = 0.00076
    card_mass: float = 0.019
    #: Tilt of the table about the world x axis (beta of Table II).
    table_tilt: float = 0.0
    friction: Friction = field(default_factory=Friction)
    timestep: float = 1e-4

    @property
    def digit_mass(self) -> float:
        return float(sum(self.link_masses))

    def with_(self, **changes: object) -> ScoopGripperModel:
        return replace(self, **changes)  # type: ignore[arg-type]


@dataclass(frozen=True)
class CardPose:
    """The card on the table: its centre's position along the table's x and y axes (the
    table's frame is the world's rotated by the tilt about x) and its yaw about the
    table's normal."""

    x: float
    y: float = 0.0
    yaw: float = 0.0


def _wedge_vertices(m: ScoopGripperModel) -> str:
    # Cross-section in the tip body's (x, z): the top face z = 0 runs to the edge at
    # x = tip_length; the bottom face leaves the edge at the wedge angle.
    back = m.tip_thickness / math.tan(m.tip_wedge)
    section = [(0.0, 0.0), (m.tip_length, 0.0), (m.tip_length - back, -m.tip_thickness), (0.0, -m.tip_thickness)]
    pts = [(x, y, z) for y in (-m.tip_width / 2, m.tip_width / 2) for (x, z) in section]
    return " ".join(f"{x:.9g} {y:.9g} {z:.9g}" for x, y, z in pts)


def _digit_xml(m: ScoopGripperModel, name: str, base_x: float) -> str:
    p0, p1, d0, d1, tip = m.link_masses
    l = m.link  # noqa: E741 - the link length, as the MJCF below spells it
    # Distal link 0 carries the fingertip: a plate of the tip's section that continues the
    # tip's face (the thumb's chisel has its face at the tip body's z = 0, the finger's
    # plate is centred), so that an object riding up the tip meets the link, not a void.
    face_z = -m.tip_thickness / 2 if name == "thumb" else 0.0
    if name == "thumb":
        tip_geom = f'<geom name="thumb_tip" type="mesh" mesh="chisel" class="tip" mass="{tip}"/>'
    else:
        tip_geom = (
            f'<geom name="finger_tip" type="box" size="{m.tip_length / 2} {m.tip_width / 2} {m.tip_thickness / 2}" '
            f'pos="{m.tip_length / 2} 0 0" class="tip" mass="{tip}"/>'
        )
    swivel = (
        f'<joint name="{name}_swivel" axis="1 0 0" range="{-m.swivel_range} {m.swivel_range}" '
        f'stiffness="{m.swivel_stiffness}" damping="{m.swivel_damping}" armature="1e-7"/>'
        if m.swivel
        else ""
    )
    motor = f'armature="{m.motor_armature}" damping="{m.motor_damping}"'
    return f"""
      <body name="{name}_prox0" pos="{base_x} 0 0">
        <joint name="{name}_m0" axis="0 1 0" {motor}/>
        <geom class="link" fromto="0 0 0 {l} 0 0" mass="{p0}"/>
        <body name="{name}_dist0" pos="{l} 0 0">
          <joint name="{name}_k0" axis="0 1 0"/>
          <geom name="{name}_face" type="box" size="{l / 2} {m.tip_width / 2} {m.tip_thickness / 2}"
                pos="{l / 2} 0 {face_z}" class="tip" mass="{d0}"/>
          <site name="{name}_p0" pos="{l} 0 0"/>
          <body name="{name}_tip" pos="{l} 0 0">
            {swivel}
            {tip_geom}
            <site name="{name}_tip" pos="{m.tip_length} 0 0"/>
          </body>
        </body>
      </body>
      <body name="{name}_prox1" pos="{base_x} 0 0">
        <joint name="{name}_m1" axis="0 1 0" {motor}/>
        <geom class="link" fromto="0 0 0 {l} 0 0" mass="{p1}"/>
        <body name="{name}_dist1" pos="{l} 0 0">
          <joint name="{name}_k1" axis="0 1 0"/>
          <geom class="link" fromto="0 0 0 {l} 0 0" mass="{d1}"/>
          <site name="{name}_p1" pos="{l} 0 0"/>
        </body>
      </body>"""


def mjcf(m: ScoopGripperModel) -> str:
    """The MJCF of the plant."""
    f = m.friction
    pair = f'condim="3" margin="0" gap="0" solref="{_CONTACT_SOLREF}" solimp="{_CONTACT_SOLIMP}"'
    w, ln, t = m.card_width / 2, m.card_length / 2, m.card_thickness / 2
    return f"""<mujoco model="scoop_gripper">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{m.timestep}" integrator="implicitfast" cone="elliptic" impratio="10">
    <flag speculative="enable"/>
  </option>
  <asset>
    <mesh name="chisel" vertex="{_wedge_vertices(m)}"/>
  </asset>
  <default>
    <geom contype="0" conaffinity="0"/>
    <default class="link"><geom type="capsule" size="0.003" group="1" rgba=".6 .6 .6 1"/></default>
    <default class="tip"><geom rgba=".85 .3 .25 1"/></default>
  </default>
  <worldbody>
    <light pos="0 -0.3 0.5" dir="0 0.5 -1"/>
    <body name="table" euler="{m.table_tilt} 0 0">
      <geom name="table" type="plane" size="0.3 0.3 0.01" rgba=".9 .9 .85 1"/>
    </body>
    <body name="card">
      <freejoint name="card"/>
      <geom name="card" type="box" size="{w} {ln} {t}" mass="{m.card_mass}" rgba=".2 .4 .9 1"/>
    </body>
    <body name="carriage" pos="0 0 0">
      <joint name="slide" type="slide" axis="0 0 1"/>
      <geom type="box" size="0.04 0.02 0.01" pos="0 0 0.012" mass="{m.carriage_mass}" rgba=".3 .3 .3 1"/>
      {_digit_xml(m, "thumb", -m.base_separation / 2)}
      {_digit_xml(m, "finger", m.base_separation / 2)}
    </body>
  </worldbody>
  <contact>
    <pair name="card_table" geom1="card" geom2="table" friction="{f.card_table} {f.card_table} 0.005 0.0001 0.0001" {pair}/>
    <pair name="card_thumb" geom1="card" geom2="thumb_tip" friction="{f.card_tip} {f.card_tip} 0.005 0.0001 0.0001" {pair}/>
    <pair name="card_finger" geom1="card" geom2="finger_tip" friction="{f.card_tip} {f.card_tip} 0.005 0.0001 0.0001" {pair}/>
    <pair name="card_thumb_face" geom1="card" geom2="thumb_face" friction="{f.card_tip} {f.card_tip} 0.005 0.0001 0.0001" {pair}/>
    <pair name="card_finger_face" geom1="card" geom2="finger_face" friction="{f.card_tip} {f.card_tip} 0.005 0.0001 0.0001" {pair}/>
    <pair name="thumb_table" geom1="thumb_tip" geom2="table" friction="{f.tip_table} {f.tip_table} 0.005 0.0001 0.0001" {pair}/>
    <pair name="finger_table" geom1="finger_tip" geom2="table" friction="{f.tip_table} {f.tip_table} 0.005 0.0001 0.0001" {pair}/>
    <pair name="thumb_finger" geom1="thumb_tip" geom2="finger_tip" friction="{f.tip_tip} {f.tip_tip} 0.005 0.0001 0.0001" {pair}/>
  </contact>
  <equality>
    <connect name="thumb_loop" site1="thumb_p1" site2="thumb_p0" solref="0.001 1" solimp="0.99 0.999 0.001"/>
    <connect name="finger_loop" site1="finger_p1" site2="finger_p0" solref="0.001 1" solimp="0.99 0.999 0.001"/>
  </equality>
  <actuator>
    <motor name="thumb_m0" joint="thumb_m0"/>
    <motor name="thumb_m1" joint="thumb_m1"/>
    <motor name="finger_m0" joint="finger_m0"/>
    <motor name="finger_m1" joint="finger_m1"/>
    <general name="slide" joint="slide" biastype="affine" gainprm="{m.slide_stiffness}"
             biasprm="0 {-m.slide_stiffness} {-m.slide_damping}"/>
  </actuator>
</mujoco>
"""


class ScoopGripperPlant:
    """The MuJoCo model and data of the scoop plant, with ground-truth accessors."""

    def __init__(self, model: ScoopGripperModel | None = None) -> None:
        self.params = model or ScoopGripperModel()
        self.xml = mjcf(self.params)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._motor_qpos = np.array([m.jnt_qposadr[m.joint(n).id] for n in MOTORS])
        self._motor_dof = np.array([m.jnt_dofadr[m.joint(n).id] for n in MOTORS])
        self._knee_qpos = np.array([m.jnt_qposadr[m.joint(f"{d}_k{i}").id] for d in DIGITS for i in (0, 1)])
        self._slide_qpos = m.jnt_qposadr[m.joint("slide").id]
        self._slide_dof = m.jnt_dofadr[m.joint("slide").id]
        self._card_qpos = m.jnt_qposadr[m.joint("card").id]
        self._card_body = m.body("card").id
        self._carriage_body = m.body("carriage").id
        self._geom = {
            name: m.geom(name).id for name in ("card", "table", "thumb_tip", "finger_tip", "thumb_face", "finger_face")
        }
        self._body_of_geom = {gid: name.split("_")[0] for name, gid in self._geom.items()}
        # The body pair of every pair of named geoms, built once for the contact scans.
        self._pair_of_geoms = {
            (a, b): frozenset((na, nb)) for a, na in self._body_of_geom.items() for b, nb in self._body_of_geom.items()
        }
        self._site = {name: m.site(f"{name}_tip").id for name in DIGITS}
        self._pair = {m.pair(i).name: i for i in range(m.npair)}
        self._slide_ctrl = m.actuator("slide").id
        # The slide's servo carries the carriage and the digits: weight feedforward.
        self._carried_weight = float(m.body_subtreemass[self._carriage_body] * -m.opt.gravity[2])
        self._table_rot = _rot_x(self.params.table_tilt)
        p = self.params
        half = np.array([p.card_width, p.card_length, p.card_thickness]) / 2
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        self._corner_offsets = signs * half  # the card's corners in its own frame

    # --- state -----------------------------------------------------------------
    def set_motor_angles(self, q: Array) -> None:
        """Put the digits at motor angles `q` (4,) with the five-bar loops closed (the
        rhombus: knee 0 turns by theta1 - theta0, knee 1 by theta0 - theta1) and the
        swivels at rest."""
        q = np.asarray(q, dtype=float)
        d = self.data
        d.qpos[self._motor_qpos] = q
        for k, (t0, t1) in enumerate(((q[0], q[1]), (q[2], q[3]))):
            d.qpos[self._knee_qpos[2 * k]] = t1 - t0
            d.qpos[self._knee_qpos[2 * k + 1]] = t0 - t1
        if self.params.swivel:
            for name in DIGITS:
                d.qpos[self.model.jnt_qposadr[self.model.joint(f"{name}_swivel").id]] = 0.0

    def set_carriage(self, z: float, vz: float) -> None:
        """Carriage (the motor axes) at height `z` (m) moving at `vz` (m/s)."""
        self.data.qpos[self._slide_qpos] = z
        self.data.qvel[self._slide_dof] = vz

    def place_card(self, pose: CardPose) -> None:
        """Card lying flat on the (tilted) table at `pose`, at rest."""
        p = self.params
        local = np.array([pose.x, pose.y, p.card_thickness / 2])
        pos = self._table_rot @ local
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, (self._table_rot @ _rot_z(pose.yaw)).ravel())
        a = self._card_qpos
        self.data.qpos[a : a + 3] = pos
        self.data.qpos[a + 3 : a + 7] = quat
        self.data.qvel[self.model.jnt_dofadr[self.model.joint("card").id] :][:6] = 0.0

    def set_friction(self, friction: Friction) -> None:
        for name, mu in (
            ("card_table", friction.card_table),
            ("card_thumb", friction.card_tip),
            ("card_finger", friction.card_tip),
            ("card_thumb_face", friction.card_tip),
            ("card_finger_face", friction.card_tip),
            ("thumb_table", friction.tip_table),
            ("finger_table", friction.tip_table),
            ("thumb_finger", friction.tip_tip),
        ):
            self.model.pair_friction[self._pair[name], :2] = mu

    def forward(self) -> None:
        mujoco.mj_forward(self.model, self.data)

    def equilibrium_motor_angles(self, setpoint: Array, stiffness: Array, iterations: int = 30) -> Array:
        """Motor angles at which the digits, held at `setpoint` (4,) by joint springs of
        `stiffness` (4,) N m/rad, balance gravity with the carriage at rest: the state
        of a gripper that has held its pose long enough to settle. Fixed-point
        iteration on q = setpoint - tau_gravity(q) / K, with the gravity torque at the
        motors from MuJoCo's bias forces through the rhombus's constraint Jacobian."""
        setpoint = np.asarray(setpoint, dtype=float)
        stiffness = np.asarray(stiffness, dtype=float)
        saved_qvel = self.data.qvel.copy()
        q = setpoint.copy()
        for _ in range(iterations):
            self.set_motor_angles(q)
            self.data.qvel[:] = 0.0
            mujoco.mj_forward(self.model, self.data)
            bias = self.data.qfrc_bias - self.data.qfrc_passive
            tau = np.empty(4)
            for k in range(2):
                m0, m1 = self._motor_dof[2 * k], self._motor_dof[2 * k + 1]
                k0 = self.model.jnt_dofadr[self.model.joint(f"{DIGITS[k]}_k0").id]
                k1 = self.model.jnt_dofadr[self.model.joint(f"{DIGITS[k]}_k1").id]
                # hinge angles = A (theta0, theta1): m0 = t0, k0 = t1 - t0, m1 = t1, k1 = t0 - t1
                tau[2 * k] = bias[m0] - bias[k0] + bias[k1]
                tau[2 * k + 1] = bias[m1] + bias[k0] - bias[k1]
            q_next = setpoint - tau / stiffness
            if np.max(np.abs(q_next - q)) < 1e-12:
                q = q_next
                break
            q = q_next
        self.set_motor_angles(q)
        self.data.qvel[:] = saved_qvel
        return q

    # --- stepping ----------------------------------------------------------------
    def step(self, torques: Array, arm_position: float, arm_velocity: float, nstep: int) -> None:
        """Apply motor `torques` (4,) and the slide reference for `nstep` physics steps."""
        d = self.data
        d.ctrl[:4] = torques
        # Servo with velocity and weight feedforward:
        # force = kp (z_ref - z) + kv (v_ref - v) + m g.
        p = self.params
        d.ctrl[self._slide_ctrl] = (
            arm_position + (p.slide_damping * arm_velocity + self._carried_weight) / p.slide_stiffness
        )
        physics.step(self.model, d, nstep)

    def kernel_wiring(self) -> tuple[list[Array], Gathers, Gathers, Gathers]:
        """What a native tick kernel reads and writes here: the views (``ctrl``, ``qpos``,
        ``xpos`` and ``site_xpos``, flat) and, as (view, index) pairs, the encoders' truth
        (the motors' ``qpos``), the command (the motors' ``ctrl``; the slide's servo is set
        by :meth:`step`) and the recorded truth: the card's and the thumb tip's x and z
        (:meth:`card_position`, :meth:`tip_position`)."""
        d = self.data
        views = [d.ctrl, d.qpos, d.xpos.reshape(-1), d.site_xpos.reshape(-1)]
        sensed = [(1, int(i)) for i in self._motor_qpos]
        command = [(0, i) for i in range(4)]
        card, thumb = 3 * int(self._card_body), 3 * int(self._site["thumb"])
        recorded = [(2, card), (2, card + 2), (3, thumb), (3, thumb + 2)]
        return views, sensed, command, recorded

    # --- ground truth --------------------------------------------------------------
    @property
    def time(self) -> float:
        return float(self.data.time)

    def motor_angles(self) -> Array:
        angles: Array = self.data.qpos[self._motor_qpos]  # a gather: already a copy
        return angles

    def motor_velocities(self) -> Array:
        return np.array(self.data.qvel[self._motor_dof], dtype=float)

    def carriage_height(self) -> float:
        return float(self.data.qpos[self._slide_qpos])

    def card_position(self) -> Array:
        position: Array = self.data.xpos[self._card_body].copy()
        return position

    def card_rotation(self) -> Array:
        rotation: Array = self.data.xmat[self._card_body].reshape(3, 3).copy()
        return rotation

    def card_velocity(self) -> tuple[Array, Array]:
        """(linear velocity of the card's centre, angular velocity), world frame."""
        v = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self._card_body, v, 0)
        return v[3:].copy(), v[:3].copy()

    def tip_position(self, digit: str) -> Array:
        position: Array = self.data.site_xpos[self._site[digit]].copy()
        return position

    def tip_velocity(self, digit: str) -> Array:
        v = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_SITE, self._site[digit], v, 0)
        return v[3:].copy()

    def card_corners(self) -> Array:
        """The card's eight corners (8, 3), world frame."""
        return self.card_position() + self._corner_offsets @ self.card_rotation().T

    def height_above_table(self, points: Array) -> Array:
        """Signed distance of world `points` (n, 3) from the table plane."""
        normal = self._table_rot[:, 2]
        return np.asarray(points) @ normal

    def card_penetration(self) -> float:
        """How deep the card's lowest corner is below the table surface (m, >= 0)."""
        return float(max(0.0, -self.height_above_table(self.card_corners()).min()))

    def card_tilt(self) -> float:
        """Angle between the card's normal and the table's (rad)."""
        n_card = self.card_rotation()[:, 2]
        return float(math.acos(min(1.0, abs(float(n_card @ self._table_rot[:, 2])))))

    def contacts(self, min_force: float = 1e-6) -> set[frozenset[str]]:
        """The pairs of bodies ("card", "table", "thumb", "finger") pressing on each other
        now with a normal force above `min_force` (N); a digit's fingertip and the distal
        link that carries it count as the digit. Judged by force, not by the contact's
        distance, which speculative contacts report as a synthetic value. (With elliptic
        cones a contact's first constraint row is its normal force.)"""
        out: set[frozenset[str]] = set()
        d = self.data
        if d.ncon == 0:
            return out
        con = d.contact
        efc_force, pair_of = d.efc_force, self._pair_of_geoms
        for (a, b), row in zip(con.geom.tolist(), con.efc_address.tolist()):
            pair = pair_of.get((a, b))
            if pair is not None and (float(efc_force[row]) if row >= 0 else 0.0) > min_force:
                out.add(pair)
        return out

    def contact_force(self, a: str, b: str) -> float:
        """Total normal force between geoms `a` and `b` (N): card, table, thumb_tip,
        thumb_face, finger_tip, finger_face."""
        ga, gb = self._geom[a], self._geom[b]
        total = 0.0
        f = np.zeros(6)
        for i, c in enumerate(self.data.contact[: self.data.ncon]):
            if {int(c.geom[0]), int(c.geom[1])} == {ga, gb}:
                mujoco.mj_contactForce(self.model, self.data, i, f)
                total += float(f[0])
        return total

    def table_frame(self) -> Array:
        """Rotation (3, 3) of the table's frame in the world."""
        return self._table_rot.copy()


def _rot_x(a: float) -> Array:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_z(a: float) -> Array:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
