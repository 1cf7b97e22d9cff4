"""Where the rolling-contact inverse kinematics of the in-hand regrasping paper
("Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision") is singular (its Fig. 13).

det A (eq. 11) depends on theta2 and theta_F only. :func:`det_map` samples it on a grid
through the Rust finger; :func:`singular_table` lists the singular theta2 for some
theta_F; :func:`paper_discrepancy` compares the paper's printed value with eq. 12.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from regrasp.kinematics import PlanarFinger
from regrasp.plotting import pyplot, save

PAPER_SINGULAR_THETA2_DEG = 7.62
"""The in-hand regrasping paper, section 4.3: 'When theta_F = 90 deg, the value of theta2 that satisfies
eq. 12 is theta2 = 7.62'."""


@dataclass(frozen=True)
class Discrepancy:
    theta_f_deg: float
    paper_deg: float
    eq12_deg: float
    paper_matches_l1_deg: float
    det_at_paper_value: float


def paper_discrepancy(finger: PlanarFinger | None = None) -> Discrepancy:
    """The paper's singular theta2 at theta_F = 90 deg against the root of its eq. 12.

    The printed 7.62 deg equals atan(r / L1); eq. 12 gives atan(r / L2) = 13.11 deg.
    """
    f = finger or PlanarFinger.paper("left")
    tf = math.radians(90.0)
    t2_paper = math.radians(PAPER_SINGULAR_THETA2_DEG)
    return Discrepancy(
        theta_f_deg=90.0,
        paper_deg=PAPER_SINGULAR_THETA2_DEG,
        eq12_deg=math.degrees(f.singular_theta2(tf)),
        paper_matches_l1_deg=math.degrees(math.atan(f.tip_radius / f.l1)),
        det_at_paper_value=det_at(f, t2_paper, tf),
    )


def det_at(finger: PlanarFinger, theta2: float, theta_f: float, theta1: float = 0.0) -> float:
    """det A at (theta2, theta_F): picks the object angle that gives this theta_F (eq. 3)."""
    sign = 1.0 if finger.side == "left" else -1.0
    theta_obj = theta_f - theta1 - theta2 + sign * math.pi / 2
    return finger.rolling_det(theta1, theta2, theta_obj)


def det_map(finger: PlanarFinger, theta2_deg: npt.ArrayLike, theta_f_deg: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """det A (m) on the grid theta_F (rows) x theta2 (columns), both in degrees."""
    t2 = np.radians(np.asarray(theta2_deg, dtype=float))
    tf = np.radians(np.asarray(theta_f_deg, dtype=float))
    return np.array([[det_at(finger, a, b) for a in t2] for b in tf])


def singular_table(finger: PlanarFinger, theta_f_deg: list[float]) -> list[tuple[float, float]]:
    """(theta_F, singular theta2) pairs in degrees, principal root of eq. 12."""
    return [(tf, math.degrees(finger.singular_theta2(math.radians(tf)))) for tf in theta_f_deg]


def plot_det_map(finger: PlanarFinger, path: Path) -> Path:
    """Draws det A over (theta2, theta_F) with the singular curve and the paper's point."""
    plt = pyplot()
    theta2 = np.linspace(-90.0, 90.0, 361)
    theta_f = np.linspace(-90.0, 90.0, 181)
    det = det_map(finger, theta2, theta_f)
    fig, ax = plt.subplots(figsize=(7.0, 5.0), dpi=120)
    lim = float(np.abs(det).max())
    mesh = ax.pcolormesh(theta2, theta_f, det, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
    fig.colorbar(mesh, ax=ax, label="det A (eq. 11) [m]")
    ax.contour(theta2, theta_f, det, levels=[0.0], colors="k", linewidths=1.5)
    curve = [finger.singular_theta2(math.radians(v)) for v in theta_f]
    ax.plot(np.degrees(curve), theta_f, "k--", lw=0.8, label="singular theta2 (eq. 12)")
    d = paper_discrepancy(finger)
    ax.plot([d.eq12_deg], [90.0], "ko", label=f"eq. 12 at theta_F = 90: {d.eq12_deg:.2f} deg")
    ax.plot([d.paper_deg], [90.0], "rx", ms=9, mew=2, label=f"paper's printed value: {d.paper_deg:.2f} deg")
    ax.set_xlabel("theta2 [deg]")
    ax.set_ylabel("theta_F [deg]")
    ax.set_title(f"Rolling-contact singularity, {finger.side} finger of the in-hand regrasping paper")
    ax.legend(loc="lower right", fontsize=8)
    return save(fig, path)
