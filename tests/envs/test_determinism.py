"""The same seed and options give the same episode, bit for bit: alone and in a vector."""

from __future__ import annotations

import hashlib

import gymnasium
import numpy as np
import pytest

import regrasp.envs

from ._rollout import ENV_IDS, digest, make, random_policy, rollout

STEPS = 150


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_same_seed_same_episode(env_id: str) -> None:
    env = make(env_id)
    first = rollout(env, random_policy(env, 1), seed=11, steps=STEPS)
    other = rollout(env, random_policy(env, 1), seed=12, steps=STEPS)
    again = rollout(env, random_policy(env, 1), seed=11, steps=STEPS)
    assert first[0] == again[0]
    assert first[0] != other[0]
    env.close()


def test_a_fresh_env_repeats_a_seeded_episode() -> None:
    a, b = make("regrasp/Scoop-v0"), make("regrasp/Scoop-v0")
    assert (
        rollout(a, random_policy(a, 5), seed=7, steps=STEPS)[0]
        == rollout(b, random_policy(b, 5), seed=7, steps=STEPS)[0]
    )
    a.close()
    b.close()


def test_options_pick_the_campaign_trial() -> None:
    env = make("regrasp/InHand-v0")
    spec = env.unwrapped.trials[5]
    _, info = env.reset(options={"trial": 5})
    assert info["trial"] == 5 and int(info["seed"]) == spec.seed and env.unwrapped.trial.seed == spec.seed
    _, info = env.reset(seed=99, options={"key": dict(spec.key)})
    assert info["trial"] == 5 and int(info["seed"]) == 99
    with pytest.raises(ValueError, match="options"):
        env.reset(options={"trial": len(env.unwrapped.trials)})
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"object": "A"})
    env.close()


@pytest.mark.parametrize("env_id", ["regrasp/InHand-v0", "regrasp/Spin-v0"])
def test_sync_vector_env_is_deterministic_and_matches_single_envs(env_id: str) -> None:
    def run() -> tuple[str, list[str]]:
        envs = gymnasium.vector.SyncVectorEnv([lambda: make(env_id) for _ in range(2)])
        envs.action_space.seed(4)
        obs, _ = envs.reset(seed=[21, 22])
        whole = hashlib.sha256()
        singles = [hashlib.sha256() for _ in range(2)]
        for step in range(STEPS):
            for i in range(2):
                digest(singles[i], {k: v[i] for k, v in obs.items()})
            digest(whole, obs)
            obs, reward, *_ = envs.step(np.zeros(envs.action_space.shape) if step % 2 else envs.action_space.sample())
            digest(whole, {}, float(np.sum(reward)))
        envs.close()
        return whole.hexdigest(), [s.hexdigest() for s in singles]

    first, again = run(), run()
    assert first == again
    # Sub-environment 0 alone, with seed 21 and zero actions on the odd steps, sees what
    # it saw in the vector up to its first random action: the observation at reset.
    single = make(env_id)
    obs, _ = single.reset(seed=21)
    h = hashlib.sha256()
    digest(h, obs)
    vector = gymnasium.vector.SyncVectorEnv([lambda: make(env_id) for _ in range(2)])
    vobs, _ = vector.reset(seed=[21, 22])
    h2 = hashlib.sha256()
    digest(h2, {k: v[0] for k, v in vobs.items()})
    assert h.hexdigest() == h2.hexdigest()
    vector.close()
    single.close()


def test_every_environment_vectorises() -> None:
    for env_id in ENV_IDS:
        envs = gymnasium.make_vec(env_id, num_envs=2, vectorization_mode="sync", quick=True)
        obs, _ = envs.reset(seed=0)
        assert envs.single_observation_space.contains({k: np.asarray(v[0]) for k, v in obs.items()})
        policy = regrasp.envs.expert(envs)
        for _ in range(5):
            obs, *_ = envs.step(policy(obs))
        envs.close()
