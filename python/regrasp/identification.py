"""Identification of the arm's dynamic parameters from excitation data, as on a real robot.

The controller's model of the arm (H̃, C̃, g̃ of "Dynamic Regrasping with Asynchronous
Vision Feedback using a Minimalist Robotic System", eq. 2) is not the simulator's: it is
fitted, by least squares, to what the robot measures while it tracks an exciting
trajectory:

1. :func:`excitation_trajectory`: a sum of sines per joint (Swevers et al. 1997), within
   the joint ranges, seeded.
2. :func:`track`: the closed loop on the plant. The law sees only :class:`JointEncoders`
   readings (quantised like the arm's Dynamixel servos, one sample late); the commanded
   torques are logged, as a real robot logs its motor currents.
3. :func:`estimate_derivatives`: offline, zero-phase Savitzky-Golay smoothing and
   differentiation of the logged positions (and the same filter on the torques).
4. :func:`identify`: the regressor ``Y(q, qd, qdd)`` of the chain (linear in 13
   parameters per link: mass, first moment, inertia, armature, damping, Coulomb
   friction) stacked over the samples, fitted by least squares with a small ridge
   towards a prior model (the "CAD" model, :func:`perturbed_prior`), which fixes the
   parameters the data cannot see.
5. :func:`identification_error`: how far the identified model is from the truth (the
   judge's view): relative errors of the torques on fresh data, of H and of g.

MuJoCo models ``frictionloss`` as a constraint and the chain as smoothed Coulomb friction,
encoder quantisation and filtering blur the data, and the gripper's fingers are lumped
into the last link: the identified model differs from the truth, as it would on hardware.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from regrasp.models import ComputedTorque, SerialChain
from regrasp.plants.vx300s import TORQUE_LIMITS, Vx300s
from regrasp.sensors.encoders import Encoder

__all__ = [
    "ExcitationData",
    "IdentificationError",
    "IdentificationResult",
    "JointEncoders",
    "JointTrajectory",
    "TrackingResult",
    "estimate_derivatives",
    "excitation_trajectory",
    "identification_error",
    "identify",
    "identify_on_plant",
    "perturbed_prior",
    "track",
]

Array = npt.NDArray[np.float64]

#: Dynamixel XM540 position resolution: 4096 ticks per turn (rad).
DYNAMIXEL_POSITION_RESOLUTION = 2.0 * np.pi / 4096.0
#: Dynamixel velocity unit: 0.229 rev/min (rad/s).
DYNAMIXEL_VELOCITY_RESOLUTION = 0.229 * 2.0 * np.pi / 60.0
#: The interval of :class:`JointEncoders` reads on the delay line's clock (any period
#: would do: the delay is a whole number of reads).
_READ_PERIOD_NS = 1_000_000


@dataclass(frozen=True)
class JointTrajectory:
    """Desired joint positions, velocities and accelerations sampled at times ``t``
    (arrays of shape (len(t), dof))."""

    t: Array
    q: Array
    qd: Array
    qdd: Array


@dataclass
class JointEncoders:
    """Joint encoders of the arm: positions and velocities quantised to the servo's
    resolution, with noise of `noise_std` ticks on the signal, delivered `delay_steps`
    control periods late: two banks of :class:`regrasp.sensors.encoders.Encoder` on one
    noise stream (position first, then velocity, every read). ``read`` takes the ground
    truth once per control period and returns what the controller gets."""

    position_resolution: float = DYNAMIXEL_POSITION_RESOLUTION
    velocity_resolution: float = DYNAMIXEL_VELOCITY_RESOLUTION
    noise_std: float = 0.5
    delay_steps: int = 1
    seed: int = 0
    _banks: tuple[Encoder, Encoder] | None = field(default=None, repr=False)
    _rng: np.random.Generator | None = field(default=None, repr=False)
    _reads: int = field(default=0, repr=False)

    def reset(self) -> None:
        self._banks = None
        self._rng = np.random.default_rng(self.seed)
        self._reads = 0

    def read(self, q: Array, qd: Array) -> tuple[Array, Array]:
        if self._rng is None:
            self.reset()
        assert self._rng is not None
        if self._banks is None:
            self._banks = (self._bank(self.position_resolution, len(q)), self._bank(self.velocity_resolution, len(qd)))
        # Reads are one control period apart; the delay line counts them in periods.
        t_ns = self._reads * _READ_PERIOD_NS
        self._reads += 1
        return self._banks[0].read(t_ns, q), self._banks[1].read(t_ns, qd)

    def _bank(self, resolution: float, width: int) -> Encoder:
        return Encoder(
            resolution,
            width,
            noise_std=self.noise_std,
            noise_at="signal",
            latency_ns=self.delay_steps * _READ_PERIOD_NS,
            capacity=self.delay_steps + 2,
            rng=self._rng,
        )


def excitation_trajectory(
    chain: SerialChain,
    center: npt.ArrayLike,
    *,
    duration: float = 20.0,
    dt: float = 0.001,
    base_frequency: float = 0.1,
    harmonics: int = 5,
    amplitude: float = 0.6,
    max_speed: float = 2.5,
    min_tip_height: float = 0.12,
    seed: int = 0,
) -> JointTrajectory:
    """A periodic sum of `harmonics` sines per joint around `center` (rad), random phases
    and weights from `seed`, scaled to at most `amplitude` rad of excursion and
    `max_speed` rad/s, and kept 0.1 rad inside the joint ranges.

    Contacts would corrupt the data, so the tip must stay `min_tip_height` (m) above the
    world's z = 0 (the floor): a trajectory that dips lower raises ValueError."""
    rng = np.random.default_rng(seed)
    c = np.asarray(center, dtype=float)
    n = chain.dof
    t = np.arange(0.0, duration, dt)
    k = np.arange(1, harmonics + 1)
    w = 2.0 * np.pi * base_frequency * k  # (h,)
    weights = rng.uniform(0.3, 1.0, (n, harmonics)) / k
    phases = rng.uniform(0.0, 2.0 * np.pi, (n, harmonics))
    arg = w[None, None, :] * t[:, None, None] + phases[None]  # (T, n, h)
    shape = np.einsum("tnh,nh->tn", np.sin(arg), weights)
    speed = np.einsum("tnh,nh->tn", np.cos(arg), weights * w)
    lo, hi = chain.joint_ranges[:, 0] + 0.1, chain.joint_ranges[:, 1] - 0.1
    room = np.minimum(np.minimum(c - lo, hi - c), amplitude)
    if np.any(room <= 0):
        raise ValueError(f"center must lie 0.1 rad inside the joint ranges, got {c.tolist()}")
    scale = np.minimum(room / np.abs(shape).max(axis=0), max_speed / np.abs(speed).max(axis=0))
    q = c + shape * scale
    qd = speed * scale
    qdd = -np.einsum("tnh,nh->tn", np.sin(arg), weights * w**2) * scale
    lowest = min(float(chain.forward_kinematics(qi)[0][2]) for qi in q[:: max(1, int(0.02 / dt))])
    if lowest < min_tip_height:
        raise ValueError(
            f"the excitation trajectory takes the tip down to z = {lowest:.3f} m, below min_tip_height = "
            f"{min_tip_height} m: raise center or lower amplitude"
        )
    return JointTrajectory(t, q, qd, qdd)


