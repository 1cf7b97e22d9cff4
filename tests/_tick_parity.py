"""What the native-tick parity tests share: a hook that forces a trial onto its Python
tick without changing it, and the bit-for-bit comparison of two trial results."""

from __future__ import annotations

import math
from typing import Any

from regrasp.core.trial import TrialResult


class PassThrough:
    """A hook that changes nothing: the trial runs its Python tick."""

    def __init__(self) -> None:
        self.ticks = 0

    def attach(self, plant: Any) -> None:
        pass

    def act(self, k: int, t_ns: int, measurements: tuple[Any, ...], command: Any) -> Any:
        self.ticks += 1
        return command


def assert_same(a: TrialResult, b: TrialResult) -> None:
    """The two results agree bit for bit: verdict, every metric (NaN where NaN), every series."""
    assert a.success == b.success and a.failure == b.failure
    assert a.metrics.keys() == b.metrics.keys()
    for k, v in a.metrics.items():
        w = b.metrics[k]
        assert v == w or (isinstance(v, float) and math.isnan(v) and math.isnan(w)), (k, v, w)
    assert a.series.keys() == b.series.keys() and a.series
    for k, v in a.series.items():
        assert v.tobytes() == b.series[k].tobytes(), k
