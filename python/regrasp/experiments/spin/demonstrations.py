"""Demonstrations of the spin: the file format, its loader, and the synthetic teacher.

The paper's four demonstrations come from kinesthetic teaching: a person moves the
robot's fingers by hand while the robot records its encoders and fingertip force
sensors. A demonstration here is what the robot recorded, on one time base:

* ``t`` (n,): time from the start of the move (s), strictly increasing;
* ``theta`` (n, 4): joint angles (rad), left theta1, theta2, right theta1, theta2;
* ``force`` (n, 2): each fingertip's tangential force on the disk (N), positive along
  the disk's clockwise tangent at the contact (the direction of the spin). Only the
  tangential force is learned, as in the paper.

File format, any of:

* **CSV**: a header line ``t,theta_l1,theta_l2,theta_r1,theta_r2,f_left,f_right`` then
  one row per sample (SI units, radians; ``#`` starts a comment line);
* **NPZ**: arrays ``t`` (n,), ``theta`` (n, 4) and ``force`` (n, 2);
* **a LeRobot dataset** (a directory with ``meta/info.json``, the ``LeRobotDataset``
  v3.0 layout of :mod:`regrasp.datasets.lerobot`), one demonstration per episode:
  ``observation.state`` holds the six channels, found by their ``names``
  (``theta_l1`` ... ``f_right``; without names, in that order), and the time is the
  float64 feature ``time`` when there is one, else ``timestamp``. A robot recording
  with LeRobot's own tools makes one with the same ``observation.state`` names.

:func:`load_demonstration` reads one file, :func:`load_demonstrations` several (a
dataset counts for its episodes); :func:`save_demonstration` writes the CSV form,
:func:`save_demonstrations_dataset` several as one dataset and
:func:`load_demonstrations_dataset` reads them back. A file with a missing column, a
NaN, a time that does not increase or fewer than :data:`MIN_SAMPLES` rows is refused
with a :class:`DemonstrationError` naming the file, the column and the row.

:func:`teach` is the synthetic teacher: a scripted grasp, a slow counter-clockwise
wind-up (29 deg by default, as in the paper), an impulsive clockwise fling and a
release, run in the MuJoCo plant with per-demonstration perturbations of timing,
amplitude and sensor noise, and recorded through the sensors (quantised noisy encoders,
noisy force sensors converted to the tangential component with the robot's own
kinematics) as a robot would record it.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from regrasp import _native
from regrasp.datasets.lerobot import DatasetError, DatasetWriter, Feature, open_dataset
from regrasp.plants.spin_disk import DiskParameters, SpinDiskPlant
from regrasp.sensors.encoders import Encoder, counts_resolution
from regrasp.sensors.force import ForceSensor

__all__ = [
    "COLUMNS",
    "MIN_SAMPLES",
    "Demonstration",
    "DemonstrationError",
    "TeacherScript",
    "is_dataset",
    "load_demonstration",
    "load_demonstrations",
    "load_demonstrations_dataset",
    "save_demonstration",
    "save_demonstrations_dataset",
    "teach",
]

Array = npt.NDArray[np.float64]
COLUMNS = ("t", "theta_l1", "theta_l2", "theta_r1", "theta_r2", "f_left", "f_right")
MIN_SAMPLES = 10
ENCODER_COUNTS = 512 * 4 * 84
"""Counts per joint turn: 512 pulses per motor turn, quadrature-decoded, through the 84:1 gear."""
RELEASE_LAG = 0.04
"""How long the tips keep moving clockwise as they open after the fling (s)."""


class DemonstrationError(ValueError):
    """A demonstration file or array that cannot be learned from (the message names it)."""


@dataclass(frozen=True)
class Demonstration:
    """One recorded demonstration (module docs): ``t`` (n,), ``theta`` (n, 4), ``force`` (n, 2)."""

    t: Array
    theta: Array
    force: Array
    source: str = "array"

    def __post_init__(self) -> None:
        validate(self.t, self.theta, self.force, self.source)

    @property
    def samples(self) -> Array:
        """(n, 7): t, the four angles, the two tangential forces."""
        return np.column_stack([self.t, self.theta, self.force])


def validate(t: Array, theta: Array, force: Array, source: str) -> None:
    """Raises :class:`DemonstrationError` unless the arrays make a demonstration."""
    if t.ndim != 1:
        raise DemonstrationError(f"{source}: t must have shape (n,), got {t.shape}")
    n = t.shape[0]
    if n < MIN_SAMPLES:
        raise DemonstrationError(f"{source}: a demonstration needs at least {MIN_SAMPLES} samples, got {n}")
    for name, a, width in (("theta", theta, 4), ("force", force, 2)):
        if a.shape != (n, width):
            raise DemonstrationError(f"{source}: {name} must have shape ({n}, {width}), got {a.shape}")
    for name, a in (("t", t[:, None]), ("theta", theta), ("force", force)):
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            row, col = (int(v) for v in bad[0])
            column = name if name == "t" else COLUMNS[(1 if name == "theta" else 5) + col]
            raise DemonstrationError(f"{source}: {column} at row {row} must be finite, got {a[row, col]}")
    steps = np.diff(t)
    if np.any(steps <= 0):
        row = int(np.argmax(steps <= 0)) + 1
        raise DemonstrationError(f"{source}: t must increase, got {t[row]} after {t[row - 1]} at row {row}")


def save_demonstration(demo: Demonstration, path: Path | str) -> None:
    """Writes ``demo`` as CSV (module docs)."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for row in demo.samples:
            w.writerow([repr(float(v)) for v in row])


