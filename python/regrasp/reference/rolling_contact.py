"""The in-hand paper's eqs. 3-13 (Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and
High-Speed Vision), in numpy: the rolling-contact matrix A and its inverse solution."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


def theta_f(theta1: float, theta2: float, theta_obj: float, n: int) -> float:
    """Eq. 3, in radians: theta1 + theta2 + theta_obj + (-1)^(n+1) * 90 deg."""
    return float(theta1 + theta2 + theta_obj + (-1) ** (n + 1) * np.pi / 2)


def rolling_matrix(
    l1: float, l2: float, r: float, d: float, n: int, theta1: float, theta2: float, theta_obj: float
) -> Array:
    """Eqs. 4-8: A = [A1 A2 A3]."""
    tf = theta_f(theta1, theta2, theta_obj, n)
    sgn = (-1) ** n
    s12f = np.sin(theta2 + theta1 - tf)
    c12f = np.cos(theta2 + theta1 - tf)
    a1 = [-sgn * d, 0.0, -1.0]
    a2 = [l1 * np.sin(theta1) - sgn * d, l1 * np.cos(theta1), -1.0]
    a3 = [
        (-l2 * np.sin(theta2 + theta1) - l1 * np.sin(theta1) + sgn * d) / r - s12f,
        (-l2 * np.cos(theta2 + theta1) - l1 * np.cos(theta1)) / r - c12f,
        1.0 / r,
    ]
    return np.array([a1, a2, a3]).T


def rolling_det(l1: float, l2: float, r: float, n: int, theta1: float, theta2: float, theta_obj: float) -> float:
    """Eq. 11."""
    tf = theta_f(theta1, theta2, theta_obj, n)
    return float(-(l1 / r) * (r * np.sin(theta2 - tf) + l2 * np.sin(theta2)))


def rolling_ik(
    l1: float,
    l2: float,
    r: float,
    d: float,
    n: int,
    theta1: float,
    theta2: float,
    theta_obj: float,
    center: Array,
    velocity: Array,
) -> Array:
    """Eq. 10: (theta1_dot, theta2_dot, sigma) = A^-1 (Oy w + Ox_dot, -Ox w + Oy_dot, w)."""
    a = rolling_matrix(l1, l2, r, d, n, theta1, theta2, theta_obj)
    ox, oy = center
    vx, vy, w = velocity
    v = np.array([oy * w + vx, -ox * w + vy, w])
    return np.linalg.solve(a, v)


def singular_theta2(l2: float, r: float, theta_f: float) -> float:
    """Root of eq. 12 in (-pi/2, pi/2): tan(theta2) = r sin(tf) / (L2 + r cos(tf))."""
    return float(np.arctan2(r * np.sin(theta_f), l2 + r * np.cos(theta_f)))
