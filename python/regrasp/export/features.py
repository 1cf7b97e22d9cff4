"""Which of an experiment's recorded series are a dataset's observation, action, the
controller's own state and the ground truth: one :class:`DatasetFeatures` per
experiment (:data:`FEATURES`; a plug-in of another package declares its own as a
``dataset_features`` attribute of its experiment class).

* ``observation``: what the controller read, as it got it (encoder readings, camera
  estimates, force readings), never the simulator's state; in the LeRobot export the
  vector ``observation.state``;
* ``action``: what it commanded (torques, references sent to a servo): ``action``;
* ``controller``: what it computed and kept (its phase, beliefs, internal references):
  ``controller.<series>``;
* every other per-tick series is the ground truth: ``truth.<series>``, never an
  observation; ``t`` is the trial's own clock (``time``).

Not every controller input is in the series: the trials record what their judges and
figures need. ``not_recorded`` says, per experiment, what the controller saw or
commanded that the series do not hold (so the dataset cannot hold it either); the page
``docs/datasets.md`` has the table. A series whose name starts with one of ``untimed``
is not sampled at the ticks (the throw's plan, the camera's frames): it goes with its
episode's metadata instead of its frames.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.core.trial import Scalar
from regrasp.experiments.protocol import Experiment

__all__ = ["FEATURES", "DatasetFeatures", "features_of"]

Array = npt.NDArray[np.float64]
Row = Mapping[str, Scalar]


def _generic_task(name: str) -> Callable[[Row], str]:
    return lambda row: f"{name} trial"


@dataclass(frozen=True)
class DatasetFeatures:
    """How one experiment's series map onto a dataset (module docs); ``controller_prefixes``
    put every series whose name starts with one in ``controller``. ``derive`` (with
    ``derived``, the names it makes) computes observation series from recorded ones
    and the run's config, where what the controller got is recorded in another form
    (``(series, config) -> {name: per-tick array}``)."""

    robot_type: str
    task: Callable[[Row], str]
    observation: tuple[str, ...] = ()
    action: tuple[str, ...] = ()
    controller: tuple[str, ...] = ()
    controller_prefixes: tuple[str, ...] = ()
    untimed: tuple[str, ...] = ()
    not_recorded: str = ""
    derive: Callable[[Mapping[str, Array], Any], dict[str, Array]] | None = None
    derived: tuple[str, ...] = ()
    derived_note: str = ""

    def __post_init__(self) -> None:
        groups = (self.observation, self.action, self.controller)
        names = [n for g in groups for n in g]
        if len(set(names)) != len(names):
            raise ValueError(f"a series may be in one group only: {names}")
        if "t" in names:
            raise ValueError("t is the trial's clock (the dataset's time), not an observation, action or state")

    def group(self, name: str) -> str:
        """``observation``, ``action``, ``controller``, ``time`` or ``truth``."""
        if name == "t":
            return "time"
        for group in ("observation", "action", "controller"):
            if name in getattr(self, group):
                return group
        if any(name.startswith(p) for p in self.controller_prefixes):
            return "controller"
        return "truth"

    def is_untimed(self, name: str) -> bool:
        return any(name.startswith(p) for p in self.untimed)


def _fmt(value: Scalar) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


# ----- the five experiments -----------------------------------------------------------
_INHAND = DatasetFeatures(
    robot_type="two_finger_hand",
    task=lambda r: f"rotate cube {r['object']} by 90 deg between two fingertips and catch it (setting {r['setting']})",
    # The camera's estimate the controller got at the tick (NaN while none was visible).
    observation=("camera_x", "camera_y", "camera_theta"),
    action=("tau_left1", "tau_left2", "tau_right1", "tau_right2"),
    controller=("phase", "belief_theta"),
    not_recorded=(
        "the joint encoder readings (quantised, noisy, delayed): the series hold the true joint angles "
        "(truth.q_left1 ...)"
    ),
)

_THROW_JOINTS = ("waist", "shoulder", "elbow", "forearm_roll", "wrist_angle", "wrist_rotate")


def _throwcatch_camera(series: Mapping[str, Array], config: Any) -> dict[str, Array]:
    """The camera's newest estimate visible to the controller at each tick: the frames
    the trial recorded (exposure instant, position) made visible ``camera.latency``
    after their exposure, as the trial's delay line does (NaN before the first)."""
    t_ns = np.round(np.asarray(series["t"]) * 1e9).astype(np.int64)
    n = len(t_ns)
    out = {f"camera_{a}": np.full(n, np.nan) for a in "xyz"}
    frames = series.get("frame_t")
    if frames is None or len(frames) == 0:
        return out
    latency_ns = int(round(float(config.camera.latency) * 1e9))
    visible_ns = np.round(np.asarray(frames) * 1e9).astype(np.int64) + latency_ns
    # The newest frame with exposure + latency <= t (the frames are in exposure order).
    newest = np.searchsorted(visible_ns, t_ns, side="right") - 1
    seen = newest >= 0
    for a in "xyz":
        out[f"camera_{a}"][seen] = np.asarray(series[f"frame_{a}"])[newest[seen]]
    return out


