"""Shared set-up of the throw-and-catch tests: the identified arm model (computed once
per test process) and a converged throw of the cube."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from regrasp.experiments.throwcatch import campaign
from regrasp.experiments.throwcatch.config import ThrowCatchConfig, ThrowCatchTrial
from regrasp.experiments.throwcatch.trial import run_trial
from regrasp.experiments.throwcatch.vision import ZERO, VisionError, next_residual


@lru_cache(maxsize=1)
def identified() -> dict[str, Any]:
    return campaign.identify(ThrowCatchConfig())


def trial(obj: int = 0, residual: tuple[float, float, float] = ZERO, **changes: Any) -> ThrowCatchTrial:
    e = ThrowCatchConfig()
    t = e.trial(
        e.objects[obj], residual=residual, randomize_grasp=False, model_parameters=tuple(identified()["parameters"])
    )
    return t.model_copy(update=changes) if changes else t


@lru_cache(maxsize=2)
def converged_residual(obj: int = 0, iterations: int = 3, seed: int = 11) -> tuple[float, float, float]:
    """The residual after a few refinement throws (vision errors only, as the campaign)."""
    r = ZERO
    spec = ThrowCatchConfig().refinement
    for k in range(iterations):
        result = run_trial(trial(obj, r), seed + k)
        r = next_residual(r, VisionError.from_metrics(result.metrics), spec)
    return r
