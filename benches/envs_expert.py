"""The papers' controllers as experts in their environments, beside the campaign, on one
evaluation seed.

    python benches/envs_expert.py              # campaign seed 150
    python benches/envs_expert.py --seed 151

Per environment, a campaign of seed ``--seed`` with 20 or more trials (CONFIGS: the
quick campaign, widened where it has fewer): every trial is run twice,

* by the expert (:func:`regrasp.envs.expert`) in the environment
  (``reset(options={"trial": i})``: the campaign's trial ``i`` with its own seed), the
  verdict read from the last step's ``info``;
* by the experiment's trial function on the same spec and seed (what the campaign
  runner runs for each trial: the campaign's own result).

It prints the successes of each with their 95 % Wilson intervals
(:func:`regrasp.statistics.wilson_interval`), whether the expert's rate lies in the
campaign's interval, and in how many trials the two gave the same result (verdict and
every metric). The last line is one JSON object with the same figures.

The throw's environment draws its episodes from the experiment's main stage by default
(evaluation throws with randomised grasps, the arm's true model, no residual:
``ThrowCatchPlugin.sample_specs``), which the paper's controller does not catch without
its refinement; the row ``ThrowCatch-v0 (refined)`` gives the environment the staged
campaign's own evaluation throws instead (``trials=``: the identified arm model and the
residual its refinement rounds converged to, from ``ThrowCatchPlugin.fault_specs``, which
runs the identification and the refinement first, in a temporary directory).
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile
import time
from pathlib import Path
from typing import Any

import gymnasium

import regrasp.envs
from regrasp.experiments import registry
from regrasp.statistics import wilson_interval

#: Config fields over the quick campaign's, for 20 or more trials each.
CONFIGS: dict[str, dict[str, Any]] = {
    "regrasp/InHand-v0": {"repetitions": 2},  # 3 cubes x 4 positions x 2
    "regrasp/ThrowCatch-v0": {"evaluation_trials": 10},  # 2 objects x 10 throws
    "regrasp/Scoop-v0": {},  # the quick campaign's 26 settings
    "regrasp/FourFinger-v0": {"repetitions": 3},
    "regrasp/Spin-v0": {"trials": 5},  # 2 methods x 2 targets x 5
}


def same(a: dict[str, Any], b: dict[str, Any]) -> bool:
    def equal(x: Any, y: Any) -> bool:
        return (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y)) or x == y

    return a.keys() == b.keys() and all(equal(a[k], b[k]) for k in a)


def expert_episode(env: gymnasium.Env[Any, Any], policy: Any, index: int) -> dict[str, Any]:
    obs, _ = env.reset(options={"trial": index})
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(policy(obs))
        done = terminated or truncated
    return info


def block(successes: int, trials: int) -> dict[str, Any]:
    low, high = wilson_interval(successes, trials)
    return {"successes": successes, "trials": trials, "rate": successes / trials, "ci95": [low, high]}


def refined_throws(seed: int, n: int) -> list[Any]:
    """The staged throw campaign's ``n`` evaluation throws (module docs)."""
    experiment = registry.get("throwcatch")
    config, _ = experiment.load_config(None, {**experiment.quick, "seed": seed})
    with tempfile.TemporaryDirectory() as workdir:
        return list(experiment.fault_specs(config, n, Path(workdir)))


def evaluate(env_id: str, seed: int, trials: list[Any] | None = None) -> dict[str, Any]:
    env = gymnasium.make(env_id, quick=True, config={**CONFIGS[env_id], "seed": seed}, trials=trials)
    policy = regrasp.envs.expert(env)
    experiment = registry.get(env.unwrapped.strategy.experiment)  # type: ignore[attr-defined]
    trials = env.unwrapped.trials  # type: ignore[attr-defined]
    expert_ok = campaign_ok = identical = 0
    start = time.perf_counter()
    for position, spec in enumerate(trials):
        info = expert_episode(env, policy, position)
        result = type(experiment).trial_fn(spec.params, spec.seed)
        expert_ok += bool(info["success"])
        campaign_ok += bool(result.success)
        identical += (
            info["success"] == result.success
            and info["failure"] == (result.failure or "")
            and same(info["metrics"], dict(result.metrics))
        )
    env.close()
    expert, campaign = block(expert_ok, len(trials)), block(campaign_ok, len(trials))
    low, high = campaign["ci95"]
    return {
        "expert": expert,
        "campaign": campaign,
        "expert_in_campaign_ci": low <= expert["rate"] <= high,
        "identical_trials": identical,
        "seconds": time.perf_counter() - start,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=150, help="the campaign seed (a development seed)")
    args = parser.parse_args()
    out = {}
    print(f"campaign seed {args.seed}")
    print(
        f"{'environment':32} {'n':>3} {'expert':>7} {'95 % CI':>15} {'campaign':>9} {'95 % CI':>15} {'in CI':>6} {'same':>5}"
    )
    runs: list[tuple[str, str, list[Any] | None]] = [(env_id, env_id, None) for env_id in regrasp.envs.ENVIRONMENTS]
    runs.insert(2, ("regrasp/ThrowCatch-v0 (refined)", "regrasp/ThrowCatch-v0", refined_throws(args.seed, 20)))
    for name, env_id, trials in runs:
        row = out[name] = evaluate(env_id, args.seed, trials)
        e, c = row["expert"], row["campaign"]
        print(
            f"{name:32} {e['trials']:3d} {e['successes']:3d}/{e['trials']:<3d} "
            f"[{e['ci95'][0]:.2f}, {e['ci95'][1]:.2f}]    {c['successes']:3d}/{c['trials']:<3d} "
            f"[{c['ci95'][0]:.2f}, {c['ci95'][1]:.2f}] {row['expert_in_campaign_ci']!s:>6} "
            f"{row['identical_trials']:2d}/{e['trials']}"
        )
    print(json.dumps({"seed": args.seed, "environments": out}))


if __name__ == "__main__":
    main()
