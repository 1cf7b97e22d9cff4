"""The figures a campaign is judged by, and their combination over evaluation seeds.

An experiment names its headline figures (:meth:`regrasp.experiments.protocol.Experiment.headline`)
from one run's summary: success counts (``successes`` of ``trials``), rank correlations of
its sweeps with the paper's (Spearman), and other values (times, iterations). One run's
``summary.json`` holds them under ``headline``, each success count with its 95 % Wilson
interval; a run over several seeds pools the counts (with their interval) and gives every
figure per seed, and each correlation and value as mean, spread, smallest and largest.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from regrasp.statistics import spread, wilson_interval

__all__ = ["Headline", "combine", "headline_block"]


@dataclass(frozen=True)
class Headline:
    """One run's headline figures, by name: ``successes`` as ``(successes, trials)``,
    ``correlations`` (Spearman with the paper, NaN where undefined) and ``values``
    (None where the run has none, e.g. no success to time)."""

    successes: Mapping[str, tuple[int, int]] = field(default_factory=dict)
    correlations: Mapping[str, float] = field(default_factory=dict)
    values: Mapping[str, float | None] = field(default_factory=dict)


def _finite(v: float | None) -> float | None:
    return None if v is None or math.isnan(v) else float(v)


def _success_entry(k: int, n: int) -> dict[str, Any]:
    lo, hi = wilson_interval(k, n)
    return {"successes": k, "trials": n, "rate": k / n if n else None, "ci95": [lo, hi]}


def headline_block(h: Headline) -> dict[str, Any]:
    """``summary.json``'s ``headline`` of one run."""
    return {
        "success": {name: _success_entry(k, n) for name, (k, n) in h.successes.items()},
        "spearman_with_paper": {name: _finite(r) for name, r in h.correlations.items()},
        "values": {name: _finite(v) for name, v in h.values.items()},
    }


def combine(seeds: Sequence[int], headlines: Sequence[Headline]) -> dict[str, Any]:
    """The headline of a run over ``seeds`` (one :class:`Headline` each, in order):
    pooled success counts with their Wilson interval and per-seed counts; per-seed
    correlations and values with their :func:`~regrasp.statistics.spread`."""
    if len(seeds) != len(headlines):
        raise ValueError(f"one headline per seed: {len(seeds)} seeds, {len(headlines)} headlines")
    success: dict[str, Any] = {}
    for name in _names(h.successes for h in headlines):
        counts = [h.successes.get(name) for h in headlines]
        k = sum(c[0] for c in counts if c is not None)
        n = sum(c[1] for c in counts if c is not None)
        per_seed = [
            {"seed": s, **_success_entry(*c)} if c is not None else {"seed": s, "successes": None}
            for s, c in zip(seeds, counts)
        ]
        success[name] = {**_success_entry(k, n), "per_seed": per_seed}
    correlations = {
        name: _per_seed(seeds, [h.correlations.get(name) for h in headlines])
        for name in _names(h.correlations for h in headlines)
    }
    values = {
        name: _per_seed(seeds, [h.values.get(name) for h in headlines]) for name in _names(h.values for h in headlines)
    }
    return {"success": success, "spearman_with_paper": correlations, "values": values}


def _per_seed(seeds: Sequence[int], values: Sequence[float | None]) -> dict[str, Any]:
    return {
        "per_seed": [{"seed": s, "value": _finite(v)} for s, v in zip(seeds, values)],
        **spread(values).as_json(),
    }


def _names(maps: Any) -> list[str]:
    """The keys of every mapping in ``maps``, in the order they first occur."""
    out: dict[str, None] = {}
    for m in maps:
        out.update(dict.fromkeys(m))
    return list(out)
