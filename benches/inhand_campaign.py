"""Wall time of the in-hand regrasping campaign (60 trials, "Dynamic In-Hand Regrasping
Using a High-Speed Robot Hand and High-Speed Vision"), and the part of it spent inside
mj_step, measured in the same run (:func:`regrasp.plants.physics.physics_ns`).

    python benches/inhand_campaign.py [--workers 2]

In-process (one worker) every physics step is timed, so the campaign's time splits into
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

from regrasp.experiments import registry
from regrasp.experiments.inhand import InHandConfig
from regrasp.experiments.protocol import CampaignOptions
from regrasp.plants.physics import physics_ns


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    experiment = InHandConfig()
    plugin = registry.get("inhand")

    with tempfile.TemporaryDirectory() as d:
        before = physics_ns()
        start = time.perf_counter()
        store = plugin.execute(experiment, Path(d) / "one", CampaignOptions(workers=1, progress=False)).store
        wall = time.perf_counter() - start
        physics = (physics_ns() - before) * 1e-9
        n = len(store.stored())
    with tempfile.TemporaryDirectory() as d:
        start = time.perf_counter()
        plugin.execute(experiment, Path(d) / "pool", CampaignOptions(workers=args.workers, progress=False))
        pool_wall = time.perf_counter() - start

    other = wall - physics
    result = {
        "trials": n,
        "campaign_wall_s": round(wall, 3),
        "physics_s": round(physics, 3),
        "other_s": round(other, 3),
        "other_over_physics": round(other / physics, 3),
        "per_trial_ms": round(1e3 * wall / n, 2),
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
