"""Wall time of one scoop trial, against the bare physics of the same trial.

    python benches/scoop_trial.py              # time trials of the default config
    python benches/scoop_trial.py --calibrate I   # thumb gains giving Table I's v_x (seed 0)
    python benches/scoop_trial.py --calibrate II  # ... and Table II's v-experiments' v_x

A trial is the plant (MuJoCo), the encoders, the Rust controller called once per tick
through pyo3, and the judge. The reference, run after each trial, replays the trial's
own commands (torques and arm reference, tick by tick) on a fresh copy of the same scene:
the same physics, contacts included, with no sensors, controller or judge. The ratio
says what they add to MuJoCo's own cost. The last line printed is one JSON object:
trial_ms (median wall time per trial), physics_ms (median of the replays), ratio (trial
over physics), sim_s (simulated seconds per trial), controller_us (median of one
ScoopController.update from Python, including the pyo3 call) and trials.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from scipy.optimize import brentq

from _timing import median_ns
from regrasp import _native
from regrasp.campaign import TrialSpec
from regrasp.core.trial import TrialResult
from regrasp.experiments.scoop import TABLE_I, TABLE_II, ScoopTrial, campaign, run_trial
from regrasp.experiments.scoop.trial import build_scene


def replay(config: ScoopTrial, seed: int, result: TrialResult) -> float:
    """Seconds to replay `result`'s commands on a fresh scene of the same trial."""
    scene = build_scene(config, seed)
    plant = scene.plant
    nstep = round(1.0 / (config.control_rate * config.timestep))
    torques = np.stack([result.series[f"torque_{i}"] for i in range(4)], axis=1)
    arm_z, arm_v = result.series["arm_z"], result.series["arm_v"]
    start = time.perf_counter()
    for k in range(len(arm_z) - 1):  # the trial stops before applying its last command
        plant.step(torques[k], scene.z0 + arm_z[k], arm_v[k], nstep)
    elapsed = time.perf_counter() - start
    # The same commands on the same scene give the same physics.
    assert abs(plant.card_position()[2] - result.series["card_z"][-1]) < 1e-9
    return elapsed


def bench(trials: int) -> dict[str, float | int]:
    config = ScoopTrial()
    run_trial(config, 0)  # warm up
    trial_s, physics_s, sim = [], [], []
    for seed in range(trials):
        start = time.perf_counter()
        result = run_trial(config, seed)
        trial_s.append(time.perf_counter() - start)
        sim.append(float(result.metrics["duration"]))
        physics_s.append(replay(config, seed, result))
    plan = config.plan
    ctl = _native.ScoopController(plan)
    q = plan.approach()
    clock = [0]  # the loop's clock, integer ns

    def tick() -> None:
        clock[0] += 1_000_000
        if clock[0] > 150_000_000:
            ctl.reset()
            clock[0] = 0
        ctl.update(clock[0], q)

    controller_ns = median_ns(tick, number=2000, repeat=15)
    trial_ms = statistics.median(trial_s) * 1e3
    physics_ms = statistics.median(physics_s) * 1e3
    return {
        "trial_ms": round(trial_ms, 1),
        "physics_ms": round(physics_ms, 1),
        "ratio": round(trial_ms / physics_ms, 2),
        "sim_s": round(statistics.median(sim), 3),
        "controller_us": round(controller_ns / 1e3, 2),
        "trials": trials,
    }


def calibrate(table: str, campaign_seed: int, trials: int) -> None:
    """Thumb strike gains at which the strike reaches each v_x of the v-experiments of
    Table `table` ("I": the single digit; "II": both digits, alpha 55 deg, d 15 mm): the
    mean v_x over the first `trials` trials of that setting in the campaign of
    `campaign_seed` (a calibration seed: the same trial seeds as ``regrasp run scoop
    --seed 0 --calibration-seed``), the root found by :func:`scipy.optimize.brentq` on the
    gain, under the campaign's default (realistic) loop."""
    settings = (TABLE_I if table == "I" else TABLE_II)["v"]
    specs = [
        s for s in campaign.specs(30, 0, seed=campaign_seed) if s.key["table"] == table and s.key["trial"] < trials
    ]
    for i, setting in enumerate(settings):
        target = setting["paper_vx"]
        mine = [s for s in specs if s.key["sweep"] == "v" and s.key["setting"] == i]
        seen: dict[float, float] = {}

        def vx(gain: float, mine: list[TrialSpec] = mine, seen: dict[float, float] = seen) -> float:
            if gain not in seen:
                runs = [run_trial(s.params.model_copy(update={"strike_gains": (50.0, gain)}), s.seed) for s in mine]
                seen[gain] = float(np.mean([r.metrics["vx"] for r in runs]))
            return seen[gain]

        # The bracket: Table I: half the table's gain to it (the realistic loop strikes
        # faster than the ideal one it was found under); Table II: +-7 % about the gain in
        # the table; widened if the root is outside it.
        old = float(setting["strike_gains"][1])
        lo, hi = (max(2.0, 0.5 * old), old) if table == "I" else (0.93 * old, 1.07 * old)
        if (vx(lo) - target) * (vx(hi) - target) > 0:
            lo, hi = 2.0, 150.0
        gain = brentq(lambda g, target=target: vx(g) - target, lo, hi, xtol=0.05)
        print(
            f"Table {table} v_x {target:.2f} m/s: thumb gain {gain:.2f}, rounded {round(gain, 1)} "
            f"(gives {vx(round(gain, 1)):.4f} m/s over {len(mine)} trials)",
            flush=True,
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument(
        "--calibrate", choices=("I", "II"), help="find the thumb gains of Table I's (or II's) v_x instead"
    )
    parser.add_argument("--campaign-seed", type=int, default=0, help="calibration campaign seed of --calibrate")
    parser.add_argument("--calibration-trials", type=int, default=30, help="trials per setting of --calibrate")
    args = parser.parse_args()
    if args.calibrate:
        calibrate(args.calibrate, args.campaign_seed, trials=args.calibration_trials)
        return
    result = bench(args.trials)
    print(
        f"one trial          {result['trial_ms']:8.1f} ms wall for {result['sim_s']} s simulated (median of {args.trials})"
    )
    print(f"its physics alone  {result['physics_ms']:8.1f} ms (replayed)   ratio trial/physics {result['ratio']:.2f}")
    print(f"controller tick    {result['controller_us']:8.2f} us from Python")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
