"""Whole episodes under a policy that is not the expert, and the asynchronous vector form."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import regrasp.envs

from ._rollout import ENV_IDS, make, rollout


@pytest.mark.slow
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_a_zero_action_episode_ends_with_a_verdict(env_id: str) -> None:
    env = make(env_id)
    zero = np.clip(np.zeros(env.action_space.shape), env.action_space.low, env.action_space.high)
    _, steps, info = rollout(env, lambda _obs: zero, options={"trial": 0})
    strategy, params = env.unwrapped.strategy, env.unwrapped.trial.params
    assert steps <= strategy.time_limit_ns(params) // strategy.control_period_ns(params) + 1
    assert isinstance(info["success"], bool) and isinstance(info["metrics"], dict)
    assert not info["success"]  # nothing regrasps with its motors off
    env.close()


def test_an_open_ended_trial_is_truncated_at_its_time_limit() -> None:
    # Finger gaiting takes 20-40 s to turn the disk; cut at 1 s, its trial ends there.
    env = make("regrasp/Spin-v0", config={"gaiting_max_duration": 1.0})
    policy = regrasp.envs.expert(env)
    obs, _ = env.reset(options={"key": {"method": "gaiting"}})
    terminated = truncated = False
    while not (terminated or truncated):
        obs, _, terminated, truncated, info = env.step(policy(obs))
    assert truncated and not terminated and not info["success"]
    assert int(obs["time_ns"]) == 1_000_000_000 - 1_000_000  # the last tick before the limit
    env.close()


@pytest.mark.slow
def test_async_vector_env_gives_the_sync_episodes() -> None:
    def successes(mode: str) -> list[bool]:
        envs = gymnasium.make_vec("regrasp/Scoop-v0", num_envs=2, vectorization_mode=mode, quick=True)
        policy = regrasp.envs.expert(envs)
        obs, _ = envs.reset(seed=[3, 4], options={"trial": 1})
        done = np.zeros(2, dtype=bool)
        out = [False, False]
        while not done.all():
            obs, _, terminated, truncated, info = envs.step(policy(obs))
            for i in np.flatnonzero((terminated | truncated) & ~done):
                out[i] = bool(info["success"][i])
            done |= terminated | truncated
        envs.close()
        return out

    assert successes("async") == successes("sync")
