"""Type stub of the compiled module ``regrasp._native`` (checked against it in tests)."""

from typing import ClassVar, Literal, Sequence, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "PlanarFinger",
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
