"""The scoop plant against MuJoCo's own geometry and dynamics: the digits' kinematics
against the controller's five-bar model (site positions and mj_jacSite), the 33 g digits,
the settled pose, and the thin card's contacts (no sinking, no tunnelling), measured with
mj_geomDistance."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from regrasp import _native
from regrasp.plants.scoop_gripper import DIGITS, CardPose, ScoopGripperModel, ScoopGripperPlant

MODEL = ScoopGripperModel()
THICKNESS = MODEL.card_thickness
RNG = np.random.default_rng(20240604)


def digit(name: str) -> _native.FiveBarDigit:
    x = -MODEL.base_separation / 2 if name == "thumb" else MODEL.base_separation / 2
    return _native.FiveBarDigit((x, 0.0), MODEL.link, MODEL.tip_length)


def random_motor_angles(n: int) -> np.ndarray:
    out: list[np.ndarray] = []
    while len(out) < n:
        q = RNG.uniform(0.5, 2.6, 4)
        if all(0.4 < abs(q[2 * k + 1] - q[2 * k]) < 2.7 for k in (0, 1)):
            out.append(q)
    return np.array(out)


def test_a_digit_weighs_33_grams() -> None:
    plant = ScoopGripperPlant()
    m = plant.model
    for name in DIGITS:
        bodies = [f"{name}_{b}" for b in ("prox0", "dist0", "tip", "prox1", "dist1")]
        assert sum(m.body(b).mass[0] for b in bodies) == pytest.approx(0.033, abs=1e-12)


@pytest.mark.parametrize("q", random_motor_angles(25))
def test_plant_kinematics_are_the_controllers_five_bar(q: np.ndarray) -> None:
    plant = ScoopGripperPlant()
    plant.set_motor_angles(q)
    plant.set_carriage(0.2, 0.0)
    plant.forward()
    for k, name in enumerate(DIGITS):
        t0, t1 = q[2 * k], q[2 * k + 1]
        # The loop closes exactly: both distal links end at the distal joint.
        p0 = plant.data.site(f"{name}_p0").xpos
        p1 = plant.data.site(f"{name}_p1").xpos
        np.testing.assert_allclose(p0, p1, atol=1e-12)
        tip = plant.tip_position(name)
        np.testing.assert_allclose([tip[0], tip[2] - 0.2], digit(name).tip(t0, t1), atol=1e-12)
        np.testing.assert_allclose([p0[0], p0[2] - 0.2], digit(name).distal_joint(t0, t1), atol=1e-12)


@pytest.mark.parametrize("q", random_motor_angles(10))
def test_tip_jacobian_matches_mujocos(q: np.ndarray) -> None:
    plant = ScoopGripperPlant()
    plant.set_motor_angles(q)
    plant.forward()
    m, d = plant.model, plant.data
    for k, name in enumerate(DIGITS):
        jac = np.zeros((3, m.nv))
        mujoco.mj_jacSite(m, d, jac, None, m.site(f"{name}_tip").id)
        dof = {j: m.jnt_dofadr[m.joint(f"{name}_{j}").id] for j in ("m0", "k0", "m1", "k1")}
        # Hinges move with the motors as m0 = t0, k0 = t1 - t0, m1 = t1, k1 = t0 - t1.
        a = np.zeros((m.nv, 2))
        a[dof["m0"], 0], a[dof["k0"], 0], a[dof["k1"], 0] = 1, -1, 1
        a[dof["m1"], 1], a[dof["k0"], 1], a[dof["k1"], 1] = 1, 1, -1
        expected = (jac @ a)[[0, 2]]
        np.testing.assert_allclose(digit(name).tip_jacobian(q[2 * k], q[2 * k + 1]), expected, atol=1e-12)


def test_settled_pose_is_static_under_its_gains() -> None:
    plant = ScoopGripperPlant()
    plan = _native.ScoopPlan()
    setpoint = plan.approach()
    stiffness = 0.15 / (2 * math.pi) * 20.0 * np.ones(4)
    q0 = plant.equilibrium_motor_angles(setpoint, stiffness)
    assert 1e-4 < np.max(np.abs(q0 - setpoint)) < 0.05  # it sags, a little
    plant.set_carriage(0.3, 0.0)
    plant.forward()
    for _ in range(50):
        q = plant.motor_angles()
        plant.step(stiffness * (setpoint - q) - 0.02 * plant.motor_velocities(), 0.3, 0.0, 10)
    assert np.max(np.abs(plant.motor_angles() - q0)) < 1e-5


def _distance(plant: ScoopGripperPlant, a: str, b: str) -> float:
    m = plant.model
    return float(mujoco.mj_geomDistance(m, plant.data, m.geom(a).id, m.geom(b).id, 0.01, None))


def _clear_gripper(plant: ScoopGripperPlant) -> None:
    plant.set_motor_angles(_native.ScoopPlan().approach())
    plant.set_carriage(0.5, 0.0)


def test_a_dropped_card_rests_on_the_table_without_sinking() -> None:
    plant = ScoopGripperPlant()
    _clear_gripper(plant)
    plant.place_card(CardPose(x=0.03))
    plant.data.qpos[plant.model.jnt_qposadr[plant.model.joint("card").id] + 2] += 0.003  # 3 mm up
    plant.forward()
    worst = 0.0
    for _ in range(300):  # 0.3 s
        plant.step(np.zeros(4), 0.5, 0.0, 10)
        worst = max(worst, -_distance(plant, "card", "table"), plant.card_penetration())
    assert worst < 0.1 * THICKNESS, f"sank {worst * 1e3:.4f} mm"
    assert abs(plant.card_position()[2] - THICKNESS / 2) < 0.05 * THICKNESS
    assert np.linalg.norm(plant.card_velocity()[0]) < 1e-3


@pytest.mark.parametrize("beta_deg", [15.0, 25.0])
def test_card_lies_flat_on_the_tilted_table(beta_deg: float) -> None:
    plant = ScoopGripperPlant(MODEL.with_(table_tilt=math.radians(beta_deg)))
    _clear_gripper(plant)
    plant.place_card(CardPose(x=0.03, y=0.004, yaw=0.05))
    plant.forward()
    assert plant.card_tilt() < 1e-12
    assert abs(plant.height_above_table(plant.card_corners()).min()) < 1e-12
    assert abs(_distance(plant, "card", "table")) < 1e-9


@pytest.mark.parametrize("speed", [0.5, 2.0, 4.0])
def test_a_fingertip_slammed_onto_the_card_neither_tunnels_nor_sinks(speed: float) -> None:
    """The finger, held stiffly, is driven down onto the card at `speed` (the arm's speed
    and above, up to twice the thumb's fastest strike) and then keeps pressing with the
    slide's servo behind it. Penetrations from mj_geomDistance at every physics step."""
    plant = ScoopGripperPlant()
    plan = _native.ScoopPlan()
    q = plan.approach()
    plant.set_motor_angles(q)
    tip = plan.finger_touchdown()  # gripper frame, relative to the motor axes
    plant.place_card(CardPose(x=float(tip[0]) - 0.01))
    z0 = 0.004 + THICKNESS - float(tip[1])  # finger tip 4 mm above the card's top
    plant.set_carriage(z0, -speed)
    plant.forward()
    stiff = 4.0 * np.ones(4)
    peak, sustained, into_table, pressed = 0.0, 0.0, 0.0, 0.0
    steps = 400  # 40 ms: contact, then a press of several newtons
    for n in range(steps):
        z_ref = max(z0 - speed * (n + 1) * 1e-4, z0 - 0.012)
        plant.step(stiff * (q - plant.motor_angles()) - 0.05 * plant.motor_velocities(), z_ref, 0.0, 1)
        depth = max(-_distance(plant, "finger_tip", "card"), -_distance(plant, "finger_face", "card"))
        peak = max(peak, depth)
        into_table = max(into_table, -_distance(plant, "card", "table"))
        if n > steps // 2:
            sustained = max(sustained, depth)
            pressed = max(pressed, plant.contact_force("card", "finger_tip"))
        # Never through: the fingertip never reaches the table under the card.
        assert _distance(plant, "finger_tip", "table") > 0.0
    assert pressed > 5.0, f"pressed with {pressed:.2f} N only"
    assert sustained < 0.05 * THICKNESS, f"fingertip {sustained * 1e3:.4f} mm into the card while pressing"
    assert into_table < 0.05 * THICKNESS, f"card {into_table * 1e3:.4f} mm into the table"
    if speed <= 2.0:
        assert peak < 0.25 * THICKNESS, f"fingertip {peak * 1e3:.4f} mm into the card at impact"


def test_contact_settings_are_the_stated_ones() -> None:
    plant = ScoopGripperPlant()
    m = plant.model
    assert m.opt.timestep == 1e-4
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.opt.impratio == 10
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.enableflags & mujoco.mjtEnableBit.mjENBL_SPECULATIVE
    for i in range(m.npair):
        assert m.pair_dim[i] == 3
        np.testing.assert_allclose(m.pair_solref[i], [0.0005, 1.0])
        np.testing.assert_allclose(m.pair_solimp[i][:3], [0.99, 0.9999, 0.0001])
        assert m.pair_margin[i] == 0 and m.pair_gap[i] == 0
    # Only the explicit pairs collide.
    assert all(m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0 for g in range(m.ngeom))


def test_contacts_by_force_agree_with_mj_contact_force() -> None:
    """The plant's fast contact query (normal forces read from the constraint rows)
    against MuJoCo's mj_contactForce, step by step through a strike and pinch."""
    from regrasp.experiments.scoop import ScoopTrial, run_trial

    seen: list[tuple[set[frozenset[str]], set[frozenset[str]]]] = []
    original = ScoopGripperPlant.step

    def step(self: ScoopGripperPlant, *args: object) -> None:
        original(self, *args)  # type: ignore[arg-type]
        names = {
            self.model.geom(g).id: g.split("_")[0]
            for g in ("card", "table", "thumb_tip", "thumb_face", "finger_tip", "finger_face")
        }
        expected: set[frozenset[str]] = set()
        f = np.zeros(6)
        for i, c in enumerate(self.data.contact[: self.data.ncon]):
            mujoco.mj_contactForce(self.model, self.data, i, f)
            a, b = int(c.geom[0]), int(c.geom[1])
            if f[0] > 1e-6 and a in names and b in names:
                expected.add(frozenset((names[a], names[b])))
        seen.append((self.contacts(), expected))

    ScoopGripperPlant.step = step  # type: ignore[method-assign, assignment]
    try:
        run_trial(ScoopTrial(alpha_deg=40.0), 0)
    finally:
        ScoopGripperPlant.step = original  # type: ignore[method-assign]
    assert len(seen) > 300
    assert all(fast == slow for fast, slow in seen)
    assert any(frozenset({"card", "thumb"}) in fast and frozenset({"card", "finger"}) in fast for fast, _ in seen)
