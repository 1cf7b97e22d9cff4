"""The four-finger grasping force law against independent checks: the forces it rests
on balance the pipe's weight (sum of forces and of moments), the least force puts the
worst contact on its cone's edge (numpy's angle, not the native one), it scales with the
weight exactly, the paper's pipe keeps the paper's h_g, and the vibration measure sees
an oscillation but not a step."""

from __future__ import annotations

import math

import numpy as np
import pytest

from regrasp.experiments.fourfinger import grasp_force as law
from regrasp.experiments.fourfinger import judge
from regrasp.experiments.fourfinger.transitions import GRASPS
from regrasp.plants.four_finger_hand import HandParameters

PAPER = (0.2182, 0.070, 0.686)
OFF_PAPER = (0.30, 0.060, 0.5)


def _numpy_angles(fingers: tuple[int, int, int], mass: float, diameter: float, h: float) -> list[float]:
    g = law._Grasp.of(fingers, mass, diameter, HandParameters())
    f = (g.per_h * h + g.weight).reshape(3, 3)
    out = []
    for k in range(3):
        along = float(f[k] @ g.normals[k])
        out.append(math.atan2(float(np.linalg.norm(f[k] - along * g.normals[k])), along))
    return out


@pytest.mark.parametrize("fingers", GRASPS)
def test_the_forces_balance_the_weight_and_the_grasping_forces_are_internal(fingers: tuple[int, int, int]) -> None:
    mass, diameter, _ = OFF_PAPER
    g = law._Grasp.of(fingers, mass, diameter, HandParameters())
    hand = HandParameters()
    points = np.array(
        [
            (
                diameter / 2 * math.cos(math.radians(law.AZIMUTH_DEG[f])),
                diameter / 2 * math.sin(math.radians(law.AZIMUTH_DEG[f])),
                hand.contact_heights[f],
            )
            for f in fingers
        ]
    )
    for forces, expected in ((g.weight, [0.0, 0.0, mass * law.GRAVITY]), (g.per_h, [0.0, 0.0, 0.0])):
        f = forces.reshape(3, 3)
        np.testing.assert_allclose(f.sum(axis=0), expected, atol=1e-12)
        np.testing.assert_allclose(np.cross(points, f).sum(axis=0), 0.0, atol=1e-12)


@pytest.mark.parametrize("pipe", [PAPER, OFF_PAPER], ids=["paper", "off-paper"])
@pytest.mark.parametrize("fingers", GRASPS)
def test_the_least_force_puts_the_worst_contact_on_its_cone(
    fingers: tuple[int, int, int], pipe: tuple[float, float, float]
) -> None:
    mass, diameter, mu = pipe
    h = law.least_force(fingers, mass, diameter, mu)
    assert max(_numpy_angles(fingers, mass, diameter, h)) == pytest.approx(math.atan(mu), abs=1e-9)
    assert max(_numpy_angles(fingers, mass, diameter, 0.99 * h)) > math.atan(mu)
    # The weight's forces scale with the mass, the grasping forces with h: twice the mass, twice the force.
    assert law.least_force(fingers, 2 * mass, diameter, mu) == pytest.approx(2 * h, rel=1e-9)


def test_the_paper_pipe_keeps_the_papers_force_and_others_get_theirs() -> None:
    assert law.grasp_force(GRASPS, *PAPER) == 1.5
    assert law.margin(GRASPS) == pytest.approx(1.5 / 1.0657, rel=1e-3)
    heavy = law.grasp_force(GRASPS, *OFF_PAPER)
    need = max(law.least_force(g, *OFF_PAPER) for g in GRASPS)
    assert heavy == pytest.approx(law.margin(GRASPS) * need, rel=1e-12)
    for g in GRASPS:
        assert max(law.contact_angles(g, OFF_PAPER[0], OFF_PAPER[1], heavy)) < math.atan(OFF_PAPER[2])


def test_a_grasp_no_force_holds_names_the_finger_the_angle_and_the_friction() -> None:
    with pytest.raises(law.UnholdableGrasp, match=r"\{1,2,3\}: finger 3's force stays at 0\.32\d\d rad") as e:
        law.least_force((0, 1, 2), 0.3, 0.06, 0.3)
    assert (e.value.finger, e.value.friction) == (2, 0.3)
    # Just above the grasping forces' own angle, a (large) force holds it.
    assert law.least_force((0, 1, 2), 0.3, 0.06, math.tan(e.value.angle + 0.01)) > 5.0


def test_the_vibration_sees_an_oscillation_not_a_step() -> None:
    t = np.arange(0, 4.0, judge.TICK_S)
    step = np.where(t < 1.0, 0.5, 2.0)
    wave = step + 0.1 * np.sin(2 * np.pi * 40.0 * t)
    series = {"t": t}
    for k, fz in enumerate((step, wave, step, step)):
        series.update({f"f{k}_x": 0 * t, f"f{k}_y": 0 * t, f"f{k}_z": fz})
    assert judge.vibration_rms(series, (0,), 1.0, 2.0) == pytest.approx(0.0, abs=1e-12)
    # 40 Hz, 0.1 N: RMS 0.1 / sqrt(2) (the 0.1 s median follows the step, not the wave).
    assert judge.vibration_rms(series, (1,), 1.2, 2.0) == pytest.approx(0.1 / math.sqrt(2), rel=0.05)
    assert judge.vibration_rms(series, (0, 1), 1.2, 2.0) == pytest.approx(0.1 / 2, rel=0.05)
