"""Type stub of the compiled module ``regrasp._native`` (checked against it in tests)."""

from typing import ClassVar, Literal, Sequence, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "FiveBarDigit",
    "PlanarFinger",
    "RegraspError",
    "ScoopController",
    "ScoopPlan",
    "SingularConfiguration",
    "UnreachableTask",
    "__version__",
    "noop",
]

__version__: str

_Vector = Sequence[float] | npt.NDArray[np.float64]

class RegraspError(Exception):
    """Base class of every error regrasp raises for a reason of its own."""

class SingularConfiguration(RegraspError):
    """|det A| is below the finger's tolerance (eq. 12 of seed 000)."""

def noop() -> None:
    """Does nothing: the floor a pyo3 call costs, for the benchmarks."""

@final
class PlanarFinger:
    """A planar 2-DoF finger with a hemispherical tip (seed 000, Fig. 3)."""

    __hash__: ClassVar[None]  # type: ignore[assignment]
    def __new__(
        cls,
        l1: float,
        l2: float,
        tip_radius: float,
        base_offset: float,
        side: Literal["left", "right"],
        singular_tolerance: float = 0.0001,
    ) -> PlanarFinger: ...
    @classmethod
    def paper(cls, side: Literal["left", "right"]) -> PlanarFinger: ...
    @property
    def l1(self) -> float: ...
    @property
    def l2(self) -> float: ...
    @property
    def tip_radius(self) -> float: ...
    @property
    def base_offset(self) -> float: ...
    @property
    def side(self) -> Literal["left", "right"]: ...
    @property
    def singular_tolerance(self) -> float: ...
    def base(self) -> npt.NDArray[np.float64]: ...
    def joint2(self, theta1: float, theta2: float) -> npt.NDArray[np.float64]: ...
    def tip_center(self, theta1: float, theta2: float) -> npt.NDArray[np.float64]: ...
    def tip_jacobian(self, theta1: float, theta2: float) -> npt.NDArray[np.float64]: ...
    def tip_center_ik(
        self, target: _Vector, elbow: Literal["positive", "negative"] | None = None
    ) -> npt.NDArray[np.float64]: ...
    def theta_f(self, theta1: float, theta2: float, theta_obj: float) -> float: ...
    def contact_point(
        self, theta1: float, theta2: float, theta_obj: float
    ) -> npt.NDArray[np.float64]: ...
    def rolling_jacobian(
        self, theta1: float, theta2: float, theta_obj: float
    ) -> npt.NDArray[np.float64]: ...
    def rolling_det(self, theta1: float, theta2: float, theta_obj: float) -> float: ...
    def rolling_ik(
        self,
        theta1: float,
        theta2: float,
        theta_obj: float,
        center: _Vector,
        velocity: _Vector,
    ) -> npt.NDArray[np.float64]: ...
    def rotate_in_place(
        self,
        theta1: float,
        theta2: float,
        theta_obj: float,
        center: _Vector,
        omega: float,
    ) -> npt.NDArray[np.float64]: ...
    def singular_theta2(self, theta_f: float) -> float: ...
    def __eq__(self, other: object, /) -> bool: ...

class UnreachableTask(ValueError):
    """A scoop the gripper cannot assume; args = (message, name, value, min, max)."""

