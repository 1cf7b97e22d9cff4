"""Type stub of the compiled module ``regrasp._native`` (checked against it in tests)."""

from collections.abc import Callable, Mapping, Sequence
from typing import ClassVar, Literal, TypedDict, final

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
    "SensorBank",
    "InHandController",
    "RapierInHandPlant",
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
    "ThreeContactGrasp",
    "FourFingerController",
    "grasp_friction_angle",
    "grasp_decompose_along",
    "dtw_symmetric1",
    "SpinHand",
    "SpinController",
    "GaitingController",
    "MjStepper",
    "TickKernel",
]

__version__: str

_Vector = Sequence[float] | npt.NDArray[np.float64]

class RegraspError(Exception):
    """Base class of every error regrasp raises for a reason of its own."""

class SingularConfiguration(RegraspError):
    """|det A| is below the finger's tolerance (eq. 12 of "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision")."""

def noop() -> None:
    """Does nothing: the floor a pyo3 call costs, for the benchmarks."""

@final
class PlanarFinger:
    """A planar 2-DoF finger with a hemispherical tip ("Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision", Fig. 3)."""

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

class _LoopConfig(TypedDict, total=False):
    """``regrasp_rtloop::LoopConfig``: sizes fixed at construction."""

    max_tasks: int
    trace_capacity: int
    measure_host_compute: bool

class _RealtimeRequest(TypedDict, total=False):
    """``regrasp_rtloop::RealtimeRequest``: what to ask the system for."""

    fifo_priority: int | None
    cpu: int | None
    lock_memory: bool

class _WallConfig(TypedDict, total=False):
    """``regrasp_rtloop::WallConfig``: settings of the wall clock."""

    spin_ns: int
    realtime: _RealtimeRequest
    strict: bool

class _TaskConfig(TypedDict, total=False):
    """``regrasp_rtloop::TaskConfig``: a task's schedule (exactly one of rate_hz and period_ns)."""

    name: str
    rate_hz: float | None
    period_ns: int | None
    offset_ns: int
    order: int
    budget_ns: int | None
    policy: Literal["record", "hold", "skip", "fault"]
    max_consecutive_overruns: int
    virtual_compute_ns: int | None

