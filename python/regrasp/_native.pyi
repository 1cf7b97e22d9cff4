"""Type stub of the compiled module ``regrasp._native`` (checked against it in tests)."""

from collections.abc import Callable, Sequence
from typing import ClassVar, Literal, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "ComputedTorque",
    "IkNotConverged",
    "MAX_DOF",
    "FiveBarDigit",
    "PlanarFinger",
    "SerialChain",
    "RegraspError",
    "ScoopController",
    "ScoopPlan",
    "SingularConfiguration",
    "UnreachableTask",
    "__version__",
    "noop",
    "DelayLine",
    "InHandController",
    "LoopFaulted",
    "RtLoop",
    "StaleData",
    "StopLoop",
    "TaskFault",
    "rtloop_reference_loop",
    "PlanInfeasible",
    "ThrowCatchController",
    "refine_residual",
    "throw_error",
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
    def contact_point(self, theta1: float, theta2: float, theta_obj: float) -> npt.NDArray[np.float64]: ...
    def rolling_jacobian(self, theta1: float, theta2: float, theta_obj: float) -> npt.NDArray[np.float64]: ...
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

# --- rtloop ---------------------------------------------------------------------------

class TaskFault(RegraspError):
    """Raised by a task or plant callback to make the loop fault (safe stop)."""

class StaleData(TaskFault):
    """A delay line's stale-data watchdog fired."""

class LoopFaulted(RegraspError):
    """The loop made a safe stop earlier and does not run again."""

class StopLoop(Exception):
    """Raised by a callback to end the run after this instant (not an error)."""

@final
class RtLoop:
    """The native loop behind ``regrasp.rtloop.Loop`` (documented there)."""

    def __new__(
        cls,
        mode: str = "sim",
        *,
        max_tasks: int = 16,
        trace_capacity: int = 0,
        measure_host_compute: bool = True,
        spin_ns: int = 0,
        fifo_priority: int | None = None,
        cpu: int | None = None,
        lock_memory: bool = False,
        strict_realtime: bool = False,
    ) -> RtLoop: ...
    @property
    def mode(self) -> str: ...
    @property
    def now_ns(self) -> int: ...
    @property
    def task_names(self) -> list[str]: ...
    @property
    def commands(self) -> list[object]: ...
    @property
    def trace_hash(self) -> int: ...
    @property
    def fault(self) -> dict[str, object] | None: ...
    def add_task(
        self,
        name: str,
        callback: Callable[[int, int], object],
        *,
        rate_hz: float | None = None,
        period_ns: int | None = None,
        offset_ns: int = 0,
        order: int = 0,
        budget_ns: int | None = None,
        policy: str = "record",
        max_consecutive_overruns: int = 20,
        virtual_compute_ns: int | Callable[[int, int], int] | None = None,
    ) -> int: ...
    def run(
        self,
        duration_ns: int,
        plant: Callable[[int, int], object] | None = None,
        *,
        on_fault: Callable[..., object] | None = None,
    ) -> dict[str, object]: ...
    def realtime_status(self) -> dict[str, str] | None: ...
    def stats(self) -> dict[str, object]: ...
    def trace(self) -> dict[str, npt.NDArray[np.integer]]: ...

@final
class DelayLine:
    """Samples visible ``latency_ns`` after they were taken, with a stale-data watchdog.

    ``latest(t)`` is the newest sample with ``t_sample + latency_ns <= t``, or None; with
    ``limit_ns``, ``latest`` and ``check`` raise StaleData when the newest visible sample
    (before any, ``start_ns``) is older than ``limit_ns`` at ``t``.
    """

    def __new__(
        cls,
        latency_ns: int,
        width: int,
        capacity: int,
        *,
        limit_ns: int | None = None,
        start_ns: int = 0,
    ) -> DelayLine: ...
    @property
    def latency_ns(self) -> int: ...
    @property
    def width(self) -> int: ...
    @property
    def capacity(self) -> int: ...
    @property
    def limit_ns(self) -> int | None: ...
    def __len__(self) -> int: ...
    def push(self, t_sample_ns: int, values: _Vector) -> None: ...
    def latest(self, t_now_ns: int) -> tuple[int, npt.NDArray[np.float64]] | None: ...
    def check(self, t_now_ns: int) -> None: ...

def rtloop_reference_loop(
    period_ns: int,
    count: int,
    *,
    fifo_priority: int | None = None,
    cpu: int | None = None,
    lock_memory: bool = False,
) -> tuple[npt.NDArray[np.uint64], dict[str, str]]: ...

# ----- in-hand regrasp controller (seed 000) -------------------------------------------