def load_demonstration(path: Path | str) -> Demonstration:
    """Reads one demonstration file, CSV or NPZ by its suffix (module docs)."""
    p = Path(path)
    source = str(p.name)
    if p.suffix.lower() == ".npz":
        try:
            with np.load(p) as z:
                missing = [k for k in ("t", "theta", "force") if k not in z.files]
                if missing:
                    raise DemonstrationError(f"{source}: missing array(s) {missing}; an NPZ holds t, theta and force")
                t, theta, force = (np.asarray(z[k], dtype=float) for k in ("t", "theta", "force"))
        except (OSError, ValueError) as e:
            if isinstance(e, DemonstrationError):
                raise
            raise DemonstrationError(f"{source}: not a readable NPZ file: {e}") from None
        return Demonstration(t, theta, force, source)
    try:
        lines = [line for line in p.read_text().splitlines() if line.strip() and not line.lstrip().startswith("#")]
    except OSError as e:
        raise DemonstrationError(f"{source}: {e.strerror}") from None
    if not lines:
        raise DemonstrationError(f"{source}: empty file")
    header = [h.strip() for h in lines[0].split(",")]
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise DemonstrationError(f"{source}: missing column(s) {missing}; the header must hold {','.join(COLUMNS)}")
    index = [header.index(c) for c in COLUMNS]
    rows = []
    for k, line in enumerate(lines[1:], start=1):
        cells = line.split(",")
        if len(cells) != len(header):
            raise DemonstrationError(f"{source}: row {k} has {len(cells)} values, the header {len(header)}")
        try:
            rows.append([float(cells[i]) for i in index])
        except ValueError:
            raise DemonstrationError(f"{source}: row {k} holds a value that is not a number: {line!r}") from None
    data = np.array(rows, dtype=float).reshape(-1, len(COLUMNS))
    return Demonstration(data[:, 0].copy(), data[:, 1:5].copy(), data[:, 5:7].copy(), source)


def load_demonstrations(paths: Sequence[Path | str]) -> list[Demonstration]:
    """Reads several demonstration files (a dataset directory gives its episodes); fewer
    than two demonstrations in all is an error (DTW needs a pair)."""
    demos: list[Demonstration] = []
    for p in paths:
        demos += load_demonstrations_dataset(p) if is_dataset(p) else [load_demonstration(p)]
    if len(demos) < 2:
        raise DemonstrationError(f"demonstrations: at least 2 are needed to learn from, got {len(demos)}")
    return demos


# ----- as a dataset --------------------------------------------------------------------
ROBOT_TYPE = "spin_hand"
TASK = "spin the disk clockwise by a wind-up and a fling (kinesthetic demonstration)"


def is_dataset(path: Path | str) -> bool:
    """Whether ``path`` is a LeRobot dataset's directory (it has ``meta/info.json``)."""
    return (Path(path) / "meta" / "info.json").is_file()


