"""Wall time of seed 000's 60-trial campaign, and the part of it spent inside mj_step,
measured in the same run.

    python benches/inhand_campaign.py [--workers 2]

In-process (one worker) every mj_step call is timed, so the campaign's time splits into
physics and everything else (rtloop, sensors, the Rust controller, recording, judging,
writing results). A second run with a process pool gives the wall time users see. The
last line is one JSON object: campaign_wall_s (in-process), physics_s, other_s,
other_over_physics (target < 1), per_trial_ms, and pool_wall_s with the worker count.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import mujoco

from regrasp.experiments.inhand import InHandExperiment, campaign
from regrasp.plants import two_finger_hand


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    experiment = InHandExperiment()

    physics_ns = [0]
    calls = [0]
    real_step = mujoco.mj_step

    def timed_step(model, data, nstep=1):
        start = time.perf_counter_ns()
        real_step(model, data, nstep=nstep)
        physics_ns[0] += time.perf_counter_ns() - start
        calls[0] += 1

    two_finger_hand.mujoco.mj_step = timed_step  # the plant looks it up on the module
    try:
        with tempfile.TemporaryDirectory() as d:
            start = time.perf_counter()
            store = campaign.run(experiment, Path(d) / "one", workers=1, progress=False)
            wall = time.perf_counter() - start
            n = len(store.stored())
    finally:
        two_finger_hand.mujoco.mj_step = real_step
    with tempfile.TemporaryDirectory() as d:
        start = time.perf_counter()
        campaign.run(experiment, Path(d) / "pool", workers=args.workers, progress=False)
        pool_wall = time.perf_counter() - start

    physics = physics_ns[0] * 1e-9
    other = wall - physics
    result = {
        "trials": n,
        "campaign_wall_s": round(wall, 3),
        "physics_s": round(physics, 3),
        "other_s": round(other, 3),
        "other_over_physics": round(other / physics, 3),
        "per_trial_ms": round(1e3 * wall / n, 2),
        "mj_step_calls": calls[0],
        "pool_wall_s": round(pool_wall, 3),
        "pool_workers": args.workers,
    }
    print(
        f"60 trials in-process: {wall:.2f} s = physics (mj_step) {physics:.2f} s + everything else {other:.2f} s "
        f"(ratio {other / physics:.2f}); {args.workers} workers: {pool_wall:.2f} s wall"
    )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
