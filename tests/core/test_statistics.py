"""regrasp.statistics (scipy.stats underneath) against closed forms and published values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from regrasp.statistics import spearman, spread, wilson_interval

#: The two-sided 95 % normal quantile (tables), independent of scipy.
Z_95 = 1.959963984540054


@pytest.mark.parametrize(("k", "n"), [(0, 20), (1, 29), (8, 10), (81, 263), (12, 12), (5, 7), (297, 300)])
def test_wilson_bounds_solve_the_score_equation(k: int, n: int) -> None:
    """Each bound p of the Wilson interval solves (k/n - p)^2 = z^2 p (1 - p) / n (the
    score test at its 5 % edge), except a bound clipped at 0 or 1 (k = 0 or k = n)."""
    lo, hi = wilson_interval(k, n)
    assert 0.0 <= lo <= k / n <= hi <= 1.0
    for p in (lo, hi):
        if (p == 0.0 and k == 0) or (p == 1.0 and k == n):
            continue
        assert (k / n - p) ** 2 == pytest.approx(Z_95 * Z_95 * p * (1 - p) / n, rel=1e-9)


def test_wilson_against_published_values() -> None:
    """Newcombe (1998), Table I, method 3 (score interval without continuity correction)."""
    for (k, n), (lo, hi) in {(81, 263): (0.2553, 0.3662), (15, 148): (0.0624, 0.1605), (0, 20): (0.0, 0.1611)}.items():
        assert wilson_interval(k, n) == pytest.approx((lo, hi), abs=6e-5), (k, n)
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError, match="successes=3, trials=2"):
        wilson_interval(3, 2)


def _pearson_of_ranks(x: list[float], y: list[float]) -> float:
    """Spearman by its definition, for values without ties: Pearson's r of the ranks."""
    rx = np.argsort(np.argsort(x)).astype(float)
    ry = np.argsort(np.argsort(y)).astype(float)
    return float(np.corrcoef(rx, ry)[0, 1])


def test_spearman_is_the_pearson_correlation_of_ranks() -> None:
    rng = np.random.default_rng(5)
    for _ in range(20):
        x, y = rng.normal(size=7).tolist(), rng.normal(size=7).tolist()
        assert spearman(x, y) == pytest.approx(_pearson_of_ranks(x, y), abs=1e-12)
    assert spearman([1, 2, 3], [3, 2, 1]) == pytest.approx(-1.0)
    # Ties take their mean rank: ranks (1, 2.5, 2.5, 4) against (1, 2, 3, 4): r = 3 / sqrt(10).
    assert spearman([1, 2, 2, 3], [1, 2, 3, 4]) == pytest.approx(3 / math.sqrt(10))


def test_spearman_of_a_constant_side_is_nan() -> None:
    assert math.isnan(spearman([0, 0, 0], [1, 2, 3]))
    with pytest.raises(ValueError, match="one length, got 2 and 3"):
        spearman([1, 2], [1, 2, 3])


def test_spread_skips_undefined_values() -> None:
    s = spread([1.0, None, 3.0, math.nan])
    assert (s.mean, s.min, s.max, s.n) == (2.0, 1.0, 3.0, 2)
    assert s.std == pytest.approx(math.sqrt(2.0))
    assert spread([]).n == 0 and math.isnan(spread([4.0]).std)
