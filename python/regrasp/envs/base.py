"""The environment every strategy shares: an experiment's trial, stepped one control tick
at a time (see :mod:`regrasp.envs` for the spaces, the reward and the timing).

An episode is one trial of the experiment, run by the experiment's own trial function
on the lockstep driver (:mod:`regrasp.envs.episode`); the env takes the controller's
place at every tick through the trial's hook (:mod:`regrasp.experiments.control_hook`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, ClassVar, NoReturn, SupportsFloat

import gymnasium
import numpy as np
import numpy.typing as npt

from regrasp.campaign.spec import TrialSpec
from regrasp.core.trial import TrialResult
from regrasp.envs.episode import Done, Episode, Failed, Message, Tick
from regrasp.envs.render import Render
from regrasp.envs.strategy import Action, Observation, Potential, Strategy
from regrasp.experiments import registry

__all__ = ["RegraspEnv"]

Frame = npt.NDArray[np.uint8]


class RegraspEnv(gymnasium.Env[Observation, Action]):
    """One strategy's experiment as a Gymnasium environment (see :mod:`regrasp.envs`).

    Args:
        config: config fields of the experiment (nested, as a TOML file sets them),
            validated as the experiment's config; None: its defaults.
        quick: start from the experiment's quick campaign (``Experiment.quick``) before ``config``.
        trials: the trials episodes are drawn from (``TrialSpec``); None: the
            campaign's of the config (a staged experiment's main stage, see the strategy).
        shaping: the weight of the shaping term of the reward (0: success alone).
        render_mode: None or ``"rgb_array"``.
        width, height: the rendered frame's size (pixels).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 30}
    strategy: ClassVar[Strategy]

    def __init__(
        self,
        config: Mapping[str, Any] | None = None,
        *,
        quick: bool = False,
        trials: Sequence[TrialSpec] | None = None,
        shaping: float = 0.1,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 360,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if not np.isfinite(shaping) or shaping < 0:
            raise ValueError(f"shaping must be finite and >= 0, got {shaping}")
        experiment = registry.get(self.strategy.experiment)
        overrides = {**(experiment.quick if quick else {}), **(config or {})}
        self.config, _ = experiment.load_config(None, overrides)
        self.trials: tuple[TrialSpec, ...] = tuple(
            trials if trials is not None else self.strategy.specs(experiment, self.config)
        )
        if not self.trials:
            raise ValueError(f"{self.strategy.env_id}: the config gives no trials")
        first = self.trials[0].params
        self.observation_space = self.strategy.observation_space(first)
        self._box = self.strategy.action_space(first)
        self.action_space = self._box  # type: ignore[assignment]  # a Box of float64
        self.shaping = float(shaping)
        self.render_mode = render_mode
        self._render = Render(self.strategy.view, width, height) if render_mode == "rgb_array" else None
        self._episode: Episode | None = None
        self._spec: TrialSpec = self.trials[0]
        self._trial_seed = self.trials[0].seed
        self._potential: Potential | None = None
        self._phi = 0.0
        self._obs: Observation | None = None
        self._last_t_ns = 0

    # ----- what the episode is --------------------------------------------------------
    @property
    def trial(self) -> TrialSpec:
        """The episode's trial: its key and params (the task's config) and, as ``seed``,
        the seed it runs with."""
        s = self._spec
        return TrialSpec(s.index, s.key, s.params, self._trial_seed)

    def _choose(self, seed: int | None, options: Mapping[str, Any]) -> tuple[TrialSpec, int]:
        """The episode's trial and seed (see :mod:`regrasp.envs`: Episodes)."""
        unknown = set(options) - {"trial", "key"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; allowed: 'trial', 'key'")
        if "trial" in options and "key" in options:
            raise ValueError("give one of the reset options 'trial' and 'key'")
        if "trial" in options:
            index = int(options["trial"])
            if not 0 <= index < len(self.trials):
                raise ValueError(f"options['trial'] must be in [0, {len(self.trials)}), got {index}")
        elif "key" in options:
            index = self._find(options["key"])
        else:
            index = int(self.np_random.integers(len(self.trials)))
        spec = self.trials[index]
        if seed is not None:
            return spec, int(seed)
        if "trial" in options or "key" in options:
            return spec, spec.seed
        return spec, int(self.np_random.integers(2**63))

    def _find(self, key: Mapping[str, Any]) -> int:
        for i, spec in enumerate(self.trials):
            if all(spec.key.get(name) == value for name, value in key.items()):
                return i
        raise ValueError(f"no trial's key matches {dict(key)}")

    # ----- the Gymnasium interface ------------------------------------------------------
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[Observation, dict[str, Any]]:
        super().reset(seed=seed)
        self._abandon()
        self._spec, self._trial_seed = self._choose(seed, options or {})
        self._episode = Episode(self.strategy, self._spec.params, self._trial_seed)
        message = self._episode.start()
        if not isinstance(message, Tick):
            self._raise(message)
        plant = self._episode.plant
        self._potential = self.strategy.potential(self._spec.params, plant)
        self._phi = self._potential()
        self._obs = self._observe(message)
        # The seed as uint64 (trial seeds span 64 bits): a vector env gathers infos into arrays.
        return self._obs, {"trial": self._spec.index, "seed": np.uint64(self._trial_seed)}

    def step(self, action: Action) -> tuple[Observation, SupportsFloat, bool, bool, dict[str, Any]]:
        episode, potential = self._episode, self._potential
        if episode is None or episode.finished or potential is None or self._obs is None:
            raise RuntimeError("call reset() before step(), and again after an episode ends")
        box = self._box
        command = np.clip(np.asarray(action, dtype=np.float64).reshape(box.shape), box.low, box.high)
        message = episode.send(command)
        previous = self._phi
        self._phi = potential()
        shaping = self.shaping * (self._phi - previous)
        if isinstance(message, Tick):
            self._obs = self._observe(message)
            return self._obs, shaping, False, False, {"potential": self._phi}
        if isinstance(message, Failed):
            self._raise(message)
        assert isinstance(message, Done)
        return self._obs, shaping + float(message.result.success), *self._ending(message.result)

    def _ending(self, result: TrialResult) -> tuple[bool, bool, dict[str, Any]]:
        """``terminated, truncated, info`` of the trial's end (see :mod:`regrasp.envs`: Timing)."""
        params = self._spec.params
        at_limit = self._last_t_ns + self.strategy.control_period_ns(params) >= self.strategy.time_limit_ns(params)
        truncated = at_limit and not self.strategy.fixed_length
        info = {
            "potential": self._phi,
            "success": bool(result.success),
            "failure": result.failure or "",
            "metrics": dict(result.metrics),
        }
        return not truncated, truncated, info

    def _observe(self, tick: Tick) -> Observation:
        self._last_t_ns = tick.t_ns
        return self.strategy.observation(tick.t_ns, tick.measurements)

    def render(self) -> Frame | None:
        """The plant at the last observation's instant (``rgb_array``), None without a render mode."""
        if self._render is None:
            return None
        if self._episode is None:
            raise RuntimeError("call reset() before render()")
        return self._render.frame(self._episode.plant)

    def close(self) -> None:
        self._abandon()
        if self._render is not None:
            self._render.close()
        super().close()

    def __del__(self) -> None:
        # An env dropped without close(): its trial's thread, waiting on it, ends too.
        episode = getattr(self, "_episode", None)
        if episode is not None:
            episode.abandon(wait=False)

    def _abandon(self) -> None:
        if self._episode is not None:
            self._episode.abandon()
            self._episode = None

    def _raise(self, message: Message) -> NoReturn:
        self._episode = None
        if isinstance(message, Failed):
            raise message.error
        raise RuntimeError(f"{self.strategy.env_id}: the trial ended before its first tick")
