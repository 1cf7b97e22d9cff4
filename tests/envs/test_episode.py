"""The episode's worker thread: abandoned on reset and close, errors raised in the
caller's thread, render at the observation's instant."""

from __future__ import annotations

import gc
import threading
import time

import numpy as np
import pytest

import regrasp.envs

from ._rollout import make


def _workers() -> int:
    return sum(t.name.startswith("regrasp-") for t in threading.enumerate())


def test_reset_and_close_end_the_running_trial() -> None:
    before = _workers()
    env = make("regrasp/InHand-v0")
    env.reset(seed=1)
    for _ in range(3):
        env.step(np.zeros(4))
    assert _workers() == before + 1
    env.reset(seed=2)
    assert _workers() == before + 1
    env.close()
    assert _workers() == before


def test_a_dropped_env_ends_its_trial() -> None:
    before = _workers()
    env = make("regrasp/Spin-v0")
    env.reset(seed=1)
    env.step(np.zeros(4))
    del env
    gc.collect()
    for _ in range(100):
        if _workers() == before:
            break
        time.sleep(0.01)
    assert _workers() == before


def test_step_needs_a_reset() -> None:
    env = make("regrasp/Scoop-v0")
    with pytest.raises(RuntimeError, match="reset"):
        env.unwrapped.step(np.zeros(6))
    env.close()


def test_a_trial_error_reaches_the_caller() -> None:
    env = make("regrasp/InHand-v0", config={"engine": "rapier"})
    with pytest.raises(ValueError, match="MuJoCo plant only"):
        env.reset(seed=0)
    env.close()


def test_bad_arguments_are_refused() -> None:
    with pytest.raises(ValueError, match="render_mode"):
        regrasp.envs.InHandEnv(quick=True, render_mode="human")
    with pytest.raises(ValueError, match="shaping"):
        make("regrasp/InHand-v0", shaping=-1.0)


def test_rgb_array_renders_the_plant() -> None:
    env = make("regrasp/InHand-v0", render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    try:
        frame = env.render()
    except Exception as e:  # no GL on this machine
        pytest.skip(f"no offscreen GL: {e}")
    assert frame is not None and frame.shape == (48, 64, 3) and frame.dtype == np.uint8
    for _ in range(200):
        env.step(np.zeros(4))
    later = env.render()
    assert later is not None and later.shape == frame.shape
    env.close()
