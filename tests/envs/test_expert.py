"""The expert: the strategy's Rust controller on the observation, which gives the
experiment's trial exactly."""

from __future__ import annotations

import math
from typing import Any

import gymnasium
import numpy as np
import pytest

import regrasp.envs
from regrasp.experiments import registry

from ._rollout import ENV_IDS, make, rollout


def _same_metrics(a: dict[str, Any], b: dict[str, Any]) -> bool:
    def same(x: Any, y: Any) -> bool:
        return (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y)) or x == y

    return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)


def _check_trial(env: gymnasium.Env[Any, Any], index: int) -> None:
    _, steps, info = rollout(env, regrasp.envs.expert(env), options={"trial": index})
    spec = env.unwrapped.trials[index]
    experiment = registry.get(env.unwrapped.strategy.experiment)
    result = type(experiment).trial_fn(spec.params, spec.seed)
    assert info["success"] == result.success
    assert info["failure"] == (result.failure or "")
    assert _same_metrics(info["metrics"], dict(result.metrics))
    assert steps > 1


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_expert_gives_the_experiments_trial(env_id: str) -> None:
    env = make(env_id)
    _check_trial(env, 0)
    env.close()


@pytest.mark.slow
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_expert_gives_every_quick_trial(env_id: str) -> None:
    env = make(env_id)
    for index in range(len(env.unwrapped.trials)):
        _check_trial(env, index)
    env.close()


def test_reward_is_the_verdict_and_a_potential_difference() -> None:
    env = make("regrasp/InHand-v0", shaping=0.5)
    policy = regrasp.envs.expert(env)
    obs, _ = env.reset(options={"trial": 0})
    phi0 = env.unwrapped._phi
    total, done = 0.0, False
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += float(reward)
        done = terminated or truncated
    assert terminated and not truncated  # a fixed-length trial: the judge reads it whole
    assert total == pytest.approx(float(info["success"]) + 0.5 * (info["potential"] - phi0))
    assert -1.0 <= info["potential"] <= 0.0
    env.close()


def test_an_open_ended_trial_ends_by_its_rule_or_its_limit() -> None:
    env = make("regrasp/ThrowCatch-v0")
    _, steps, info = rollout(env, regrasp.envs.expert(env), options={"trial": 0})
    limit = env.unwrapped.strategy.time_limit_ns(env.unwrapped.trial.params) // 1_000_000
    assert steps < limit  # ended after the planned apex, before the 4 s limit
    # A policy that never throws: the controller beside it still plans the throw from the
    # camera and the episode ends by the experiment's rule, unsuccessful.
    _, steps, info = rollout(env, lambda _obs: np.zeros(7) + env.action_space.low * 0, options={"trial": 0})
    assert not info["success"]
    env.close()


def test_the_vector_expert_rolls_out_each_sub_environment() -> None:
    envs = gymnasium.vector.SyncVectorEnv([lambda: make("regrasp/Scoop-v0") for _ in range(2)])
    policy = regrasp.envs.expert(envs)
    obs, _ = envs.reset(seed=[1, 2], options={"trial": 0})
    done = np.zeros(2, dtype=bool)
    successes: dict[int, bool] = {}
    while not done.all():
        obs, _, terminated, truncated, info = envs.step(policy(obs))
        for i in np.flatnonzero((terminated | truncated) & ~done):
            successes[int(i)] = bool(info["success"][i])
        done |= terminated | truncated
    single = make("regrasp/Scoop-v0")
    for i, seed in enumerate((1, 2)):
        assert (
            rollout(single, regrasp.envs.expert(single), seed=seed, options={"trial": 0})[2]["success"] == successes[i]
        )
    envs.close()
    single.close()