@final
class FiveBarDigit:
    """One digit of the scoop gripper: a coaxial five-bar of four equal links with a
    rigid fingertip (seed 004). Planar (x, z); a link at angle theta points along
    (cos theta, -sin theta)."""

    def __new__(
        cls,
        base: _Vector,
        link: float,
        tip_length: float,
        spread_min: float | None = None,
        spread_max: float | None = None,
        joint_min: float | None = None,
        joint_max: float | None = None,
    ) -> FiveBarDigit: ...
    @property
    def spread_limits(self) -> tuple[float, float]: ...
    @property
    def joint_limits(self) -> tuple[float, float]: ...
    @property
    def link(self) -> float: ...
    @property
    def tip_length(self) -> float: ...
    def base(self) -> npt.NDArray[np.float64]: ...
    def tip(self, theta0: float, theta1: float) -> npt.NDArray[np.float64]: ...
    def knee0(self, theta0: float, theta1: float) -> npt.NDArray[np.float64]: ...
    def knee1(self, theta0: float, theta1: float) -> npt.NDArray[np.float64]: ...
    def distal_joint(self, theta0: float, theta1: float) -> npt.NDArray[np.float64]: ...
    def tip_jacobian(self, theta0: float, theta1: float) -> npt.NDArray[np.float64]: ...
    def tip_ik(
        self, target: _Vector, elbow: Literal["positive", "negative"]
    ) -> npt.NDArray[np.float64]: ...

@final
class ScoopPlan:
    """A validated scoop (seed 004): approach and goal configurations. Keyword-only
    arguments in SI units and radians; missing ones take the Rust defaults."""

    def __new__(
        cls,
        *,
        thumb_base_x: float | None = None,
        thumb_base_z: float | None = None,
        thumb_link: float | None = None,
        thumb_tip_length: float | None = None,
        finger_base_x: float | None = None,
        finger_base_z: float | None = None,
        finger_link: float | None = None,
        finger_tip_length: float | None = None,
        spread_min: float | None = None,
        spread_max: float | None = None,
        joint_min: float | None = None,
        joint_max: float | None = None,
        card_width: float | None = None,
        card_thickness: float | None = None,
        alpha: float | None = None,
        d: float | None = None,
        strike_gap: float | None = None,
        thumb_proximal_angle: float | None = None,
        finger_clearance: float | None = None,
        thumb_goal_overshoot: float | None = None,
        thumb_goal_lift: float | None = None,
        finger_goal_press: float | None = None,
        single_digit: bool | None = None,
        finger_park: _Vector | None = None,
        velocity_gain: float | None = None,
        approach_gain_finger: float | None = None,
        approach_gain_thumb: float | None = None,
        strike_gain_finger: float | None = None,
        strike_gain_thumb: float | None = None,
        torque_limit: float | None = None,
        max_stiffness_rate: float | None = None,
        max_damping_rate: float | None = None,
        velocity_time_constant: float | None = None,
        deviation_threshold: float | None = None,
        effort_threshold: float | None = None,
        debounce: int | None = None,
        approach_speed: float | None = None,
        stop_deceleration: float | None = None,
        close_time: float | None = None,
        lift_speed: float | None = None,
        lift_acceleration: float | None = None,
        lift_height: float | None = None,
        hold_time: float | None = None,
        approach_timeout: float | None = None,
    ) -> ScoopPlan: ...
    def approach(self) -> npt.NDArray[np.float64]: ...
    def goal(self) -> npt.NDArray[np.float64]: ...
    def thumb_touchdown(self) -> npt.NDArray[np.float64]: ...
    def finger_touchdown(self) -> npt.NDArray[np.float64]: ...
    def thumb(self) -> FiveBarDigit: ...
    def finger(self) -> FiveBarDigit: ...
    def alpha_range(self) -> tuple[float, float]: ...
    def d_range(self) -> tuple[float, float]: ...
    def config(self) -> dict[str, float | bool | int | tuple[float, float]]: ...

@final
class ScoopController:
    """The scoop phase machine: update(t, encoders) once per tick."""

    def __new__(cls, plan: ScoopPlan) -> ScoopController: ...
    def reset(self) -> None: ...
    def update(
        self, t: float, encoders: _Vector
    ) -> tuple[npt.NDArray[np.float64], float, float, str]: ...
    @property
    def phase(self) -> str: ...
    @property
    def collision(self) -> tuple[float, int, str, float, float] | None: ...
    def gains(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def velocity_estimate(self) -> npt.NDArray[np.float64]: ...
    @property
    def plan(self) -> ScoopPlan: ...