_THROWCATCH = DatasetFeatures(
    robot_type="vx300s",
    task=lambda r: f"throw the {r['object']} up and catch it in a new grasp ({r['stage']} stage)",
    observation=("camera_x", "camera_y", "camera_z"),
    action=(*(f"torque_{j}" for j in _THROW_JOINTS), "gripper_command"),
    controller=("phase", *(f"q_ref_{j}" for j in _THROW_JOINTS)),
    untimed=("plan_", "frame_"),
    not_recorded=(
        "the arm's encoder readings (positions and velocities) and the camera estimate's orientation: the "
        "series hold the true joint angles (truth.q_*) and every frame's position estimate"
    ),
    derive=_throwcatch_camera,
    derived=("camera_x", "camera_y", "camera_z"),
    derived_note=(
        "observation.state is the camera's newest position estimate visible at the tick, rebuilt from the "
        "recorded frames (series/frame_*) and the config's camera.latency as the trial's delay line makes "
        "them visible; NaN before the first frame arrives"
    ),
)

_SCOOP = DatasetFeatures(
    robot_type="scoop_gripper",
    task=lambda r: (
        f"scoop a thin card off table {r['table']} (alpha {_fmt(r['alpha_deg'])} deg, d {_fmt(r['d'])} m, "
        f"tip {r['tip']})"
    ),
    # The motor encoder readings, the controller's only input.
    observation=tuple(f"enc_{i}" for i in range(4)),
    action=("torque_0", "torque_1", "torque_2", "torque_3", "arm_z", "arm_v"),
    controller=("phase",),
)

_FOURFINGER = DatasetFeatures(
    robot_type="four_finger_hand",
    task=lambda r: (
        f"lift the pipe held by fingers {r['from']}"
        if r["kind"] == "lift"
        else f"regrasp the pipe from fingers {r['from']} to {r['to']} ({r['mode']} switch)"
    ),
    # The joint encoders' and the fingertip F/T sensors' readings, as the controller got them.
    observation=(*(f"q{j}" for j in range(13)), *(f"ft{k}_{a}" for k in range(4) for a in "xyz")),
    action=tuple(f"tau{j}" for j in range(13)),
    controller=(
        *(f"href{s}_{p}" for s in range(2) for p in range(3)),
        *(f"hmeas{s}_{p}" for s in range(2) for p in range(3)),
    ),
)

_SPIN = DatasetFeatures(
    robot_type="spin_hand",
    task=lambda r: (
        f"spin the disk to {_fmt(r['target_deg'])} deg"
        + (" by finger gaiting" if r["method"] == "gaiting" else " by the learned fling")
    ),
    # The encoder readings and the newest camera angle of the disk's tag (NaN before one).
    observation=(*(f"enc{i}" for i in range(4)), "camera_angle"),
    action=("tau0", "tau1", "tau2", "tau3"),
    controller=("phase",),
)

FEATURES: dict[str, DatasetFeatures] = {
    "inhand": _INHAND,
    "throwcatch": _THROWCATCH,
    "scoop": _SCOOP,
    "fourfinger": _FOURFINGER,
    "spin": _SPIN,
}
"""The project's experiments, by registry name."""


def features_of(experiment: Experiment) -> DatasetFeatures:
    """The experiment's dataset features: its own ``dataset_features`` attribute, else
    :data:`FEATURES`' entry, else the series its ``controller_columns`` name as the
    controller's and the rest as ground truth (no observation, no action)."""
    declared = getattr(experiment, "dataset_features", None)
    if isinstance(declared, DatasetFeatures):
        return declared
    if experiment.name in FEATURES:
        return FEATURES[experiment.name]
    return DatasetFeatures(
        robot_type=experiment.name,
        task=_generic_task(experiment.name),
        controller_prefixes=tuple(experiment.controller_columns),
        not_recorded=f"{experiment.name} declares no dataset features: no observation.state, no action",
    )