@dataclass(frozen=True)
class TrackingResult:
    """What a closed-loop run logged: the controller's view (encoder readings ``q_meas``,
    ``qd_meas`` and its commanded ``torque``) and the ground truth ``q_true``/``qd_true``
    (for judging only), each of shape (len(t), dof); ``saturated`` counts clipped
    torques per joint."""

    t: Array
    q_meas: Array
    qd_meas: Array
    torque: Array
    q_true: Array
    qd_true: Array
    saturated: npt.NDArray[np.int64]

    def max_error(self, reference: JointTrajectory) -> Array:
        """Largest |q_des - q_true| per joint (rad)."""
        error: Array = np.abs(reference.q - self.q_true).max(axis=0)
        return error


def track(plant: Vx300s, law: ComputedTorque, reference: JointTrajectory, encoders: JointEncoders) -> TrackingResult:
    """Run `law` on `plant` along `reference`, one control tick per physics step, the
    law fed with encoder readings only. The plant starts at rest at the reference's
    first position."""
    if not np.isclose(plant.timestep, reference.t[1] - reference.t[0]):
        raise ValueError(
            f"reference must be sampled at the plant's timestep {plant.timestep} s, got {reference.t[1] - reference.t[0]} s"
        )
    plant.reset(reference.q[0])
    encoders.reset()
    steps, n = reference.q.shape
    q_meas, qd_meas, torque = np.empty((steps, n)), np.empty((steps, n)), np.empty((steps, n))
    q_true, qd_true = np.empty((steps, n)), np.empty((steps, n))
    saturated = np.zeros(n, dtype=np.int64)
    for i in range(steps):
        truth = plant.arm_state()
        q_true[i], qd_true[i] = truth.q, truth.qd
        q_meas[i], qd_meas[i] = encoders.read(truth.q, truth.qd)
        tau, _, sat = law.command(q_meas[i], qd_meas[i], reference.q[i], reference.qd[i], reference.qdd[i])
        saturated += sat
        torque[i] = tau
        plant.step(tau)
    return TrackingResult(reference.t, q_meas, qd_meas, torque, q_true, qd_true, saturated)


