"""A campaign's wall time against the time spent inside physics, in the same run, for
every registered experiment.

    python benches/campaign_overhead.py [--trials 12] [--repeats 3] [--only inhand,scoop]

For each experiment a small campaign (``--trials`` of its trials, spread over its
settings) runs in this process through the campaign runner (trials, the run store's
rows and series; not the summary or the figures). Every physics step of every plant
goes through :func:`regrasp.plants.physics.step`, which counts its host time, so the
campaign's wall time splits into physics and everything else: the lockstep loop,
sensors, the Rust controllers through pyo3, recording, judging, writing results. The
target is ``other_over_physics <= 0.25``. Each campaign runs ``--repeats`` times, in
turns, and the medians are reported (the machine is noisy), with each run's ratio and
their spread (max - min, over the median). ``--trials`` defaults to 12 (it was 6, with
which one run on the 2-core VM gave spreads of 35 % for in-hand and 32 % for throw-catch;
with 12, spin's was 3-20 %, throw-catch's still 12-55 %: read the ratios of a shared
machine with their spread).

The table also gives the time the run store spent writing (its rows and series files,
flushed to disk per trial). The campaign writes on its writer thread
(:mod:`regrasp.campaign.writer`) while the next trial runs, so most of it overlaps the
trials and only what does not (the last trial's write, the writer's share of the GIL)
is part of ``other``. The last line is one JSON object mapping each
experiment's registered name to ``{"physics_s", "other_s", "other_over_physics",
"trials", "store_s"}`` (medians).
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from regrasp.campaign import RunStore, TrialSpec, run_campaign
from regrasp.core.trial import TrialResult
from regrasp.plants.physics import physics_ns


@dataclass(frozen=True)
class Campaign:
    """A small campaign of one experiment: its trials, trial function and store."""

    name: str
    specs: Sequence[TrialSpec]
    trial_fn: Callable[[Any, int], TrialResult]
    open_store: Callable[[Path], RunStore]


def campaigns(n: int) -> list[Campaign]:
    """A small campaign of every experiment in the registry: ``n`` of its trials
    (:meth:`~regrasp.experiments.protocol.Experiment.sample_specs`), its own store."""
    from regrasp.experiments import registry

    out = []
    for experiment in registry.experiments():
        config = experiment.config_model()
        specs = experiment.sample_specs(config, n)

        def open_store(path: Path, experiment: Any = experiment, config: Any = config) -> RunStore:
            store: RunStore = experiment.store(config, path)
            return store

        out.append(Campaign(experiment.name, specs, type(experiment).trial_fn, open_store))
    return out


@dataclass(frozen=True)
class Run:
    """Seconds of one in-process run of a campaign: its wall time, the part inside
    physics, and the part inside the run store (writing rows and series; part of
    ``other``)."""

    wall: float
    physics: float
    store: float

    @property
    def other(self) -> float:
        return self.wall - self.physics


def measure(campaign: Campaign) -> Run:
    """One in-process run of the campaign."""
    with tempfile.TemporaryDirectory() as d:
        store = campaign.open_store(Path(d) / campaign.name)
        in_store = [0]
        for name in ("append", "finalize"):
            setattr(store, name, _timed(getattr(store, name), in_store))
        physics_before = physics_ns()
        start = time.perf_counter_ns()
        run_campaign(campaign.specs, campaign.trial_fn, store, workers=1, progress=False)
        wall = time.perf_counter_ns() - start
        physics = physics_ns() - physics_before
    return Run(wall * 1e-9, physics * 1e-9, in_store[0] * 1e-9)


def _timed(method: Callable[..., None], total: list[int]) -> Callable[..., None]:
    def timed(*args: Any) -> None:
        start = time.perf_counter_ns()
        method(*args)
        total[0] += time.perf_counter_ns() - start

    return timed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=12, help="trials per experiment (default 12)")
    parser.add_argument("--repeats", type=int, default=3, help="runs of each campaign, in turns (default 3)")
    parser.add_argument("--only", default="", help="comma-separated experiment names (default: all)")
    args = parser.parse_args()
    chosen = [c for c in campaigns(args.trials) if not args.only or c.name in args.only.split(",")]
    for c in chosen:  # warm up: imports, first model compiles
        run_trial = c.trial_fn
        run_trial(c.specs[0].params, c.specs[0].seed)
    runs: dict[str, list[Run]] = {c.name: [] for c in chosen}
    for _ in range(args.repeats):
        for c in chosen:
            runs[c.name].append(measure(c))
    result: dict[str, dict[str, float | int]] = {}
    print(
        f"{'experiment':12} {'trials':>6} {'wall s':>8} {'physics s':>10} {'other s':>8} {'of it store s':>14} "
        f"{'other/physics':>14}"
    )
    for c in chosen:
        rs = runs[c.name]
        physics = statistics.median(r.physics for r in rs)
        other = statistics.median(r.other for r in rs)
        ratio = statistics.median(r.other / r.physics for r in rs)
        store = statistics.median(r.store for r in rs)
        result[c.name] = {
            "physics_s": round(physics, 4),
            "other_s": round(other, 4),
            "other_over_physics": round(ratio, 3),
            "trials": len(c.specs),
            "store_s": round(store, 4),
        }
        each = [r.other / r.physics for r in rs]
        ratios = ", ".join(f"{x:.3f}" for x in each)
        spread = (max(each) - min(each)) / ratio if ratio else 0.0
        print(
            f"{c.name:12} {len(c.specs):6d} {statistics.median(r.wall for r in rs):8.3f} {physics:10.3f} "
            f"{other:8.3f} {store:14.3f} {ratio:14.3f}   (runs: {ratios}; spread {spread:.0%})"
        )
    print(json.dumps(result))


if __name__ == "__main__":
    main()
