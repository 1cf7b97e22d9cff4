"""The models of section III (eq. 1, eqs. 2-3) against independent checks, and against
what the simulation shows."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from regrasp.experiments.scoop import ScoopTrial, run_trial
from regrasp.experiments.scoop.models import (
    angular_momentum_about,
    cage_energy,
    caging_angle,
    corner_impact,
    eq1_omega,
    pivot_omega,
    rod_inertia,
    strike_energy,
)

W, M = 0.057, 0.019
alphas = st.floats(math.radians(5), math.radians(85))
speeds = st.floats(0.05, 3.0)


@settings(max_examples=300, deadline=None)
@given(v=speeds, alpha=alphas, e=st.floats(0.0, 1.0))
def test_corner_impact_obeys_eq1_and_the_impact_law(v: float, alpha: float, e: float) -> None:
    s = corner_impact(v, alpha, W, M, e)
    i = rod_inertia(M, W)
    # Eq. 1: H about the struck corner C (the card's near edge) is zero after, as before.
    c = (0.0, 0.0)
    centre = (W / 2, 0.0)
    before = angular_momentum_about(c, centre, (-v, 0.0), 0.0, M, i)
    after = angular_momentum_about(c, centre, (s.vx, s.vz), s.omega, M, i)
    assert before == 0.0 and abs(after) < 1e-12 * M * v * W
    # The impulse is along the face normal n and changes the momentum by P n.
    n = np.array([math.sin(alpha), math.cos(alpha)])
    np.testing.assert_allclose(M * (np.array([s.vx, s.vz]) - [-v, 0.0]), s.impulse * n, atol=1e-12)
    # Newton's restitution at C: normal velocity reversed and scaled by e.
    vc = np.array([s.vx, s.vz]) + s.omega * np.array([0.0, W / 2])
    assert vc @ n == pytest.approx(e * v * math.sin(alpha), abs=1e-12)
    # Eq. 1 in the form the simulation is checked with.
    assert eq1_omega(W, 0.0, (s.vx, s.vz)) == pytest.approx(s.omega, rel=1e-12)


@settings(max_examples=300, deadline=None)
@given(v=speeds, alpha=alphas)
def test_signs_and_trends_of_section_iii_a(v: float, alpha: float) -> None:
    s = corner_impact(v, alpha, W, M)
    # The card keeps moving over the thumb (v'_x > 0 in the paper's frame) and turns
    # counterclockwise (omega_y < 0): case (1) of section III-A.
    assert s.paper_vx_after > 0 and s.paper_omega_y_deg_s < 0
    faster = corner_impact(1.5 * v, alpha, W, M)
    assert faster.paper_vx_after > s.paper_vx_after and faster.paper_omega_y_deg_s < s.paper_omega_y_deg_s
    steeper = corner_impact(v, min(alpha + 0.05, math.radians(89)), W, M)
    assert steeper.paper_vx_after < s.paper_vx_after


def _concurrent(alpha: float, delta: float, theta: float) -> float:
    """Height gap between where the G and F normals meet and where the G and T normals
    meet, for a unit card at theta with G at the origin (solved as linear systems)."""

    def meet(p: np.ndarray, u: np.ndarray) -> float:
        # Intersection of x = 0 (the vertical normal at G) with p + s u.
        s = -p[0] / u[0]
        return float(p[1] + s * u[1])

    card = np.array([math.cos(theta), math.sin(theta)])
    f, t = delta * card, card
    f_normal = np.array([-math.sin(theta), math.cos(theta)])
    t_normal = np.array([-math.sin(alpha), math.cos(alpha)])
    return meet(f, f_normal) - meet(t, t_normal)


@settings(max_examples=300, deadline=None)
@given(alpha=st.floats(math.radians(10), math.radians(80)), delta=st.floats(0.01, 0.99))
def test_caging_angle_is_where_the_three_normals_meet(alpha: float, delta: float) -> None:
    theta = caging_angle(alpha, delta)
    assert 0 < theta < math.pi / 2
    assert abs(_concurrent(alpha, delta, theta)) < 1e-9
    # The gap changes sign across theta: gamma separates the two regions of Fig. 3.
    assert (
        _concurrent(alpha, delta, theta * 0.9) * _concurrent(alpha, delta, theta * 1.1 + 1e-3) < 0 or theta * 1.1 > 1.5
    )


def test_fig3_d_half_and_the_energy_trends() -> None:
    for a in (0.3, 0.7, 1.1):
        assert caging_angle(a, 0.5) == pytest.approx(a / 2)
    # Eq. 3 with Fig. 3's numbers (unit length, k = 20, m = 1, g = 9.81, d = 0.5).
    a = math.radians(60)
    th = a / 2
    assert cage_energy(a, 0.5, 1.0, 1.0, 20.0) == pytest.approx(
        0.5 * 20 * (0.5 * math.sin(th)) ** 2 + 9.81 * 0.5 * math.sin(th)
    )
    # Smaller alpha and smaller d lower the threshold (section V-B1).
    k = 300.0
    e = [
        [cage_energy(math.radians(a), d, W, M, k) for d in (0.005, 0.01, 0.015, 0.02, 0.028)]
        for a in (40, 50, 55, 60, 70)
    ]
    assert all(np.diff(row).min() > 0 for row in e)
    assert all(np.diff(col).min() > 0 for col in np.array(e).T)
    assert strike_energy(M, 2.0) == pytest.approx(0.038)


def test_the_preloaded_cage_energy_is_the_work_of_the_spring_force() -> None:
    """With the finger pressing `preload` into the card, E_cage is eq. 3 plus the work of
    the preload force over xi: the integral of k (preload + s) ds from 0 to xi, here by
    scipy's quadrature, and the gravity term unchanged."""
    from scipy.integrate import quad

    a, d, k, pre = math.radians(55), 0.015, 600.0, 0.0097
    xi = d * math.sin(caging_angle(a, d / W))
    work, _ = quad(lambda s: k * (pre + s), 0.0, xi)
    gravity = cage_energy(a, d, W, M, 0.0)
    assert cage_energy(a, d, W, M, k, preload=pre) == pytest.approx(work + gravity, rel=1e-12)
    assert cage_energy(a, d, W, M, k, preload=0.0) == cage_energy(a, d, W, M, k)
    # The preload term grows linearly with xi, so it dominates at small d.
    assert cage_energy(a, 0.005, W, M, k, preload=pre) / cage_energy(a, 0.005, W, M, k) > 3


def test_the_simulated_strike_against_eq1() -> None:
    """Single-digit strikes in the plant: the signs of section III-A hold, but omega is
    well below eq. 1's value for the measured v' and close to that of a card pivoting on
    its far edge G: the reaction at G is impulsive here, the deviation from eq. 1 the
    paper itself names (section V-A). Measured: omega / eq. 1 about 0.25-0.35."""
    for alpha in (40.0, 55.0):
        for seed in (1, 2):
            m = run_trial(ScoopTrial(alpha_deg=alpha, single_digit=True, strike_gains=(50.0, 40.0)), seed).metrics
            assert m["vx_after"] > 0 and m["omega_y_deg_s"] < 0
            v_rel = (-float(m["vx_after"]), float(m["vz_after"]))
            omega = float(m["omega_world_y"])
            eq1 = eq1_omega(W, 0.0, v_rel)
            pivot = pivot_omega(W, v_rel[1])
            assert 0 < omega < 0.5 * eq1, (omega, eq1)
            assert 0.5 * pivot < omega < 1.2 * pivot, (omega, pivot)