@final
class RtLoop:
    """The native loop behind ``regrasp.rtloop.Loop`` (documented there)."""

    def __new__(cls, mode: str, config: _LoopConfig, wall: _WallConfig) -> RtLoop: ...
    @property
    def mode(self) -> str: ...
    @property
    def now_ns(self) -> int: ...
    @property
    def commands(self) -> list[object]: ...
    @property
    def trace_hash(self) -> int: ...
    @property
    def fault(self) -> dict[str, object] | None: ...
    def add_task(
        self,
        config: _TaskConfig,
        callback: Callable[[int, int], object],
        virtual_compute: Callable[[int, int], int] | None = None,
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

@final
class SensorBank:
    """``width`` sampled sensor channels: saturation at ``±range``, noise given in counts
    (at the ``"signal"`` before rounding, or rounded and added to the ``"counts"``),
    quantisation half to even to ``resolution`` (one per channel), and a delay of
    ``latency_ns`` (the first sample until one is visible); numpy's arithmetic, bit for bit.
    A NaN or infinite truth or noise value is refused (ValueError naming it).
    """

    def __new__(
        cls,
        resolution: Sequence[float],
        *,
        range: float = ...,
        noise_at: Literal["counts", "signal"] = "counts",
        latency_ns: int = 0,
        capacity: int = 4,
    ) -> SensorBank: ...
    @property
    def width(self) -> int: ...
    @property
    def latency_ns(self) -> int: ...
    def sample(self, truth: _Vector, noise: _Vector | None = None) -> npt.NDArray[np.float64]: ...
    def read(self, t_ns: int, truth: _Vector, noise: _Vector | None = None) -> npt.NDArray[np.float64]: ...

@final
class MjStepper:
    """MuJoCo stepped natively (the lockstep loop's plant when given as ``RtLoop.run``'s
    ``plant``): ``mj_step``'s address, a model and its data (mujoco structs with an
    ``_address``), ``timestep_ns`` a step; ``(to - from) // timestep_ns`` steps an advance,
    or with ``steps_done`` whole steps counted from t = 0."""

    def __new__(
        cls, mj_step: int, model: object, data: object, timestep_ns: int, *, steps_done: int | None = None
    ) -> MjStepper: ...
    @property
    def physics_ns(self) -> int: ...
    @property
    def steps_done(self) -> int | None: ...
    @property
    def t_ns(self) -> int: ...

@final
class TickKernel:
    """A trial's whole control tick natively (the control task's callback in
    ``RtLoop.run``): reads ``sensed`` from ``views`` through ``bank`` (with the pre-drawn
    ``noise``), reads the ``camera`` line, ticks ``controller``, writes ``command`` through
    a delay line of ``delay_ticks``, records a row (t, phase, recorded, command, reading,
    camera, the controller's ``extra_width`` values); its stop rule: ``hold_phase`` held
    ``hold_time`` s, or ``planned_hold_ns`` after the planned apex (``refusal_grace_ns``
    after a refusal), the tick at ``last_tick_ns``, or with ``final_phase`` the first tick
    in that phase or a later one (at the latest the tick at ``last_tick_ns``). ``banks``
    (``(bank, sensed, noise)``) are read after ``bank``, their readings after its; the plant
    gets the command times ``command_gain`` (the record keeps it as computed)."""

    def __new__(
        cls,
        views: Sequence[npt.NDArray[np.float64]],
        sensed: Sequence[tuple[int, int]],
        bank: SensorBank,
        noise: npt.NDArray[np.float64] | None,
        command: Sequence[tuple[int, int]],
        delay_ticks: int,
        recorded: Sequence[tuple[int, int]],
        camera_width: int,
        capacity: int,
        controller: SpinController
        | GaitingController
        | ThrowCatchController
        | FourFingerController
        | InHandController
        | ScoopController,
        *,
        hold_phase: int | None = None,
        hold_time: float = 0.0,
        planned_hold_ns: int | None = None,
        refusal_grace_ns: int = 0,
        camera: DelayLine | None = None,
        extra_width: int = ...,
        refusal: Literal["last", "plant"] = "last",
        banks: Sequence[tuple[SensorBank, Sequence[tuple[int, int]], npt.NDArray[np.float64] | None]] = ...,
        command_gain: float = 1.0,
        final_phase: int | None = None,
        last_tick_ns: int | None = None,
        initial_command: Sequence[float] | None = None,
    ) -> TickKernel: ...
    def __call__(self, t_ns: int, period_ns: int, /) -> None: ...
    @property
    def ticks(self) -> int: ...
    def rows(self) -> npt.NDArray[np.float64]: ...
    def refusals(self) -> list[tuple[int, Exception]]: ...

def rtloop_reference_loop(
    period_ns: int, count: int, request: _RealtimeRequest
) -> tuple[npt.NDArray[np.uint64], dict[str, str]]: ...

# ----- in-hand regrasp controller ("Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision") -----

class _FingerGeometry(TypedDict, total=False):
    """``regrasp_kinematics::FingerGeometry``: a planar finger (all but singular_tolerance required)."""

    l1: float
    l2: float
    tip_radius: float
    base_offset: float
    side: Literal["left", "right"]
    singular_tolerance: float

class _ServoGains(TypedDict, total=False):
    """``regrasp_control::ServoGains``: the joint servo's gains and limits."""

    kp: float
    kd: float
    torque_limit: float
    speed_limit: float
    accel_limit: float

class _InHandEstimatorConfig(TypedDict, total=False):
    """``regrasp_control::strategies::inhand::EstimatorConfig`` (radians, seconds)."""

    camera_angle_std: float
    rolling_rate_std: float
    rolling_accel_psd: float
    free_accel_psd: float
    free_spin_friction: float
    release_rate_retained: float
    release_rate_spread: float
    initial_angle_std: float
    max_angle_std: float
    catch_with_friction: bool

class _InHandConfig(TypedDict, total=False):
    """``regrasp_control::strategies::inhand::InHandConfig`` (radians, metres, ns); every
    field but ``object_size`` defaults to ``InHandController.defaults``'s."""

    left: _FingerGeometry
    right: _FingerGeometry
    object_size: float
    omega: float
    extrapolate_vision: bool
    rotate_speed: float
    release_theta_f: float
    release_left: list[float] | tuple[float, float]
    release_right_theta1: float
    catch_theta_obj: float
    catch_trigger: Literal["angle", "predicted"]
    catch_earliest_theta: float
    catch_arrival_theta: float
    catch_lead_time: float
    release_time_constant: float
    catch_speed: float
    catch_squeeze: float
    squeeze: float
    hold_speed: float
    grasp_duration_ns: int
    servo: _ServoGains
    velocity_filter_hz: float
    delay_compensation_ns: int
    period_ns: int
    max_camera_age_ns: int
    max_joint_rate: float
    belief: Literal["camera", "estimator"]
    estimator: _InHandEstimatorConfig

_InHandPhase = Literal["grasping", "rotating", "releasing", "catching", "holding", "fault"]

class _InHandDiagnostics(TypedDict):
    singular_ticks: int
    unreachable_ticks: int
    blind_ticks: int
    stale_ticks: int
    phase_start_ns: dict[_InHandPhase, int]
    release_theta_obj: float
    implausible_readings: int
    frames_out_of_history: int
    uncertain_ticks: int

@final
class InHandController:
    """The in-hand regrasp controller (rotate, release, catch), in Rust."""

    PHASES: ClassVar[list[str]]
    def __new__(cls, config: _InHandConfig) -> InHandController: ...
    @classmethod
    def defaults(cls, object_size: float) -> _InHandConfig: ...
    @classmethod
    def paper(cls, object_size: float) -> _InHandConfig:
        """The paper's own configuration (`defaults` is the realistic loop's refit of it)."""
    def config(self) -> _InHandConfig: ...
    def reset(self, t_ns: int, q: _Vector) -> None: ...
    def update(
        self, t_ns: int, joints: _Vector, camera: tuple[int, float, float, float] | None = None
    ) -> npt.NDArray[np.float64]: ...
    @property
    def phase(self) -> _InHandPhase: ...
    @property
    def phase_index(self) -> int: ...
    @property
    def reference(self) -> npt.NDArray[np.float64]: ...
    @property
    def theta_obj(self) -> float: ...
    def diagnostics(self) -> _InHandDiagnostics: ...

@final
class RapierInHandPlant:
    """The in-hand scene in rapier3d (f64, enhanced determinism): two 2-DoF fingers and a cube on a table."""

    def __new__(
        cls,
        cube_size: float,
        cube_mass: float,
        *,
        table_friction: float = 0.07,
        tip_friction: float = 1.0,
        armature: float = 2e-4,
        torque_limit: float = 2.0,
        substep_ns: int = 100_000,
    ) -> RapierInHandPlant: ...
    def place(self, cube_xy: _Vector, cube_theta: float, grasp_x: float, t_ns: int = 0) -> npt.NDArray[np.float64]: ...
    def set_torque(self, torque: _Vector) -> None: ...
    def advance(self, t_ns: int) -> None: ...
    @property
    def t_ns(self) -> int: ...
    def joint_positions(self) -> npt.NDArray[np.float64]: ...
    def joint_velocities(self) -> npt.NDArray[np.float64]: ...
    def cube_pose(self) -> tuple[float, float, float, float]: ...
    def cube_velocity(self) -> npt.NDArray[np.float64]: ...
    def finger_forces_pair(self) -> tuple[float, float]: ...
    def tip_contact_points(self) -> dict[str, npt.NDArray[np.float64] | None]: ...

# ---- serial chains, dynamics and computed torque ("Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic System") ----------------------------

MAX_DOF: int

_Matrix = Sequence[Sequence[float]] | npt.NDArray[np.float64]

class IkNotConverged(RegraspError):
    """Damped-least-squares IK stopped above its tolerance."""

@final
class SerialChain:
    """A serial chain of hinge and slide joints from an MJCF body tree, with its inertial
    parameters; see :mod:`regrasp.models`."""

    @staticmethod
    def from_mjcf(tree: Mapping[str, object], base_body: str, tip_site: str) -> SerialChain: ...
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
    """The computed-torque law (eq. 2 of "Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic System") with torque limits."""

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

# ----- high-speed scooping ("High-Speed Scooping through Dynamic Manipulation: Model and Practice") ---------------------------------------------------

class UnreachableTask(ValueError):
    """A scoop the gripper cannot assume; args = (message, name, value, min, max)."""

@final
class FiveBarDigit:
    """One digit of the scoop gripper: a coaxial five-bar of four equal links with a
    rigid fingertip ("High-Speed Scooping through Dynamic Manipulation: Model and Practice"). Planar (x, z); a link at angle theta points along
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

class _DigitGeometry(TypedDict):
    """``regrasp_control::strategies::scoop::DigitGeometry`` (m), given whole."""

    base_x: float
    base_z: float
    link: float
    tip_length: float

class _CascadeGains(TypedDict):
    """Position gains (1/s) of a digit pair, given whole."""

    finger: float
    thumb: float

class _ScoopConfig(TypedDict, total=False):
    """``regrasp_control::strategies::scoop::ScoopConfig`` (SI units, radians); every field
    defaults to ``ScoopPlan.defaults()``."""

    thumb: _DigitGeometry
    finger: _DigitGeometry
    spread_min: float
    spread_max: float
    joint_min: float
    joint_max: float
    card_width: float
    card_thickness: float
    alpha: float
    d: float
    strike_gap: float
    thumb_proximal_angle: float
    finger_clearance: float
    thumb_goal_overshoot: float
    thumb_goal_lift: float
    finger_goal_press: float
    single_digit: bool
    finger_park: list[float] | tuple[float, float]
    velocity_gain: float
    approach_gains: _CascadeGains
    strike_gains: _CascadeGains
    torque_limit: float
    max_stiffness_rate: float
    max_damping_rate: float
    velocity_time_constant: float
    deviation_threshold: float
    effort_threshold: float
    debounce: int
    approach_speed: float
    stop_deceleration: float
    close_time: float
    lift_speed: float
    lift_acceleration: float
    lift_height: float
    hold_time: float
    approach_timeout: float

@final
class ScoopPlan:
    """A validated scoop ("High-Speed Scooping through Dynamic Manipulation: Model and
    Practice"): approach and goal configurations from a config mapping."""

    def __new__(cls, config: _ScoopConfig | None = None) -> ScoopPlan: ...
    @classmethod
    def defaults(cls) -> _ScoopConfig: ...
    def approach(self) -> npt.NDArray[np.float64]: ...
    def goal(self) -> npt.NDArray[np.float64]: ...
    def thumb_touchdown(self) -> npt.NDArray[np.float64]: ...
    def finger_touchdown(self) -> npt.NDArray[np.float64]: ...
    def thumb(self) -> FiveBarDigit: ...
    def finger(self) -> FiveBarDigit: ...
    def alpha_range(self) -> tuple[float, float]: ...
    def d_range(self) -> tuple[float, float]: ...
    def config(self) -> _ScoopConfig: ...

@final
class ScoopController:
    """The scoop phase machine: update(t_ns, encoders) once per tick."""

    def __new__(cls, plan: ScoopPlan) -> ScoopController: ...
    def reset(self) -> None: ...
    def update(self, t_ns: int, encoders: _Vector) -> tuple[npt.NDArray[np.float64], float, float, str]: ...
    @property
    def phase(self) -> str: ...
    @property
    def collision(self) -> tuple[float, int, str, float, float] | None: ...
    def gains(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def velocity_estimate(self) -> npt.NDArray[np.float64]: ...
    @property
    def plan(self) -> ScoopPlan: ...

# ---- throw and catch ("Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic System") ------------------------------------------------------

_Pose = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]
"""``(position (3,), quaternion (4,) w x y z)``."""
_PoseIn = tuple[_Vector, _Vector]

class PlanInfeasible(RegraspError):
    """Algorithm 1 cannot plan this throw on this arm: out of reach, through a
    singularity, or beyond its motors' rates or torques."""

class _GraspChange(TypedDict, total=False):
    dx: float
    dz: float
    pitch: float

class _ThrowResidual(TypedDict, total=False):
    x: float
    z: float
    pitch: float

class _RefinementOptions(TypedDict, total=False):
    gain: float
    max_translation: float
    max_pitch: float

class _ThrowCatchConfig(TypedDict, total=False):
    """``regrasp_control::strategies::throwcatch::ThrowCatchConfig`` (SI units, radians);
    every field defaults to ``ThrowCatchController.defaults()``; kp, kd and torque_limit
    have one entry per joint of the model."""

    release_position: list[float] | tuple[float, float, float]
    vertical_speed: float
    throw_duration: float
    grasp_change: _GraspChange
    residual: _ThrowResidual
    refinement: _RefinementOptions
    kp: list[float]
    kd: list[float]
    torque_limit: list[float]
    torque_margin: float
    max_joint_speed: float
    singular_threshold: float
    open_lead: float
    close_lead: float
    grip_closed: float
    grip_open: float
    observe_time: float
    start_frames: int
    samples_per_tick: int
    period_ns: int

_ThrowCatchPhase = Literal["observing", "planning", "throwing", "catching", "holding", "fault"]

class _ThrowCatchDiagnostics(TypedDict):
    phase_start_ns: dict[_ThrowCatchPhase, int]
    throw_start_ns: int
    release_ns: int
    apex_ns: int
    open_command_ns: int
    close_command_ns: int
    frames_seen: int
    start_frames_used: int
    saturated_ticks: int
    max_tracking_error: npt.NDArray[np.float64]

@final
class ThrowCatchController:
    """The throw-and-catch controller ("Dynamic Regrasping with Asynchronous Vision Feedback
    using a Minimalist Robotic System": observe, plan, throw, catch, hold), in Rust."""

    PHASES: ClassVar[list[str]]
    def __new__(cls, model: SerialChain, config: _ThrowCatchConfig | None = None) -> ThrowCatchController: ...
    @classmethod
    def defaults(cls) -> _ThrowCatchConfig: ...
    def config(self) -> _ThrowCatchConfig: ...
    def reset(self, t_ns: int, q: _Vector) -> None: ...
    def update(
        self, t_ns: int, q: _Vector, qd: _Vector, camera: tuple[int, _Vector, _Vector] | None = None
    ) -> tuple[npt.NDArray[np.float64], float]: ...
    @property
    def phase(self) -> _ThrowCatchPhase: ...
    @property
    def phase_index(self) -> int: ...
    @property
    def reference(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    def diagnostics(self) -> _ThrowCatchDiagnostics: ...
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
    """e_throw of the throw-and-catch paper (section III-C), read in the throw frame."""

def refine_residual(
    residual: tuple[float, float, float],
    error: tuple[float, float, float],
    *,
    gain: float = 0.7,
    max_translation: float = 0.05,
    max_pitch: float = 0.35,
) -> tuple[float, float, float]:
    """The residual update of the throw: residual + gain * error, clipped."""

# ---- four-finger regrasp ("Regrasping Control by Multi-fingered Robot Hand") -------------

@final
class ThreeContactGrasp:
    """Three point contacts (positions (3, 3), m, from the object's origin): the grasp
    map J_o, the grasping basis B_g and the manipulating forces of eqs. 4-15."""

    def __new__(cls, points: _Matrix) -> ThreeContactGrasp: ...
    def grasp_map(self) -> npt.NDArray[np.float64]: ...
    def grasping_basis(self) -> npt.NDArray[np.float64]: ...
    def manipulating_forces(self, weights: _Vector, wrench: _Vector) -> npt.NDArray[np.float64]: ...
    def decompose(
        self, weights: _Vector, forces: _Vector
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...

def grasp_friction_angle(force: _Vector, normal: _Vector) -> float: ...
def grasp_decompose_along(force: _Vector, directions: _Matrix) -> npt.NDArray[np.float64]: ...

class _FourFingerConfig(TypedDict, total=False):
    object_mass: float
    object_inertia: Sequence[float]
    object_radius: float
    object_axis: Sequence[float]
    object_position: Sequence[float]
    object_quat: Sequence[float]
    friction: float
    tip_radius: float
    gravity: Sequence[float]
    tip_mass: float
    kp: float
    ki: float
    kd: float
    kf: float
    grasp_force: float
    joint_kp: float
    joint_kd: float
    torque_limit: float
    velocity_time_constant: float
    approach_time: float
    approach_force: float
    approach_damping: float
    instantaneous_approach: bool
    contact_force_threshold: float
    initial_fingers: Sequence[int]
    final_fingers: Sequence[int]
    mode: Literal["hold", "instantaneous", "smooth"]
    t0: float
    tf: float
    switch_time: float
    lift_height: float
    lift_direction: Sequence[float]
    lift_start: float
    lift_duration: float

class _FourFingerLast(TypedDict):
    phase: str
    object_position: npt.NDArray[np.float64]
    object_rotation: npt.NDArray[np.float64]
    reference: npt.NDArray[np.float64]
    measured: npt.NDArray[np.float64]
    tip_force: npt.NDArray[np.float64]
    measured_push: npt.NDArray[np.float64]

@final
class FourFingerController:
    """The four-finger grasp and regrasp controller: a config mapping and the hand's four
    SerialChains (thumb 4 joints, index, middle, ring 3)."""

    PHASES: ClassVar[list[str]]
    MANIPULATING_WEIGHTS: ClassVar[list[float]]
    def __new__(
        cls, config: _FourFingerConfig | Mapping[str, object], chains: Sequence[SerialChain]
    ) -> FourFingerController: ...
    @classmethod
    def defaults(cls) -> _FourFingerConfig: ...
    def config(self) -> _FourFingerConfig: ...
    def reset(self, t_ns: int, joints: _Vector, tip_forces: _Matrix) -> None: ...
    def update(self, t_ns: int, joints: _Vector, tip_forces: _Matrix) -> npt.NDArray[np.float64]: ...
    def last(self) -> _FourFingerLast | None: ...
    def grasping_parameters(self) -> npt.NDArray[np.float64] | None:
        """The last tick's reference then measured grasping parameters, (12,)."""
    @property
    def phase(self) -> str: ...

# ---- disk spin ("Nonprehensile Manipulation for Rapid Object Spinning via Multisensory Learning from Demonstration") ----

def dtw_symmetric1(a: _Vector | npt.ArrayLike, b: _Vector | npt.ArrayLike) -> tuple[float, npt.NDArray[np.int64]]:
    """DTW of series (n,) or (n, width) with the symmetric1 step pattern: (distance, path (L, 2))."""

class _HandGeometry(TypedDict):
    l1: float
    l2: float
    tip_radius: float
    base_offset: float
    disk_x: float
    disk_radius: float

@final
class SpinHand:
    """The two fingers over the disk: tip centres, J(theta), eq. 9's J^T F."""

    def __new__(cls, geometry: _HandGeometry | None = None) -> SpinHand: ...
    @classmethod
    def defaults(cls) -> _HandGeometry: ...
    def geometry(self) -> _HandGeometry: ...
    def tip_centers(self, q: _Vector) -> npt.NDArray[np.float64]: ...
    def jacobian(self, q: _Vector) -> npt.NDArray[np.float64]: ...
    def feedforward(self, q: _Vector, tangential: _Vector, normal: float) -> npt.NDArray[np.float64]: ...
    def clockwise_tangent(self, index: int, tip: _Vector) -> npt.NDArray[np.float64]: ...
    def pose(self, radius: float, beta: float) -> npt.NDArray[np.float64]: ...
    @property
    def contact_radius(self) -> float: ...

_SpinFrame = tuple[int, float]
"""``(exposure t_ns, disk angle rad)``."""

@final
class SpinController:
    """The learned spin: eq. 9 over the learned profile, the catch of eq. 10."""

    PHASES: ClassVar[list[str]]
    def __new__(cls, config: Mapping[str, object]) -> SpinController: ...
    @classmethod
    def defaults(cls) -> dict[str, object]: ...
    def config(self) -> dict[str, object]: ...
    def update(
        self, t_ns: int, joints: _Vector, camera: _SpinFrame | None = None
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    @property
    def phase(self) -> str: ...
    @property
    def phase_index(self) -> int: ...
    def poses(self) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    @property
    def catch_time(self) -> float | None: ...
    @property
    def rotation(self) -> float | None: ...
    @property
    def rate(self) -> float | None: ...
    @property
    def profile_duration(self) -> float: ...

@final
class GaitingController:
    """Finger gaiting: turns of at most max_step with regrasps between them."""

    PHASES: ClassVar[list[str]]
    def __new__(cls, config: Mapping[str, object] | None = None) -> GaitingController: ...
    @classmethod
    def defaults(cls) -> dict[str, object]: ...
    def update(
        self, t_ns: int, joints: _Vector, camera: _SpinFrame | None = None
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
    @property
    def phase(self) -> str: ...
    @property
    def phase_index(self) -> int: ...
    @property
    def steps(self) -> int: ...
