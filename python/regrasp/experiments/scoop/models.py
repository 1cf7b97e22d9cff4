"""The models of section III of the scooping paper, computed for the card.

* Eq. 1, the dynamic strike: the card's angular momentum about the struck corner C is
  zero before the impact and is preserved by it, ``H_C = I omega + r_C x m v' = 0``.
  :func:`angular_momentum_about` evaluates H_C for any twist; :func:`eq1_omega` gives the
  omega eq. 1 demands for a measured v'; :func:`corner_impact` solves the impact of
  Fig. 2 in closed form (a frictionless thumb face, the impulse along its normal,
  restitution e): it satisfies eq. 1 and predicts the signs of section III-A.
* Eqs. 2-3, the energy threshold: the curve gamma of Fig. 3 on which the contact normals
  at G, F and T meet (:func:`caging_angle`), and the cage energy
  ``E_cage = k xi^2 / 2 + m g z`` on it (:func:`cage_energy`), to compare with the card's
  kinetic energy in the thumb's frame, ``m v^2 / 2`` (:func:`strike_energy`).

Conventions: planar vectors are (x, z) in the plant's world frame (x from the thumb
toward the card, z up) and angular velocities are about +y, so a positive omega lifts
the card's near edge; the paper's omega_y (Fig. 2) is the negative of this, its x the
negative of this x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "CornerImpact",
    "angular_momentum_about",
    "cage_energy",
    "caging_angle",
    "corner_impact",
    "eq1_omega",
    "pivot_omega",
    "rod_inertia",
    "strike_energy",
]

G = 9.81


def rod_inertia(mass: float, width: float) -> float:
    """Moment of inertia of the card about its centre for rotation in the xz-plane (the
    thickness is negligible, as in the paper's line-segment model): m W^2 / 12."""
    return mass * width**2 / 12.0


def angular_momentum_about(
    point: tuple[float, float],
    centre: tuple[float, float],
    velocity: tuple[float, float],
    omega: float,
    mass: float,
    inertia: float,
) -> float:
    """H (about +y) of a body with centre of mass `centre` moving at `velocity` and
    spinning at `omega`, about `point`: I omega + (r x m v)_y with r from `point` to the
    centre; (a x b)_y = a_z b_x - a_x b_z."""
    rx, rz = centre[0] - point[0], centre[1] - point[1]
    return inertia * omega + mass * (rz * velocity[0] - rx * velocity[1])


def eq1_omega(width: float, tilt: float, velocity: tuple[float, float]) -> float:
    """The omega (rad/s, about +y) eq. 1 requires after the strike of a card of `width`
    at `tilt` (rad, near edge up) whose centre moves at `velocity` (m/s, relative to the
    thumb), the strike at its near edge C: H_C = 0. The centre lies at
    (W / 2)(cos tilt, -sin tilt) from C."""
    rx, rz = 0.5 * width * math.cos(tilt), -0.5 * width * math.sin(tilt)
    inertia_per_mass = width**2 / 12.0
    return -(rz * velocity[0] - rx * velocity[1]) / inertia_per_mass


def pivot_omega(width: float, vz: float) -> float:
    """The omega (rad/s, about +y) of a flat card turning about its far edge G that stays
    on the table, for a centre rising at `vz`: omega = 2 vz / W. Eq. 1 gives 6 vz / W; a
    measured omega between the two says the reaction at G took part of the impulse (the
    deviation the paper discusses in section V-A)."""
    return 2.0 * vz / width


@dataclass(frozen=True)
class CornerImpact:
    """The card's twist right after the strike, in the thumb's frame: centre velocity
    (vx, vz) (m/s) and omega (rad/s about +y), and the impulse P (N s)."""

    vx: float
    vz: float
    omega: float
    impulse: float

    @property
    def paper_vx_after(self) -> float:
        """v'_x of Table I: positive when the card keeps moving over the thumb."""
        return -self.vx

    @property
    def paper_omega_y_deg_s(self) -> float:
        """omega_y of Table I (deg/s): negative when the near edge lifts."""
        return -math.degrees(self.omega)


def corner_impact(speed: float, alpha: float, width: float, mass: float, restitution: float = 0.0) -> CornerImpact:
    """The strike of Fig. 2: a card lying flat meets the corner C of a thumb moving at
    `speed` (m/s) toward it, whose face makes the angle `alpha` (rad) with the ground.
    The impulse acts at the card's near edge along the face normal n = (sin alpha,
    cos alpha); the normal velocity of the struck edge afterwards is `restitution` times
    its approach velocity, reversed. With I = m W^2 / 12:

        P = (1 + e) m v sin(alpha) / (1 + 3 cos^2 alpha)

    and the card's twist in the thumb's frame follows from the impulse."""
    if not (speed >= 0 and 0 < alpha < math.pi / 2 and width > 0 and mass > 0 and 0 <= restitution <= 1):
        raise ValueError(
            f"need speed >= 0, 0 < alpha < pi/2, width > 0, mass > 0, 0 <= restitution <= 1; got "
            f"speed={speed}, alpha={alpha}, width={width}, mass={mass}, restitution={restitution}"
        )
    sa, ca = math.sin(alpha), math.cos(alpha)
    impulse = (1 + restitution) * mass * speed * sa / (1 + 3 * ca * ca)
    vx = -speed + impulse / mass * sa
    vz = impulse / mass * ca
    omega = impulse * 0.5 * width * ca / rod_inertia(mass, width)
    return CornerImpact(vx=vx, vz=vz, omega=omega, impulse=impulse)


def caging_angle(alpha: float, d_fraction: float) -> float:
    """The card's angle theta (rad) on the curve gamma of Fig. 3 for a thumb at `alpha`
    (the paper's psi) and the finger at `d_fraction` = d / W from the far end G: the three
    contact normals (vertical at G, normal to the card at F, normal to the thumb face at
    the card's end T) meet. For a unit card with G at the origin the G and F normals meet
    at height d / sin(theta) and the G and T normals at sin(theta) + cos(theta) cot(alpha);
    equating them gives sin(2 theta - alpha) = (2 d - 1) sin(alpha), whose smaller root is

        theta = (alpha + asin((2 d - 1) sin alpha)) / 2.

    Configurations with larger theta (the object lifted further at its thumb end) are
    caged (Lemma 1)."""
    if not (0 < alpha < math.pi / 2 and 0 <= d_fraction < 1):
        raise ValueError(f"need 0 < alpha < pi/2 and 0 <= d_fraction < 1, got alpha={alpha}, d_fraction={d_fraction}")
    return 0.5 * (alpha + math.asin((2 * d_fraction - 1) * math.sin(alpha)))


def cage_energy(
    alpha: float, d: float, width: float, mass: float, stiffness: float, gravity: float = G, preload: float = 0.0
) -> float:
    """E_cage of eq. 3 on gamma (J): the finger, a vertical spring of `stiffness` (N/m) at
    distance `d` (m) from G, is pushed up by xi = d sin(theta); the centre rises by
    z = (W / 2) sin(theta); theta = :func:`caging_angle`.

    Eq. 3 takes the spring at rest while the card lies flat. A finger whose goal lies
    `preload` (m) below the card's top presses on it already, and lifting it by xi costs
    the work of that force too, k (preload xi + xi^2 / 2): the energy the strike must
    supply in this project's plant (its finger's goal is ``finger_goal_press`` into the
    card)."""
    theta = caging_angle(alpha, d / width)
    xi = d * math.sin(theta)
    z = 0.5 * width * math.sin(theta)
    return stiffness * (preload * xi + 0.5 * xi * xi) + mass * gravity * z


def strike_energy(mass: float, speed: float) -> float:
    """The card's kinetic energy in the thumb's frame before the strike (J): m v^2 / 2,
    the energy eq. 2 compares with E_cage + E_loss."""
    return 0.5 * mass * speed * speed
