"""Type stub of the compiled module ``regrasp._native`` (checked against it in tests)."""

from typing import ClassVar, Literal, Sequence, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "ComputedTorque",
    "IkNotConverged",
    "MAX_DOF",
    "PlanarFinger",
    "SerialChain",
    "RegraspError",
    "SingularConfiguration",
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

# ---- serial chains, dynamics and computed torque (seed 001) ----------------------------

MAX_DOF: int

_Matrix = Sequence[Sequence[float]] | npt.NDArray[np.float64]

class IkNotConverged(RegraspError):
    """Damped-least-squares IK stopped above its tolerance."""

@final
class SerialChain:
    """A serial chain of hinge and slide joints from an MJCF body tree, with its inertial
    parameters; see :mod:`regrasp.models`."""

    @staticmethod
    def from_mjcf_arrays(
        bodies: dict[str, object],
        joints: dict[str, object],
        sites: dict[str, object],
        gravity: _Vector,
        base_body: str,
        tip_site: str,
    ) -> SerialChain: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def base_body(self) -> str: ...
    @property
    def tip_site(self) -> str: ...
    @property
    def gravity(self) -> npt.NDArray[np.float64]: ...
    @property
    def joint_ranges(self) -> npt.NDArray[np.float64]: ...
    @property
    def parameter_names(self) -> list[str]: ...
    @property
    def parameters(self) -> npt.NDArray[np.float64]: ...
    def with_parameters(self, parameters: _Vector) -> SerialChain: ...
    def forward_kinematics(
        self, q: _Vector
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def jacobian(self, q: _Vector) -> npt.NDArray[np.float64]: ...
    def jacobian_dot_qdot(self, q: _Vector, qd: _Vector) -> npt.NDArray[np.float64]: ...
    def ik(
        self,
        target_pos: _Vector,
        target_rot: _Matrix | None = None,
        q0: _Vector | None = None,
        *,
        max_iterations: int = 200,
        tolerance: float = 1e-10,
        damping: float = 0.001,
        max_step: float = 0.5,
    ) -> npt.NDArray[np.float64]: ...
    def rnea(self, q: _Vector, qd: _Vector, qdd: _Vector) -> npt.NDArray[np.float64]: ...
    def inverse_dynamics(
        self, q: _Vector, qd: _Vector, qdd: _Vector
    ) -> npt.NDArray[np.float64]: ...
    def mass_matrix(self, q: _Vector) -> npt.NDArray[np.float64]: ...
    def bias_forces(self, q: _Vector, qd: _Vector) -> npt.NDArray[np.float64]: ...
    def gravity_forces(self, q: _Vector) -> npt.NDArray[np.float64]: ...
    def joint_losses(self, qd: _Vector) -> npt.NDArray[np.float64]: ...
    def regressor(self, q: _Vector, qd: _Vector, qdd: _Vector) -> npt.NDArray[np.float64]: ...

@final
class ComputedTorque:
    """The computed-torque law of seed 001, eq. 2, with torque limits."""

    def __new__(
        cls,
        model: SerialChain,
        kp: _Vector,
        kd: _Vector,
        torque_limit: _Vector,
        compensate_losses: bool = True,
    ) -> ComputedTorque: ...
    @property
    def model(self) -> SerialChain: ...
    @property
    def kp(self) -> npt.NDArray[np.float64]: ...
    @property
    def kd(self) -> npt.NDArray[np.float64]: ...
    @property
    def torque_limit(self) -> npt.NDArray[np.float64]: ...
    @property
    def compensate_losses(self) -> bool: ...
    def update(
        self, q: _Vector, qd: _Vector, q_des: _Vector, qd_des: _Vector, qdd_des: _Vector
    ) -> npt.NDArray[np.float64]: ...
    def command(
        self, q: _Vector, qd: _Vector, q_des: _Vector, qd_des: _Vector, qdd_des: _Vector
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.bool_]]: ...
