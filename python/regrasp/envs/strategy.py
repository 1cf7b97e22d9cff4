"""What one strategy's environment adds to the shared one (:class:`~regrasp.envs.base.RegraspEnv`):
its experiment, its spaces, how the controller's inputs become an observation and an
action becomes the trial's command, the shaping potential, the render camera, and the
expert's Rust controller.

A :class:`Strategy` is stateless; everything of one episode lives in the episode
(:mod:`regrasp.envs.episode`) and the env.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt
from gymnasium import spaces

from regrasp.campaign.spec import TrialSpec
from regrasp.core.trial import TrialResult
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.protocol import Experiment

__all__ = [
    "NO_FRAME",
    "TIME_HIGH_NS",
    "Action",
    "Observation",
    "Strategy",
    "camera_fields",
    "frame_space",
    "time_space",
]

Array = npt.NDArray[np.float64]
Observation = dict[str, Any]
"""One observation: a mapping of the strategy's ``Dict`` space's keys to arrays."""
Action = npt.NDArray[np.float64]
Potential = Callable[[], float]
"""The shaping potential of the episode's plant now (ground truth), in [-1, 0]."""

#: The largest loop time an observation holds (ns): 100 s, past every trial's limit.
TIME_HIGH_NS = 100_000_000_000
#: ``camera_frame_ns`` before the first frame is visible.
NO_FRAME = -1


def time_space() -> spaces.Box:
    """Loop time (ns, int64): the control tick's instant; 0 is the trial's first tick."""
    return spaces.Box(0, TIME_HIGH_NS, shape=(), dtype=np.int64)


def frame_space() -> spaces.Box:
    """The exposure time of the newest visible camera frame (ns, int64; -1: none yet)."""
    return spaces.Box(NO_FRAME, TIME_HIGH_NS, shape=(), dtype=np.int64)


def vector(n: int, low: float = -np.inf, high: float = np.inf) -> spaces.Box:
    return spaces.Box(low, high, shape=(n,), dtype=np.float64)


def camera_fields(estimate: tuple[int, Any] | None, width: int) -> dict[str, Any]:
    """``camera_frame_ns``, ``camera_valid`` and ``camera`` (``width`` values, zeros
    without a frame) of an estimate ``(frame_ns, values)`` or None."""
    if estimate is None:
        return {
            "camera_frame_ns": np.array(NO_FRAME, dtype=np.int64),
            "camera_valid": np.int64(0),
            "camera": np.zeros(width),
        }
    return {
        "camera_frame_ns": np.array(estimate[0], dtype=np.int64),
        "camera_valid": np.int64(1),
        "camera": np.array(estimate[1], dtype=np.float64),
    }


def camera_space(joints: int, width: int, **extra: spaces.Space[Any]) -> spaces.Dict:
    """The observation of a strategy that sees ``joints`` encoder readings and a camera
    estimate of ``width`` values (with ``extra`` fields): the time, the readings and the
    newest visible frame (:func:`camera_fields`)."""
    return spaces.Dict(
        {
            "time_ns": time_space(),
            "joints": vector(joints),
            **extra,
            "camera": vector(width),
            "camera_frame_ns": frame_space(),
            "camera_valid": spaces.Discrete(2),
        }
    )


def camera_observation(
    t_ns: int, joints: Any, estimate: tuple[int, Any] | None, width: int, **extra: Any
) -> dict[str, Any]:
    """An observation of :func:`camera_space`'s: the time, the readings, ``extra`` and
    the newest visible frame."""
    return {
        "time_ns": np.array(t_ns, dtype=np.int64),
        "joints": np.array(joints, dtype=np.float64),
        **extra,
        **camera_fields(estimate, width),
    }


class Strategy(ABC):
    """One strategy's part of its environment (module docs)."""

    #: The experiment's registry name (:mod:`regrasp.experiments.registry`).
    experiment: ClassVar[str]
    #: The Gymnasium id.
    env_id: ClassVar[str]
    #: True: the trial always runs its fixed length and the judge reads it whole at the
    #: end (the episode ends ``terminated``); False: it ends by its own rule
    #: (``terminated``) or at its time limit (``truncated``).
    fixed_length: ClassVar[bool] = False
    #: The render camera (free camera: lookat x, y, z (m), distance (m), elevation and
    #: azimuth (deg)); None: MuJoCo's default view of the model.
    view: ClassVar[tuple[float, float, float, float, float, float] | None] = None

    # ----- the trials ------------------------------------------------------------
    def specs(self, experiment: Experiment, config: Any) -> Sequence[TrialSpec]:
        """The trials an episode is drawn from: the campaign's (a flat experiment's)."""
        return experiment.specs(config)

    @abstractmethod
    def run(self, params: Any, seed: int, hook: ControlHook) -> TrialResult:
        """The experiment's own trial function with ``hook``."""

    @abstractmethod
    def control_period_ns(self, params: Any) -> int:
        """The control period (ns): one step."""

    @abstractmethod
    def time_limit_ns(self, params: Any) -> int:
        """The loop's duration (ns): no tick at or after it."""

    # ----- the spaces ------------------------------------------------------------
    @abstractmethod
    def observation_space(self, params: Any) -> spaces.Dict:
        """What the controller sees, at one tick."""

    @abstractmethod
    def observation(self, t_ns: int, measurements: tuple[Any, ...]) -> Observation:
        """The observation of the controller's inputs ``measurements`` at ``t_ns`` (copies)."""

    @abstractmethod
    def action_space(self, params: Any) -> spaces.Box:
        """The command, the actuator limits as its bounds."""

    @abstractmethod
    def command(self, action: Action, computed: Any) -> Any:
        """The trial's command of ``action`` (``computed``: the controller's, for the
        parts of a command that are not the action's, e.g. the scoop's phase)."""

    @abstractmethod
    def potential(self, params: Any, plant: Any) -> Potential:
        """The episode's shaping potential (ground truth, in [-1, 0]; 0 at the goal)."""

    # ----- the expert ------------------------------------------------------------
    @abstractmethod
    def controller(self, params: Any) -> Any:
        """A fresh Rust controller of the trial, built as the trial builds it."""

    @abstractmethod
    def expert_command(self, controller: Any, obs: Mapping[str, Any], first: bool) -> Action:
        """The controller's action for ``obs`` (``first``: the episode's first tick, when
        the trial resets its controller)."""
