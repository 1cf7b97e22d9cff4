"""The statistics every report uses, from scipy.stats rather than by hand: a binomial
proportion's Wilson interval, Spearman's rank correlation, and the spread of a figure
over campaign seeds."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats

__all__ = ["Spread", "spearman", "spread", "wilson_interval"]


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson score interval of ``successes`` out of ``trials`` (95 % by default,
    ``scipy.stats.binomtest(...).proportion_ci(method="wilson")``); ``(0, 1)`` for no
    trials."""
    if trials < 0 or not 0 <= successes <= trials:
        raise ValueError(f"need 0 <= successes <= trials, got successes={successes}, trials={trials}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must lie in (0, 1), got {confidence}")
    if trials == 0:
        return 0.0, 1.0
    ci = stats.binomtest(successes, trials).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)


def spearman(x: Sequence[float], y: Sequence[float]) -> float:
    """Spearman's rank correlation of ``x`` and ``y`` (``scipy.stats.spearmanr``, ties at
    their mean rank); NaN when either side is constant (no ranking to compare)."""
    if len(x) != len(y):
        raise ValueError(f"spearman needs sequences of one length, got {len(x)} and {len(y)}")
    if len(x) < 2 or np.ptp(np.asarray(x, dtype=float)) == 0 or np.ptp(np.asarray(y, dtype=float)) == 0:
        return math.nan
    return float(stats.spearmanr(x, y).statistic)


@dataclass(frozen=True)
class Spread:
    """A figure over seeds: its mean, sample standard deviation (NaN for one seed),
    smallest and largest value, over the seeds where it is defined (``n`` of them)."""

    mean: float
    std: float
    min: float
    max: float
    n: int

    def as_json(self) -> dict[str, float | int | None]:
        def clean(v: float) -> float | None:
            return None if math.isnan(v) else v

        return {
            "mean": clean(self.mean),
            "std": clean(self.std),
            "min": clean(self.min),
            "max": clean(self.max),
            "n": self.n,
        }


def spread(values: Sequence[float | None]) -> Spread:
    """The :class:`Spread` of ``values``, ignoring None and NaN."""
    v = np.array([x for x in values if x is not None and not math.isnan(x)], dtype=float)
    if v.size == 0:
        return Spread(math.nan, math.nan, math.nan, math.nan, 0)
    std = float(np.std(v, ddof=1)) if v.size > 1 else math.nan
    return Spread(float(v.mean()), std, float(v.min()), float(v.max()), int(v.size))
