"""The papers' controllers as expert policies: :func:`expert` gives, for an environment
(or a ``gymnasium.vector`` one of them), a policy ``observation -> action`` that runs
the strategy's Rust controller on the observation alone.

At an episode's first observation (``time_ns == 0``) the policy builds a fresh
controller of the episode's trial as the experiment builds it (its config: the task's
settings and the nominal object, never the trial's random draw or the plant's state;
read from the env's :attr:`~regrasp.envs.base.RegraspEnv.trial`), resets it where the
trial resets its own, and from then on hands it each observation, converted back to the
update's arguments bit for bit. A tick the controller refuses (a ``RegraspError`` or
``ValueError``: it is in its fault phase) repeats the last action, as the trials repeat
their last command. Rolled out in its env, the expert gives the experiment's trial
exactly: the same commands, the same episode, the same verdict.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, overload

import gymnasium
import numpy as np
from gymnasium.vector import VectorEnv

from regrasp import RegraspError
from regrasp.envs.strategy import Action, Strategy

__all__ = ["Expert", "VectorExpert", "expert"]


class _Controller:
    """One episode's controller at a time, rebuilt at each episode's first observation."""

    def __init__(self, strategy: Strategy, shape: tuple[int, ...]) -> None:
        self.strategy = strategy
        self._shape = shape
        self._controller: Any = None
        self._last: Action = np.zeros(shape)

    def act(self, obs: Mapping[str, Any], params: Any) -> Action:
        first = int(obs["time_ns"]) == 0
        if first:
            self._controller = self.strategy.controller(params)
            self._last = np.zeros(self._shape)
        if self._controller is None:
            raise RuntimeError("the expert starts at an episode's first observation (time_ns == 0)")
        try:
            action = np.asarray(self.strategy.expert_command(self._controller, obs, first), dtype=np.float64)
        except (RegraspError, ValueError):
            action = self._last
        self._last = action
        return action


class Expert:
    """The expert of one environment (module docs): ``expert(obs) -> action``."""

    def __init__(self, env: gymnasium.Env[Any, Any]) -> None:
        self.env = env
        strategy: Strategy = env.get_wrapper_attr("strategy")
        shape = env.action_space.shape
        assert shape is not None
        self._controller = _Controller(strategy, shape)

    def __call__(self, obs: Mapping[str, Any]) -> Action:
        params = self.env.get_wrapper_attr("trial").params if int(obs["time_ns"]) == 0 else None
        return self._controller.act(obs, params)


class VectorExpert:
    """The expert of a vector of one strategy's environments: batched observations ->
    batched actions (one controller per sub-environment, rebuilt at its episodes' starts)."""

    def __init__(self, envs: VectorEnv[Any, Any, Any]) -> None:
        self.envs = envs
        strategies: tuple[Strategy, ...] = tuple(_get_attr(envs, "strategy"))
        if len({type(s) for s in strategies}) != 1:
            raise ValueError("a vector expert needs sub-environments of one strategy")
        shape = envs.single_action_space.shape
        assert shape is not None
        self._controllers = [_Controller(strategies[0], shape) for _ in range(envs.num_envs)]

    def __call__(self, obs: Mapping[str, Any]) -> Action:
        starts = np.asarray(obs["time_ns"]) == 0
        trials = _get_attr(self.envs, "trial") if starts.any() else None
        actions = []
        for i, controller in enumerate(self._controllers):
            one = {name: value[i] for name, value in obs.items()}
            actions.append(controller.act(one, trials[i].params if trials is not None and starts[i] else None))
        return np.stack(actions)


def _get_attr(envs: VectorEnv[Any, Any, Any], name: str) -> tuple[Any, ...]:
    """Each sub-environment's attribute ``name`` (``SyncVectorEnv`` and ``AsyncVectorEnv``
    have ``get_attr``; the ``VectorEnv`` base does not declare it)."""
    get = getattr(envs, "get_attr", None)
    if get is None:
        raise TypeError(f"{type(envs).__name__} has no get_attr(): use a SyncVectorEnv or an AsyncVectorEnv")
    return tuple(get(name))


@overload
def expert(env: VectorEnv[Any, Any, Any]) -> VectorExpert: ...
@overload
def expert(env: gymnasium.Env[Any, Any]) -> Expert: ...
def expert(env: gymnasium.Env[Any, Any] | VectorEnv[Any, Any, Any]) -> Expert | VectorExpert:
    """The expert policy of ``env``, a regrasp environment or a vector of them (module docs)."""
    if isinstance(env, VectorEnv):
        return VectorExpert(env)
    return Expert(env)
