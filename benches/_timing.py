"""Shared timing helpers of the Python benchmarks: medians of repeated timeit runs."""

from __future__ import annotations

import json
import pathlib
import statistics
import timeit
from collections.abc import Callable


def median_ns(fn: Callable[[], object], *, number: int = 20_000, repeat: int = 15) -> float:
    """Median over `repeat` runs of the mean time of one call, in nanoseconds."""
    fn()  # warm up
    runs = timeit.repeat(fn, number=number, repeat=repeat)
    return statistics.median(runs) / number * 1e9


def interleaved_median_ns(
    fns: dict[str, Callable[[], object]], *, number: int = 20_000, repeat: int = 15
) -> dict[str, float]:
    """Like :func:`median_ns` for several functions, run in turns so that a noisy machine
    slows them alike."""
    for fn in fns.values():
        fn()
    samples: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(repeat):
        for name, fn in fns.items():
            samples[name].append(timeit.timeit(fn, number=number) / number * 1e9)
    return {name: statistics.median(values) for name, values in samples.items()}


def criterion_median_ns(name: str) -> float | None:
    """Criterion's median for bench `name` from its last `cargo bench` run, if any."""
    path = pathlib.Path(__file__).resolve().parents[1] / "target" / "criterion" / name / "new" / "estimates.json"
    if not path.is_file():
        return None
    return float(json.loads(path.read_text())["median"]["point_estimate"])
