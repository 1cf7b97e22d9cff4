"""The in-hand regrasping plant ("Dynamic In-Hand Regrasping Using a High-Speed Robot
Hand and High-Speed Vision") against the rolling-contact kinematics it should obey."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from regrasp.experiments.inhand import InHandConfig, run_trial
from regrasp.experiments.inhand.config import IDEAL_LOOP, PAPER_OBJECTS, PAPER_SETTINGS, ObjectSection, SettingSection
from regrasp.kinematics import PlanarFinger
from regrasp.plants.two_finger_hand import (
    CONTACT_WIDTH,
    FINGER_CONTACT_SLOTS,
    SIDES,
    TwoFingerHandPlant,
    finger_forces_of,
)

ROTATING = 1


@pytest.mark.parametrize("obj", PAPER_OBJECTS, ids=lambda o: o.name)
@pytest.mark.parametrize("setting", PAPER_SETTINGS, ids=lambda s: s.name)
def test_eq13_turns_the_cube_in_place(obj: ObjectSection, setting: SettingSection) -> None:
    """While rotating, the cube turns at about the commanded omega and its CoG stays put:
    eq. 13 (no translation) holds in the physics, not only on paper."""
    e = InHandConfig(**IDEAL_LOOP)  # type: ignore[arg-type]  # the kinematics, not the sensing
    s = run_trial(e.trial(obj, setting), 3).series
    rot = s["phase"] == ROTATING
    assert rot.sum() >= 10
    drift = np.hypot(s["x"][rot] - s["x"][rot][0], s["y"][rot] - s["y"][rot][0])
    assert drift.max() < 2.5e-3
    omega_end = s["omega"][rot][-1]
    assert 0.75 * e.controller.omega < omega_end < 1.15 * e.controller.omega


@pytest.mark.parametrize("obj", PAPER_OBJECTS[:2], ids=lambda o: o.name)
@pytest.mark.parametrize("setting", (PAPER_SETTINGS[0], PAPER_SETTINGS[3]), ids=lambda s: s.name)
def test_fingertips_roll_on_the_cube(obj: ObjectSection, setting: SettingSection) -> None:
    """Rolling without slip: the contact point moves along the cube's face by -r times the
    change of theta_F (equal arc lengths on tip and face), measured from MuJoCo's own
    contact points. (The heavy cube C slips partly under this grip while it spins up: its
    inertia asks more tangential force than friction gives at a 4 mm preload.)"""
    e = InHandConfig(**IDEAL_LOOP)  # type: ignore[arg-type]  # the kinematics, not the sensing
    trial = e.trial(obj, setting)
    fingers = {side: PlanarFinger.paper(side) for side in ("left", "right")}
    samples: dict[str, list[tuple[int, float, float]]] = {"left": [], "right": []}

    def record(plant: TwoFingerHandPlant, t_ns: int) -> None:
        x, y, _z, yaw = plant.cube_pose()
        q = plant.joint_positions()
        points = plant.tip_contact_points()
        for side, qf in (("left", q[0:2]), ("right", q[2:4])):
            p = points[side]
            if p is None:
                continue
            # The touched face's tangent is its outward normal turned +90 deg.
            sign = 1.0 if side == "left" else -1.0
            normal = sign * np.array([-np.sin(yaw), np.cos(yaw)])
            tangent = np.array([-normal[1], normal[0]])
            along = float(np.dot(p - np.array([x, y]), tangent))
            samples[side].append((t_ns, fingers[side].theta_f(qf[0], qf[1], yaw), along))

    # Grasping (20 ms), then rotating until about the release.
    run_trial(trial.model_copy(update={"duration": 0.015}), 5, on_tick=record)
    r = fingers["left"].tip_radius
    for side, rows in samples.items():
        a = np.array([row for row in rows if row[0] >= 20_000_000])
        assert len(a) >= 12, f"{side} finger lost the cube while rotating"
        d_theta_f = a[-1, 1] - a[0, 1]
        d_along = a[-1, 2] - a[0, 2]
        assert abs(d_theta_f) > np.radians(10), side
        assert d_along == pytest.approx(-r * d_theta_f, rel=0.2), side


def test_the_realistic_loops_preload_grips_about_as_hard_as_the_ideal_loops() -> None:
    """The grip is the servo's stiffness times the preload: with the realistic loop's soft
    servo (kp 3) the ideal loop's 4 mm preload presses the tips under half as hard as the
    ideal loop's (kp 8), which lets the heavy cube slip as it spins up; the refitted 8 mm
    brings the grip back near the ideal loop's. Forces from MuJoCo's contacts, over the
    last 5 ms of grasping, cube C in E4."""

    def grip(e: InHandConfig) -> float:
        s = run_trial(e.trial(PAPER_OBJECTS[2], PAPER_SETTINGS[3]), 3).series
        window = (s["t"] >= -0.005) & (s["t"] < 0.0)
        return float(np.minimum(s["force_left"][window], s["force_right"][window]).mean())

    ideal = grip(InHandConfig(**IDEAL_LOOP))  # type: ignore[arg-type]
    assert grip(InHandConfig()) > 0.85 * ideal
    assert grip(InHandConfig(controller={"squeeze": 0.004})) < 0.5 * ideal  # type: ignore[arg-type]


def test_the_contact_sensors_give_the_scans_finger_forces_bit_for_bit() -> None:
    """The fingers' contact sensors (what a native tick records) against two scans of
    MuJoCo's contacts at every tick of a regrasp: the plant's own
    (``finger_forces_pair``) and ``mj_contactForce`` of each cube-finger contact, summed
    in contact order: the same floats."""
    e = InHandConfig(**IDEAL_LOOP)  # type: ignore[arg-type]
    trial = e.trial(PAPER_OBJECTS[0], PAPER_SETTINGS[0])
    seen: list[tuple[tuple[float, float], tuple[float, float], tuple[float, float]]] = []

    def record(plant: TwoFingerHandPlant, _t_ns: int) -> None:
        m, d = plant.model, plant.data
        cube = m.geom("cube").id
        wrench, totals = np.zeros(6), [0.0, 0.0]
        for i in range(d.ncon):
            pair = {int(d.contact[i].geom1), int(d.contact[i].geom2)}
            if cube not in pair:
                continue
            other = m.geom((pair - {cube}).pop()).name
            for side, name in enumerate(SIDES):
                if other.startswith(name):
                    mujoco.mj_contactForce(m, d, i, wrench)
                    totals[side] += float(wrench[0])
        left, right = finger_forces_of(d.sensordata[None].copy())
        seen.append(((float(left[0]), float(right[0])), plant.finger_forces_pair(), (totals[0], totals[1])))

    run_trial(trial, 3, on_tick=record)
    assert len(seen) > 100
    touching = [s for s in seen if min(s[1]) > 0]
    assert len(touching) > 50, "the fingers press on the cube for most of the trial"
    for sensors, scan, oracle in seen:
        assert sensors == scan == oracle


def test_a_finger_with_more_contacts_than_its_sensor_keeps_is_refused() -> None:
    contacts = np.zeros((1, CONTACT_WIDTH))
    contacts[0, 0] = FINGER_CONTACT_SLOTS + 1
    with pytest.raises(ValueError, match="FINGER_CONTACT_SLOTS"):
        finger_forces_of(contacts)