@final
class InHandController:
    """The in-hand regrasp controller of seed 000 (rotate, release, catch), in Rust."""

    PHASES: ClassVar[list[str]]
    def __new__(
        cls,
        object_size: float,
        *,
        omega: float | None = None,
        extrapolate_vision: bool | None = None,
        rotate_speed: float | None = None,
        release_theta_f: float | None = None,
        release_left: tuple[float, float] | None = None,
        release_right_theta1: float | None = None,
        catch_theta_obj: float | None = None,
        catch_trigger: Literal["angle", "predicted"] | None = None,
        catch_earliest_theta: float | None = None,
        catch_arrival_theta: float | None = None,
        catch_lead_time: float | None = None,
        release_time_constant: float | None = None,
        catch_speed: float | None = None,
        catch_squeeze: float | None = None,
        squeeze: float | None = None,
        hold_speed: float | None = None,
        grasp_duration_ns: int | None = None,
        kp: float | None = None,
        kd: float | None = None,
        torque_limit: float | None = None,
        speed_limit: float | None = None,
        accel_limit: float | None = None,
        velocity_filter_hz: float | None = None,
        period_ns: int | None = None,
        left: PlanarFinger | None = None,
        right: PlanarFinger | None = None,
    ) -> InHandController: ...
    @classmethod
    def defaults(cls, object_size: float) -> dict[str, object]: ...
    def reset(self, t_ns: int, q: _Vector) -> None: ...
    def update(
        self, t_ns: int, joints: _Vector, camera: tuple[int, float, float, float] | None = None
    ) -> npt.NDArray[np.float64]: ...
    @property
    def phase(self) -> Literal["grasping", "rotating", "releasing", "catching", "holding", "fault"]: ...
    @property
    def phase_index(self) -> int: ...
    @property
    def reference(self) -> npt.NDArray[np.float64]: ...
    @property
    def theta_obj(self) -> float: ...
    def diagnostics(self) -> dict[str, object]: ...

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
    def forward_kinematics(self, q: _Vector) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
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
    def inverse_dynamics(self, q: _Vector, qd: _Vector, qdd: _Vector) -> npt.NDArray[np.float64]: ...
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

# ----- high-speed scooping (seed 004) ---------------------------------------------------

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
    def tip_ik(self, target: _Vector, elbow: Literal["positive", "negative"]) -> npt.NDArray[np.float64]: ...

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
    def update(self, t: float, encoders: _Vector) -> tuple[npt.NDArray[np.float64], float, float, str]: ...
    @property
    def phase(self) -> str: ...
    @property
    def collision(self) -> tuple[float, int, str, float, float] | None: ...
    def gains(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def velocity_estimate(self) -> npt.NDArray[np.float64]: ...
    @property
    def plan(self) -> ScoopPlan: ...

# ---- throw and catch (seed 001) ------------------------------------------------------

_Pose = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]
"""``(position (3,), quaternion (4,) w x y z)``."""
_PoseIn = tuple[_Vector, _Vector]

class PlanInfeasible(RegraspError):
    """Algorithm 1 cannot plan this throw on this arm: out of reach, through a
    singularity, or beyond its motors' rates or torques."""

@final
class ThrowCatchController:
    """The throw-and-catch controller of seed 001 (observe, plan, throw, catch, hold), in Rust."""

    PHASES: ClassVar[list[str]]
    def __new__(
        cls,
        model: SerialChain,
        *,
        release_position: _Vector | None = None,
        vertical_speed: float | None = None,
        throw_duration: float | None = None,
        grasp_change: tuple[float, float, float] | None = None,
        residual: tuple[float, float, float] | None = None,
        max_residual_translation: float | None = None,
        max_residual_pitch: float | None = None,
        kp: _Vector | None = None,
        kd: _Vector | None = None,
        torque_limit: _Vector | None = None,
        torque_margin: float | None = None,
        max_joint_speed: float | None = None,
        singular_threshold: float | None = None,
        open_lead: float | None = None,
        close_lead: float | None = None,
        grip_closed: float | None = None,
        grip_open: float | None = None,
        observe_time: float | None = None,
        start_frames: int | None = None,
        samples_per_tick: int | None = None,
        period_ns: int | None = None,
    ) -> ThrowCatchController: ...
    @classmethod
    def defaults(cls) -> dict[str, object]: ...
    def reset(self, t_ns: int, q: _Vector) -> None: ...
    def update(
        self, t_ns: int, q: _Vector, qd: _Vector, camera: tuple[int, _Vector, _Vector] | None = None
    ) -> tuple[npt.NDArray[np.float64], float]: ...
    @property
    def phase(self) -> Literal["observing", "planning", "throwing", "catching", "holding", "fault"]: ...
    @property
    def phase_index(self) -> int: ...
    @property
    def reference(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def diagnostics(self) -> dict[str, object]: ...
    def plan(self) -> dict[str, object] | None: ...
    def preview(self, q_start: _Vector, position: _Vector, quaternion: _Vector) -> dict[str, object]: ...
    @property
    def start_estimate(self) -> _Pose | None: ...
    @property
    def apex_estimate(self) -> tuple[int, npt.NDArray[np.float64], npt.NDArray[np.float64]] | None: ...
    def throw_error(self) -> dict[str, object] | None: ...

def throw_error(
    start: _PoseIn,
    apex: _PoseIn,
    desired_start: _PoseIn,
    desired_apex: _PoseIn,
    *,
    jaw_axis: _Vector | None = None,
    gravity: _Vector | None = None,
) -> dict[str, object]:
    """e_throw of seed 001, section III-C, read in the throw frame."""

def refine_residual(
    residual: tuple[float, float, float],
    error: tuple[float, float, float],
    *,
    gain: float = 0.7,
    max_translation: float = 0.05,
    max_pitch: float = 0.35,
) -> tuple[float, float, float]:
    """The residual update of the throw: residual + gain * error, clipped."""