def _savgol_coefficients(half_window: int, order: int, dt: float) -> Array:
    """Savitzky-Golay convolution kernels (3, 2m+1) for the value, first and second
    derivative at the window's centre."""
    x = np.arange(-half_window, half_window + 1) * dt
    vander = np.vander(x, order + 1, increasing=True)
    pinv = np.linalg.pinv(vander)  # rows: polynomial coefficients
    return np.stack([pinv[0], pinv[1], 2.0 * pinv[2]])


def estimate_derivatives(
    q: Array, dt: float, *, half_window: int = 60, order: int = 3, also: Array | None = None
) -> tuple[Array, Array, Array, Array | None, slice]:
    """Zero-phase Savitzky-Golay estimates of q, qd, qdd from sampled positions `q`
    (T, n), and the same smoothing applied to `also` (the torques, so that both share
    one delay-free filter). Returns ``(q, qd, qdd, also, valid)`` where ``valid`` is the
    slice of samples with a full window."""
    kernels = _savgol_coefficients(half_window, order, dt)

    def filt(x: Array, k: Array) -> Array:
        # correlate each column with the kernel ("valid" part only).
        return np.stack([np.correlate(x[:, j], k, mode="valid") for j in range(x.shape[1])], axis=1)

    qs, qds, qdds = (filt(q, kernels[i]) for i in range(3))
    also_s = filt(also, kernels[0]) if also is not None else None
    return qs, qds, qdds, also_s, slice(half_window, q.shape[0] - half_window)


@dataclass(frozen=True)
class ExcitationData:
    """Samples for identification: positions, velocities, accelerations and the motor
    torques, each (N, dof), from the robot's own measurements."""

    q: Array
    qd: Array
    qdd: Array
    torque: Array

    @classmethod
    def from_tracking(cls, run: TrackingResult, *, decimate: int = 5, half_window: int = 60) -> ExcitationData:
        """Filtered and differentiated encoder positions and commanded torques of `run`
        (every `decimate`-th sample)."""
        dt = float(run.t[1] - run.t[0])
        q, qd, qdd, tau, _ = estimate_derivatives(run.q_meas, dt, half_window=half_window, also=run.torque)
        assert tau is not None
        return cls(q[::decimate], qd[::decimate], qdd[::decimate], tau[::decimate])


def perturbed_prior(chain: SerialChain, *, relative_error: float = 0.2, seed: int = 0) -> SerialChain:
    """A "CAD" model of `chain`: every link's mass and inertia scaled by an independent
    factor within ±`relative_error`, its centre of mass moved by up to 1 cm, and no
    armature, damping or friction (unknown before identification)."""
    rng = np.random.default_rng(seed)
    p = chain.parameters.reshape(chain.dof, 13).copy()
    for row in p:
        m = row[0]
        com = row[1:4] / m if m > 0 else np.zeros(3)
        # Scale the inertia about the centre of mass, then move it (parallel axis), so
        # that the prior stays a physically consistent rigid body.
        i_o = _symmetric(row[4:10])
        i_c = i_o - m * _parallel_axis(com)
        scale = 1.0 + rng.uniform(-relative_error, relative_error)
        m_new, com_new = m * scale, com + rng.uniform(-0.01, 0.01, 3)
        i_new = i_c * scale + m_new * _parallel_axis(com_new)
        row[0] = m_new
        row[1:4] = m_new * com_new
        row[4:10] = [i_new[0, 0], i_new[1, 1], i_new[2, 2], i_new[0, 1], i_new[0, 2], i_new[1, 2]]
        row[10:13] = 0.0
    return chain.with_parameters(p.ravel())


