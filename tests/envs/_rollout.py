"""Helpers of the environment tests: rollouts and their hashes."""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Mapping
from typing import Any

import gymnasium
import numpy as np

import regrasp.envs

ENV_IDS = tuple(regrasp.envs.ENVIRONMENTS)
Policy = Callable[[Any], Any]


def make(env_id: str, **kwargs: Any) -> gymnasium.Env[Any, Any]:
    return gymnasium.make(env_id, quick=True, **kwargs)


def digest(h: Any, obs: Mapping[str, Any], reward: float = 0.0) -> None:
    """Adds an observation (every key, in order) and a reward to the hash ``h``."""
    for name in sorted(obs):
        h.update(name.encode())
        h.update(np.ascontiguousarray(obs[name]).tobytes())
    h.update(np.float64(reward).tobytes())


def rollout(
    env: gymnasium.Env[Any, Any],
    policy: Policy,
    *,
    seed: int | None = None,
    options: Mapping[str, Any] | None = None,
    steps: int | None = None,
) -> tuple[str, int, dict[str, Any]]:
    """Runs one episode (or its first ``steps``): the hash of its observations and rewards,
    the steps taken and the last info."""
    h = hashlib.sha256()
    obs, info = env.reset(seed=seed, options=dict(options) if options else None)
    digest(h, obs)
    n, done = 0, False
    while not done and (steps is None or n < steps):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        digest(h, obs, float(reward))
        n += 1
        done = terminated or truncated
    return h.hexdigest(), n, info


def random_policy(env: gymnasium.Env[Any, Any], seed: int) -> Policy:
    space = env.action_space
    space.seed(seed)
    return lambda _obs: space.sample()
