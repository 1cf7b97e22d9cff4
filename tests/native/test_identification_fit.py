"""The identification's physically consistent fit (scipy.optimize.least_squares) against
a closed form: when the least-squares optimum is itself consistent, the fit reaches it."""

from __future__ import annotations

import numpy as np

from regrasp import identification as idn
from regrasp.plants import vx300s


def test_the_consistent_fit_reaches_a_consistent_optimum() -> None:
    """With rhs = N p for the true arm's (consistent) parameters p, the minimum of
    ½ xᵀ N x - rhsᵀ x is -½ pᵀ N p at x = p; from a start 5 % off, the fit gets within
    1e-4 of that minimum (relative) and recovers p."""
    truth = vx300s.Vx300s().chain()
    p, n = truth.parameters, truth.dof
    rng = np.random.default_rng(0)
    size = np.tile(np.array([1.0, 0.1, 0.1, 0.1] + [0.01] * 6 + [0.01, 1.0, 0.1]), n)
    a = rng.normal(size=(300, 13 * n)) / size
    normal = a.T @ a
    rhs = normal @ p
    start = p * (1 + 0.05 * rng.normal(size=p.shape))
    fit = idn._consistent_fit(normal, rhs, start, n)

    def cost(x: np.ndarray) -> float:
        return float(0.5 * x @ normal @ x - rhs @ x)

    optimum = -0.5 * float(p @ normal @ p)
    start_gap = cost(idn._params_from_theta(idn._theta_start(start, n), n)) - optimum
    gap = cost(fit) - optimum
    assert 0.0 <= gap < 1e-4 * abs(optimum) and gap < 0.01 * start_gap, (gap, start_gap)
    assert np.linalg.norm(fit - p) < 0.01 * np.linalg.norm(p)
