"""The grasping force h_g a pipe needs, from its mass, diameter and friction, and the
refusal of a grasp no force can hold (eq. 10 of "Regrasping Control by Multi-fingered
Robot Hand").

The paper gives no law for h_g, only its value for its pipe (1.5 N) and the condition
every contact must meet (eq. 10: its force inside the friction cone). At rest the
fingers of a grasp give the pipe its weight as manipulating forces (eq. 15, the
controller's weights) on top of the grasping forces ``B_g h`` (eq. 12, ``h`` on each
thumb-finger pair); the larger ``h``, the nearer each contact's force comes to the
direction of its grasping force alone. So:

* :func:`least_force`: the least ``h`` that keeps every contact of a grasp inside its
  cone under the pipe's weight, on the nominal contacts (the hand's azimuths and
  heights on the pipe's side, :mod:`regrasp.plants.four_finger_hand`);
* a grasp whose grasping forces alone (``h`` -> infinity) leave a contact outside its
  cone cannot be held by any force: :class:`UnholdableGrasp` names the finger, the angle
  and the friction;
* :func:`grasp_force`: the law, ``h_g = margin * h_min``, the largest least force over
  the campaign's grasps times the margin the paper's own h_g has over the least force
  its pipe needs (:func:`margin`, about 1.43): the paper's pipe gets the paper's 1.5 N.

The shift's four-finger grasp adds the two grasps' forces at their shares; each is
inside its cone, so their sum is too (cones are convex) up to the shares' weighting of
the load (:func:`regrasp.control` ``load_shares``). The controller checks the grasp again
on the real contacts when it resets.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from regrasp import _native
from regrasp.plants.four_finger_hand import AZIMUTH_DEG, HandParameters

__all__ = [
    "GRAVITY",
    "PAPER_GRASP_FORCE",
    "UnholdableGrasp",
    "contact_angles",
    "grasp_force",
    "least_force",
    "margin",
]

Array = npt.NDArray[np.float64]
Fingers = tuple[int, int, int]
GRAVITY = 9.81  # m/s^2, the plant's
#: h_g of section 5.3 (N), for the paper's pipe (218.2 g, diameter 70 mm, mu = 0.686).
PAPER_GRASP_FORCE = 1.5
#: The paper's pipe: mass (kg), diameter (m), friction.
PAPER_PIPE = (0.2182, 0.070, 0.686)
#: The paper's grasps: (A) {1,2,4} and (B) {1,2,3} (0-based, thumb first).
PAPER_GRASPS: tuple[Fingers, ...] = ((0, 1, 3), (0, 1, 2))
#: Each thumb-finger pair carries h; the finger-finger pair none (the controller's rule).
_PATTERN = np.array([1.0, 1.0, 0.0])
#: The least force is searched on [0, _MOST] N.
_MOST = 1e4


class UnholdableGrasp(ValueError):
    """No grasping force keeps a contact of the grasp inside its friction cone."""

    def __init__(self, fingers: Sequence[int], finger: int, angle: float, friction: float) -> None:
        self.fingers, self.finger, self.angle, self.friction = tuple(fingers), finger, angle, friction
        names = ",".join(str(f + 1) for f in fingers)
        super().__init__(
            f"no grasping force holds the grasp {{{names}}}: finger {finger + 1}'s force stays at {angle:.4f} rad "
            f"from the contact normal however hard the hand grasps, above atan(mu) = {math.atan(friction):.4f} rad "
            f"(object.friction = {friction:g})"
        )


@dataclass(frozen=True)
class _Grasp:
    """A grasp's nominal contacts: its grasping forces per unit h and the manipulating
    forces that carry the pipe's weight, with the contacts' inward normals."""

    per_h: Array  # (9,)
    weight: Array  # (9,)
    normals: Array  # (3, 3)

    @classmethod
    def of(cls, fingers: Fingers, mass: float, diameter: float, hand: HandParameters) -> _Grasp:
        points, normals = np.zeros((3, 3)), np.zeros((3, 3))
        for k, f in enumerate(fingers):
            az = math.radians(AZIMUTH_DEG[f])
            points[k] = (0.5 * diameter * math.cos(az), 0.5 * diameter * math.sin(az), hand.contact_heights[f])
            normals[k] = (-math.cos(az), -math.sin(az), 0.0)
        g = _native.ThreeContactGrasp(points)
        per_h = np.asarray(g.grasping_basis()) @ _PATTERN
        wrench = np.array([0.0, 0.0, mass * GRAVITY, 0.0, 0.0, 0.0])
        weight = np.asarray(g.manipulating_forces(_native.FourFingerController.MANIPULATING_WEIGHTS, wrench))
        return cls(per_h, weight, normals)

    def angles(self, h: float, with_weight: bool = True) -> list[float]:
        f = self.per_h * h + (self.weight if with_weight else 0.0)
        return [_native.grasp_friction_angle(f[3 * k : 3 * k + 3], self.normals[k]) for k in range(3)]


def contact_angles(fingers: Fingers, mass: float, diameter: float, h: float) -> list[float]:
    """Each contact's friction angle (rad) of the grasp of ``fingers`` at h (N) under the
    pipe's weight, on the nominal contacts."""
    return _Grasp.of(fingers, mass, diameter, HandParameters()).angles(h)


def least_force(fingers: Fingers, mass: float, diameter: float, friction: float) -> float:
    """The least h (N) that keeps every contact of the grasp inside its cone under the
    pipe's weight; :class:`UnholdableGrasp` when none does."""
    grasp = _Grasp.of(fingers, mass, diameter, HandParameters())
    limit = math.atan(friction)
    alone = grasp.angles(1.0, with_weight=False)
    worst = int(np.argmax(alone))
    if alone[worst] >= limit:
        raise UnholdableGrasp(fingers, fingers[worst], alone[worst], friction)

    def holds(h: float) -> bool:
        return max(grasp.angles(h)) <= limit

    # The angles need not fall monotonically with h: the first holding h of a fine
    # geometric scan, then bisection below it.
    hi = 1e-3
    while not holds(hi):
        hi *= 1.05
        if hi > _MOST:
            raise UnholdableGrasp(fingers, fingers[worst], alone[worst], friction)
    lo = hi / 1.05
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if holds(mid) else (mid, hi)
    return hi


@functools.lru_cache(maxsize=64)
def _need(grasps: tuple[Fingers, ...], mass: float, diameter: float, friction: float) -> float:
    return max(least_force(g, mass, diameter, friction) for g in grasps)


def margin(grasps: Iterable[Fingers] = PAPER_GRASPS) -> float:
    """h_g over the least force: the paper's 1.5 N over the least force the paper's pipe
    needs in ``grasps`` on this hand (its grasps {1,2,4} and {1,2,3}: about 1.05 N, a
    margin of about 1.43; the mirror grasp {1,3,4} needs the same)."""
    return PAPER_GRASP_FORCE / _need(tuple(grasps), *PAPER_PIPE)


def grasp_force(grasps: Iterable[Fingers], mass: float, diameter: float, friction: float) -> float:
    """The law's h_g (N) for a pipe held by every grasp of ``grasps``: the largest least
    force times :func:`margin` (:class:`UnholdableGrasp` when a grasp cannot be held)."""
    g = tuple(grasps)
    # As a ratio to the paper's pipe's least force, so that the paper's pipe gets 1.5 N exactly.
    return PAPER_GRASP_FORCE * (_need(g, mass, diameter, friction) / _need(g, *PAPER_PIPE))
