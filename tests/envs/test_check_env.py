"""Every environment passes Gymnasium's own checker, with its spaces as documented."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import regrasp.envs
from regrasp.experiments.builtin import BUILTINS

from ._rollout import ENV_IDS, make


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_check_env_passes(env_id: str) -> None:
    env = make(env_id)
    with warnings.catch_warnings():
        # Advisory only: the actions are the actuators' own units and limits (not [-1, 1]),
        # and sensor readings without a saturation have no finite bound.
        warnings.filterwarnings("ignore", message=".*symmetric and normalized space.*")
        warnings.filterwarnings("ignore", message=".*observation space (minimum|maximum) value is.*infinity.*")
        check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_every_experiment_has_its_environment() -> None:
    builtin = sorted(e.name for e in BUILTINS)  # (other tests register toy experiments)
    assert sorted(cls.strategy.experiment for cls in regrasp.envs.ENVIRONMENTS.values()) == builtin
    for env_id in ENV_IDS:
        assert env_id in gymnasium.registry


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_spaces_hold_what_the_controller_reads(env_id: str) -> None:
    env = make(env_id)
    obs, _ = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    assert int(obs["time_ns"]) == 0
    period = env.unwrapped.strategy.control_period_ns(env.unwrapped.trial.params)
    for k in range(1, 4):
        obs, *_ = env.step(np.zeros(env.action_space.shape))
        assert env.observation_space.contains(obs)
        assert int(obs["time_ns"]) == k * period
    box = env.action_space
    assert isinstance(box, gymnasium.spaces.Box) and box.dtype == np.float64
    assert np.all(box.low < box.high) and np.all(np.isfinite(box.low)) and np.all(np.isfinite(box.high))
    env.close()


def test_action_bounds_are_the_actuator_limits() -> None:
    from regrasp.plants import vx300s

    inhand = make("regrasp/InHand-v0")
    limit = inhand.unwrapped.trial.params.controller.torque_limit
    assert np.all(inhand.action_space.high == limit) and np.all(inhand.action_space.low == -limit)
    throw = make("regrasp/ThrowCatch-v0")
    assert np.array_equal(throw.action_space.high[:6], vx300s.TORQUE_LIMITS)
    assert throw.action_space.low[6] == vx300s.GRIPPER_CLOSED and throw.action_space.high[6] == vx300s.GRIPPER_OPEN
    for env in (inhand, throw):
        env.close()


def test_the_camera_fields_say_when_a_frame_is_there() -> None:
    env = make("regrasp/InHand-v0")
    obs, _ = env.reset(seed=0)
    assert int(obs["camera_valid"]) == 0 and int(obs["camera_frame_ns"]) == -1
    for _ in range(10):
        obs, *_ = env.step(np.zeros(4))
    assert int(obs["camera_valid"]) == 1
    assert 0 <= int(obs["camera_frame_ns"]) < int(obs["time_ns"])  # exposed before, seen after its latency
    env.close()