def save_demonstrations_dataset(demos: Sequence[Demonstration], root: Path | str) -> Path:
    """Writes ``demos`` as one LeRobot dataset in ``root`` (new or empty, or a dataset
    written before, which is replaced), one episode each: ``observation.state`` the six
    channels (float64, named as the CSV columns), ``time`` each sample's own time (s,
    float64), and LeRobot's ``timestamp`` from the first sample. A kinesthetic
    demonstration commands nothing (the teacher moves the fingers): no ``action``. The
    rate is the first demonstration's median sample rate."""
    if not demos:
        raise DemonstrationError("demonstrations: none to write")
    rate = 1.0 / float(np.median(np.diff(demos[0].t)))
    fps = float(round(rate)) if abs(rate - round(rate)) < 1e-6 * rate else rate
    features = {
        "observation.state": Feature("float64", (6,), COLUMNS[1:]),
        "time": Feature("float64", (1,)),
    }
    try:
        writer = DatasetWriter(root, fps=fps, features=features, robot_type=ROBOT_TYPE, overwrite=True)
        for m, demo in enumerate(demos):
            writer.add_episode(
                {"observation.state": np.column_stack([demo.theta, demo.force]), "time": demo.t},
                TASK,
                timestamp=demo.t - demo.t[0],
                extra={"demonstration/source": demo.source, "demonstration/index": m},
            )
        return writer.close({"regrasp": {"demonstrations": len(demos), "columns": list(COLUMNS)}})
    except DatasetError as e:
        raise DemonstrationError(f"{root}: {e}") from None


def load_demonstrations_dataset(root: Path | str) -> list[Demonstration]:
    """The demonstrations of the LeRobot dataset in ``root``, one per episode (module docs)."""
    root = Path(root)
    try:
        dataset = open_dataset(root)
        feature = dataset.features.get("observation.state")
        if feature is None:
            raise DemonstrationError(f"{root.name}: the dataset has no observation.state to learn from")
        wanted = COLUMNS[1:]
        if feature.names is not None and set(wanted) <= set(feature.names):
            columns = [feature.names.index(c) for c in wanted]
        elif feature.names is None and feature.shape == (len(wanted),):
            columns = list(range(len(wanted)))
        else:
            missing = sorted(set(wanted) - set(feature.names or ()))
            raise DemonstrationError(
                f"{root.name}: observation.state has no channel(s) {missing}; it must name {','.join(wanted)}"
            )
        demos = []
        for row in dataset.episodes:
            index = int(row["episode_index"])
            frames = dataset.frames(index)
            clock = "time" if "time" in frames else "timestamp"
            t = np.asarray(frames[clock], dtype=float).reshape(-1)
            state = np.asarray(frames["observation.state"], dtype=float)
            source = f"{root.name} episode {index}"
            demos.append(Demonstration(t, state[:, columns[:4]].copy(), state[:, columns[4:]].copy(), source))
    except DatasetError as e:
        raise DemonstrationError(f"{root.name}: {e}") from None
    return demos


# ----- the synthetic teacher -----------------------------------------------------------
@dataclass(frozen=True)
class TeacherScript:
    """The teacher's nominal move, in the fingertips' polar coordinates about the disk's
    centre (see ``SpinHand.pose``): times (s), angles (rad, counter-clockwise positive
    for the tips' polar angle), the squeeze (m inside the surface), forces (N)."""

    approach_time: float = 0.45
    windup_time: float = 0.8
    fling_time: float = 0.45
    release_time: float = 0.25
    rest_time: float = 0.1
    windup_angle: float = math.radians(19.0)
    fling_angle: float = math.radians(27.0)
    clearance: float = 0.012
    release_clearance: float = 0.02
    squeeze: float = 0.004
    grip_force: float = 3.0
    fling_force: float = 2.5
    kp: float = 8.0
    kd: float = 0.15

    @property
    def duration(self) -> float:
        return self.approach_time + self.windup_time + self.fling_time + self.release_time + self.rest_time


def _smooth(u: float) -> float:
    u = min(max(u, 0.0), 1.0)
    return u * u * (3.0 - 2.0 * u)


