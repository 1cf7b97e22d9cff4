"""What one trial of a campaign is."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from regrasp.core.trial import Scalar


@dataclass(frozen=True)
class TrialSpec:
    """One trial: ``index`` orders the campaign; ``key`` names the trial in tables
    (object, setting, repetition, ...); ``params`` is the experiment's picklable trial
    config; ``seed`` the trial's own seed (see :func:`regrasp.core.seeds.trial_seed`)."""

    index: int
    key: Mapping[str, Scalar]
    params: Any
    seed: int
