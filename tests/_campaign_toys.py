"""Toy trial functions for the campaign runner's tests (module level, so that spawned
workers can import them)."""

from __future__ import annotations

import numpy as np

from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult


def noisy_square(params: dict, seed: int) -> TrialResult:
    """A trial whose result depends only on its parameters and seed; index 3 breaks."""
    if params["x"] == 3:
        raise RuntimeError("the plant exploded")
    (rng,) = trial_rngs(seed, 1)
    value = params["x"] ** 2 + rng.normal()
    return TrialResult(
        key={"x": params["x"]},
        success=value > 5,
        metrics={"value": float(value)},
        failure=None if value > 5 else "small",
        series={"t": np.arange(3.0), "v": np.full(3, value)},
    )