def _symmetric(v: Array) -> Array:
    """The inertia matrix of ``[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]``."""
    return np.array([[v[0], v[3], v[4]], [v[3], v[1], v[5]], [v[4], v[5], v[2]]])


def _parallel_axis(c: Array) -> Array:
    """``[c]^T [c]``: the inertia of a unit point mass at `c` about the origin."""
    return float(c @ c) * np.eye(3) - np.outer(c, c)


@dataclass(frozen=True)
class IdentificationResult:
    """The identified model and how well it fits its own data.

    model:        the chain with the identified parameters (the controller's H̃, C̃, g̃).
    parameters:   the identified parameter vector (13 dof,), ``model.parameter_names``.
    prior:        the prior's parameters.
    linear_parameters: the unconstrained linear least-squares solution (equal to
                  ``parameters`` when the fit was not asked to be physically consistent).
    residual_rms: RMS of the fit's torque residual per joint (N m).
    linear_residual_rms: the same for ``linear_parameters``.
    rank:         numerical rank of the stacked regressor (how many parameter
                  combinations the data determines; the ridge fixes the rest).
    samples:      number of samples used.
    """

    model: SerialChain
    parameters: Array
    prior: Array
    linear_parameters: Array
    residual_rms: Array
    linear_residual_rms: Array
    rank: int
    samples: int


def identify(
    prior: SerialChain, data: ExcitationData, *, ridge: float = 1e-4, physically_consistent: bool = True
) -> IdentificationResult:
    """Least-squares fit of the chain's dynamic parameters to `data`.

    Minimises ``sum_j ||(Y p - tau)_j||^2 / s_j^2 + ridge * N * ||D (p - p_prior)||^2``,
    the joint rows weighted by the torque spread ``s_j`` of each joint, and ``D``
    normalising each parameter by its typical size, so that the data decides what it
    determines and the prior the rest.

    The linear least-squares solution can be physically inconsistent (a link with an
    inertia no mass distribution has, a negative armature), which can make H̃ indefinite
    somewhere in the workspace. With `physically_consistent` (the default) the same
    objective is then minimised over consistent parameters only: each link's 4x4
    pseudo-inertia in log-Cholesky form and squared joint parameters (Wensing, Kim and
    Slotine 2017; Rucker and Wensing 2022), by Levenberg-Marquardt
    (scipy.optimize.least_squares) from the projected linear solution, so that H̃ is positive definite everywhere.
    """
    n = prior.dof
    samples = data.q.shape[0]
    rows = np.empty((samples * n, 13 * n))
    for i in range(samples):
        rows[i * n : (i + 1) * n] = prior.regressor(data.q[i], data.qd[i], data.qdd[i])
    tau = data.torque.reshape(-1)
    spread = np.maximum(data.torque.std(axis=0), 1e-3)
    w = np.tile(1.0 / spread, samples)
    a = rows * w[:, None]
    b = tau * w
    p0 = prior.parameters
    # Typical size per parameter kind: mass, first moment, inertia, armature, damping, friction.
    size = np.tile(np.array([1.0, 0.1, 0.1, 0.1] + [0.01] * 6 + [0.01, 1.0, 0.1]), n)
    d = np.sqrt(ridge * samples) / size
    a_aug = np.vstack([a, np.diag(d)])
    b_aug = np.concatenate([b, d * p0])
    linear, *_ = np.linalg.lstsq(a_aug, b_aug, rcond=None)
    rank = int(np.linalg.matrix_rank(a, tol=1e-8 * np.linalg.norm(a, 2)))
    p = _consistent_fit(a_aug.T @ a_aug, a_aug.T @ b_aug, linear, n) if physically_consistent else linear
    residual = (rows @ p - tau).reshape(samples, n)
    linear_residual = (rows @ linear - tau).reshape(samples, n)
    return IdentificationResult(
        model=prior.with_parameters(p),
        parameters=p,
        prior=p0,
        linear_parameters=linear,
        residual_rms=np.sqrt((residual**2).mean(axis=0)),
        linear_residual_rms=np.sqrt((linear_residual**2).mean(axis=0)),
        rank=rank,
        samples=samples,
    )


