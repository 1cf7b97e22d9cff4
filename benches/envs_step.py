"""What one ``step`` of each environment costs, against the plant's bare physics in the
same run.

    python benches/envs_step.py              # 5 episodes per environment
    python benches/envs_step.py --repeats 9

Per environment (quick config, campaign trial 0, the expert's actions computed outside
the timer), each repeat runs one whole episode and measures

* ``step_us``: the wall time of ``env.step`` per step (the worker thread's trial tick:
  plant, sensors, the experiment's controller beside the policy, recorder; the hand-off
  between the threads; the observation and the reward);
* ``physics_us``: the host time inside ``mujoco.mj_step`` during the episode per step
  (:func:`regrasp.plants.physics.physics_ns`, the same run's count);
* ``trial_us``: the experiment's trial alone (``run_trial`` without a hook) per tick,
  its own physics share beside it (``trial_physics_us``).

The repeats of the four runs are interleaved, so that a noisy machine slows them alike.
It prints a table; the last line is one JSON object: per environment the medians over
the repeats with their spread (min, max), ``ratio_physics`` (step over bare physics)
and ``ratio_trial`` (step over the trial's own tick).
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from typing import Any

import gymnasium

import regrasp.envs
from regrasp.experiments import registry
from regrasp.plants.physics import physics_ns


def episode(env: gymnasium.Env[Any, Any], policy: Any) -> tuple[float, float, int]:
    """One expert episode of campaign trial 0: seconds inside step(), seconds of
    physics, steps."""
    obs, _ = env.reset(options={"trial": 0})
    physics0, inside, steps, done = physics_ns(), 0.0, 0, False
    while not done:
        action = policy(obs)
        start = time.perf_counter()
        obs, _, terminated, truncated, _ = env.step(action)
        inside += time.perf_counter() - start
        steps += 1
        done = terminated or truncated
    return inside, (physics_ns() - physics0) * 1e-9, steps


def trial(env: gymnasium.Env[Any, Any]) -> tuple[float, float]:
    """The same trial without the env (the expert's episode is this trial, tick for
    tick): seconds, seconds of physics."""
    spec = env.unwrapped.trials[0]  # type: ignore[attr-defined]
    experiment = registry.get(env.unwrapped.strategy.experiment)  # type: ignore[attr-defined]
    physics0, start = physics_ns(), time.perf_counter()
    type(experiment).trial_fn(spec.params, spec.seed)
    elapsed = time.perf_counter() - start
    return elapsed, (physics_ns() - physics0) * 1e-9


def spread(values: list[float]) -> dict[str, float]:
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    out: dict[str, Any] = {}
    print(
        f"{'environment':24} {'steps':>6} {'step us':>9} {'physics us':>11} {'x physics':>10} {'trial us':>9} {'x trial':>8}"
    )
    for env_id in regrasp.envs.ENVIRONMENTS:
        env = gymnasium.make(env_id, quick=True)
        policy = regrasp.envs.expert(env)
        samples: dict[str, list[float]] = {k: [] for k in ("step_us", "physics_us", "trial_us", "trial_physics_us")}
        episode(env, policy)  # warm-up
        steps = 0
        for _ in range(args.repeats):
            inside, physics, steps = episode(env, policy)
            alone, alone_physics = trial(env)
            samples["step_us"].append(inside / steps * 1e6)
            samples["physics_us"].append(physics / steps * 1e6)
            samples["trial_us"].append(alone / steps * 1e6)
            samples["trial_physics_us"].append(alone_physics / steps * 1e6)
        env.close()
        row = {name: spread(values) for name, values in samples.items()}
        ratio_physics = [s / p for s, p in zip(samples["step_us"], samples["physics_us"])]
        ratio_trial = [s / t for s, t in zip(samples["step_us"], samples["trial_us"])]
        row.update(steps=steps, ratio_physics=spread(ratio_physics), ratio_trial=spread(ratio_trial))
        out[env_id] = row
        print(
            f"{env_id:24} {steps:6d} {row['step_us']['median']:9.1f} {row['physics_us']['median']:11.1f} "
            f"{row['ratio_physics']['median']:10.2f} {row['trial_us']['median']:9.1f} {row['ratio_trial']['median']:8.2f}"
        )
    print(json.dumps({"repeats": args.repeats, "environments": out}))


if __name__ == "__main__":
    main()