def _teacher_path(s: TeacherScript, hand: _native.SpinHand, t: float) -> tuple[float, float, float, float]:
    """(radius, beta, tangential force, normal force) of the teacher's tips at ``t``."""
    r_contact = hand.contact_radius
    r_open, r_grip = r_contact + s.clearance, r_contact - s.squeeze
    t1 = s.approach_time
    t2 = t1 + s.windup_time
    t3 = t2 + s.fling_time
    beta_end = s.windup_angle - s.fling_angle
    if t < t1:
        return r_open + (r_grip - r_open) * _smooth(t / t1), 0.0, 0.0, 0.0
    if t < t2:
        return r_grip, s.windup_angle * _smooth((t - t1) / s.windup_time), 0.0, s.grip_force
    if t < t3:
        # Accelerating all the way (the tips are fastest when they let go), pushing as they go.
        u = (t - t2) / s.fling_time
        return r_grip, s.windup_angle + (beta_end - s.windup_angle) * u * u, s.fling_force * u, s.grip_force
    # Release: the tips open while their clockwise motion dies out over RELEASE_LAG.
    rate = 2.0 * (beta_end - s.windup_angle) / s.fling_time
    lag = RELEASE_LAG * (1.0 - math.exp(-(t - t3) / RELEASE_LAG))
    r_release = r_contact + s.release_clearance
    return r_grip + (r_release - r_grip) * _smooth((t - t3) / s.release_time), beta_end + rate * lag, 0.0, 0.0


def teach(
    script: TeacherScript,
    rng: np.random.Generator,
    *,
    disk: DiskParameters | None = None,
    timing_spread: float = 0.06,
    amplitude_spread: float = 0.04,
    force_noise: float = 0.05,
    control_period_ns: int = 1_000_000,
) -> Demonstration:
    """One demonstration by the synthetic teacher (module docs). Each call draws its own
    perturbations from ``rng``: every phase's duration scaled by ``1 + N(0, timing_spread)``,
    the wind-up and fling angles and the fling's force by ``1 + N(0, amplitude_spread)``,
    and the sensors' noise; the force sensors' noise is ``force_noise`` (N)."""

    def scale(spread: float) -> float:
        return float(1.0 + spread * rng.standard_normal())

    s = TeacherScript(
        approach_time=script.approach_time * scale(timing_spread),
        windup_time=script.windup_time * scale(timing_spread),
        fling_time=script.fling_time * scale(timing_spread),
        release_time=script.release_time * scale(timing_spread),
        rest_time=script.rest_time,
        windup_angle=script.windup_angle * scale(amplitude_spread),
        fling_angle=script.fling_angle * scale(amplitude_spread),
        clearance=script.clearance,
        release_clearance=script.release_clearance,
        squeeze=script.squeeze,
        grip_force=script.grip_force,
        fling_force=script.fling_force * scale(amplitude_spread),
        kp=script.kp,
        kd=script.kd,
    )
    hand = _native.SpinHand()
    plant = SpinDiskPlant(disk=disk)
    start = hand.pose(hand.contact_radius + s.clearance, 0.0)
    plant.place(start, 0.0)
    encoders = Encoder(counts_resolution(ENCODER_COUNTS), 4, noise_std=0.5, rng=rng)
    sensors = ForceSensor(4, resolution=0.01, range_n=25.0, noise_std=force_noise, rng=rng)
    n = int(round(s.duration * 1e9 / control_period_ns))
    t_rec = np.empty(n)
    theta_rec = np.empty((n, 4))
    force_rec = np.empty((n, 2))
    limit = plant.hand.torque_limit
    for k in range(n):
        t_ns = k * control_period_ns
        t = t_ns * 1e-9
        # The recording: what the robot's sensors give.
        q_meas = encoders.read(t_ns, plant.joint_positions)
        f_meas = sensors.read(t_ns, plant.tip_forces().reshape(4)).reshape(2, 2)
        tips = hand.tip_centers(q_meas)
        t_rec[k] = t
        theta_rec[k] = q_meas
        force_rec[k] = [float(hand.clockwise_tangent(i, tips[i]) @ f_meas[i]) for i in range(2)]
        # The teacher's hands: a stiff guide along the scripted path, pushing as it goes.
        radius, beta, push, squeeze = _teacher_path(s, hand, t)
        q_ref = hand.pose(radius, beta)
        q_next = hand.pose(*_teacher_path(s, hand, t + 1e-3)[:2])
        q_true, qd_true = plant.joint_positions, plant.joint_velocities
        tau = (
            hand.feedforward(q_true, np.array([push, push]), squeeze)
            + s.kp * (q_ref - q_true)
            + s.kd * ((q_next - q_ref) / 1e-3 - qd_true)
        )
        plant.set_torques(np.clip(tau, -limit, limit))
        plant.advance(t_ns, t_ns + control_period_ns)
    return Demonstration(t_rec, theta_rec, force_rec, "teacher")