def _pseudo_inertia(v: Array) -> Array:
    """The 4x4 pseudo-inertia [[Σ, h], [hᵀ, m]], Σ = tr(I)/2 1 - I, of one link's ten
    inertial parameters; the link is physically consistent iff it is positive definite."""
    i_o = _symmetric(v[4:10])
    j = np.zeros((4, 4))
    j[:3, :3] = 0.5 * np.trace(i_o) * np.eye(3) - i_o
    j[:3, 3] = j[3, :3] = v[1:4]
    j[3, 3] = v[0]
    return j


def _from_pseudo_inertia(j: Array) -> Array:
    sigma = j[:3, :3]
    i_o = np.trace(sigma) * np.eye(3) - sigma
    return np.array([j[3, 3], *j[:3, 3], i_o[0, 0], i_o[1, 1], i_o[2, 2], i_o[0, 1], i_o[0, 2], i_o[1, 2]])


_UPPER = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
_EXCHANGE = np.eye(4)[::-1]


def _link_from_theta(theta: Array) -> Array:
    """Ten inertial parameters of J = U Uᵀ, U upper triangular with diagonal exp(theta[:4])."""
    u = np.diag(np.exp(theta[:4]))
    for k, (r, c) in enumerate(_UPPER):
        u[r, c] = theta[4 + k]
    return _from_pseudo_inertia(u @ u.T)


def _theta_from_link(v: Array, floor: float = 1e-9) -> Array:
    """The log-Cholesky coordinates of the consistent link nearest to `v` (eigenvalues of
    its pseudo-inertia clipped to `floor`)."""
    vals, vecs = np.linalg.eigh(_pseudo_inertia(v))
    j = (vecs * np.maximum(vals, floor)) @ vecs.T
    lower = np.linalg.cholesky(_EXCHANGE @ j @ _EXCHANGE)
    u = _EXCHANGE @ lower @ _EXCHANGE  # upper triangular, J = U Uᵀ
    return np.concatenate([np.log(np.diag(u)), [u[r, c] for r, c in _UPPER]])


def _link_params(t: Array) -> Array:
    """One link's 13 parameters from its 13 coordinates (10 log-Cholesky, 3 square roots)."""
    return np.concatenate([_link_from_theta(t[:10]), t[10:] ** 2])


def _params_from_theta(theta: Array, n: int) -> Array:
    return np.concatenate([_link_params(theta[13 * i : 13 * (i + 1)]) for i in range(n)])


def _theta_start(start: Array, n: int) -> Array:
    """Coordinates θ of the consistent parameters nearest to ``start`` (each link's
    pseudo-inertia projected, its joint parameters' square roots)."""
    return np.concatenate(
        [
            np.concatenate(
                [
                    _theta_from_link(start[13 * i : 13 * i + 10]),
                    np.sqrt(np.maximum(start[13 * i + 10 : 13 * (i + 1)], 1e-8)),
                ]
            )
            for i in range(n)
        ]
    )


def _params_jacobian(theta: Array, n: int, h: float = 1e-7) -> Array:
    """dπ/dθ by central differences; block diagonal, one 13 x 13 block per link."""
    eye = np.eye(13)
    jac = np.zeros((13 * n, 13 * n))
    for i in range(n):
        t = theta[13 * i : 13 * (i + 1)]
        for k in range(13):
            jac[13 * i : 13 * (i + 1), 13 * i + k] = (_link_params(t + h * eye[k]) - _link_params(t - h * eye[k])) / (
                2 * h
            )
    return jac


#: Residual evaluations of the consistent fit: beyond ~200 the cost gains under 1e-5 of
#: itself on the throw-and-catch identification (benches/identification_lm.py).
CONSISTENT_FIT_EVALUATIONS = 200


def _consistent_fit(
    normal: Array, rhs: Array, start: Array, n: int, max_evaluations: int = CONSISTENT_FIT_EVALUATIONS
) -> Array:
    """Minimise ½ pᵀ normal p - rhsᵀ p over consistent p = π(θ). With normal = L Lᵀ
    (positive definite: the ridge) this is ½ ||Lᵀ π(θ) - L⁻¹ rhs||² up to a constant, a
    nonlinear least-squares problem in θ, solved by scipy.optimize.least_squares with
    MINPACK's Levenberg-Marquardt from the projected linear solution ``start``. The
    tolerances are tight because θ holds logarithms of tiny eigenvalues (a relative step
    test would stop at once); the evaluation budget bounds the time."""
    from scipy.optimize import least_squares

    chol = np.linalg.cholesky(normal)
    target = np.linalg.solve(chol, rhs)
    big = np.full(len(rhs), 1e100)  # a non-finite π(θ) (an overflowing exp) is a rejected step

    def residual(theta: Array) -> Array:
        r: Array = chol.T @ _params_from_theta(theta, n) - target
        return r if np.all(np.isfinite(r)) else big

    def jacobian(theta: Array) -> Array:
        out: Array = chol.T @ _params_jacobian(theta, n)
        return out if np.all(np.isfinite(out)) else np.zeros_like(out)

    with np.errstate(over="ignore", invalid="ignore"):
        fit = least_squares(
            residual,
            _theta_start(start, n),
            jac=jacobian,
            method="lm",
            xtol=1e-12,
            ftol=1e-12,
            gtol=1e-12,
            max_nfev=max_evaluations,
        )
    out: Array = _params_from_theta(fit.x, n)
    return out


@dataclass(frozen=True)
class IdentificationError:
    """How far a model is from the true chain on validation states (the judge's view).

    torque:      relative RMS error per joint of the inverse-dynamics torques.
    mass_matrix: median over states of ||H̃ - H||_F / ||H||_F.
    gravity:     median over states of ||g̃ - g|| / ||g||.
    """

    torque: Array
    mass_matrix: float
    gravity: float


def identification_error(truth: SerialChain, model: SerialChain, data: ExcitationData) -> IdentificationError:
    """Errors of `model` against `truth` at the states of `data` (ground truth, not
    measurements, decides)."""
    tau_true = np.array([truth.inverse_dynamics(q, qd, qdd) for q, qd, qdd in zip(data.q, data.qd, data.qdd)])
    tau_model = np.array([model.inverse_dynamics(q, qd, qdd) for q, qd, qdd in zip(data.q, data.qd, data.qdd)])
    torque = np.sqrt(((tau_model - tau_true) ** 2).mean(axis=0)) / np.sqrt((tau_true**2).mean(axis=0))
    h = [
        np.linalg.norm(model.mass_matrix(q) - truth.mass_matrix(q)) / np.linalg.norm(truth.mass_matrix(q))
        for q in data.q
    ]
    g = [
        np.linalg.norm(model.gravity_forces(q) - truth.gravity_forces(q)) / np.linalg.norm(truth.gravity_forces(q))
        for q in data.q
    ]
    return IdentificationError(torque=torque, mass_matrix=float(np.median(h)), gravity=float(np.median(g)))


#: Where the arm is excited: shoulder back and elbow low, so that the gripper stays
#: well above the floor over the whole excitation.
EXCITATION_CENTER = np.array([0.0, -0.6, 0.2, 0.0, -0.2, 0.0])


def identify_on_plant(
    plant: Vx300s,
    prior: SerialChain,
    *,
    passes: int = 2,
    duration: float = 20.0,
    center: npt.ArrayLike = EXCITATION_CENTER,
    kp: float = 400.0,
    seed: int = 0,
    ridge: float = 1e-5,
) -> list[IdentificationResult]:
    """Excite the arm and fit its model, `passes` times: the first excitation is tracked
    by computed torque over `prior`, each later one over the model the previous pass
    identified (a poor prior tracks the joints it gets wrong too weakly to excite them).
    Every pass uses a fresh excitation (seed + pass) and encoder noise. Returns the
    result of each pass; the last is the one to use."""
    if passes < 1:
        raise ValueError(f"passes must be >= 1, got {passes}")
    results: list[IdentificationResult] = []
    model = prior
    gains = np.full(prior.dof, float(kp))
    for k in range(passes):
        law = ComputedTorque(model, gains, 2.0 * np.sqrt(gains), TORQUE_LIMITS)
        reference = excitation_trajectory(
            prior,
            center,
            duration=duration,
            dt=plant.timestep,
            base_frequency=0.2,
            max_speed=3.0,
            amplitude=0.7,
            seed=seed + k,
        )
        run = track(plant, law, reference, JointEncoders(seed=seed + 1000 + k))
        result = identify(prior, ExcitationData.from_tracking(run, half_window=30), ridge=ridge)
        results.append(result)
        model = result.model
    return results
