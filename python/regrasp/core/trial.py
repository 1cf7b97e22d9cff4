"""What one trial of any experiment returns.

A trial is a pure function of (config, seed): ``run_trial(config, seed) -> TrialResult``
(its randomness from :mod:`regrasp.core.seeds`). Every trial runs its plant,
sensors and controller on the one lockstep driver, :mod:`regrasp.experiments.lockstep`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

Scalar = bool | int | float | str


@dataclass(frozen=True)
class TrialResult:
    """The outcome of one trial, as judged from ground truth.

    key:     what identifies the trial in its campaign (e.g. object, setting, repetition).
    success: the judge's verdict.
    metrics: flat scalar columns for the campaign's one-row-per-trial table
             (completion time, errors, ...), SI units and radians unless the name says
             otherwise (``*_deg``).
    failure: the class of failure when ``success`` is false (e.g. "drift_x"), else None.
    series:  per-trial time series, each a 1-D array; ``series["t"]`` is the time axis.
    """

    key: Mapping[str, Scalar]
    success: bool
    metrics: Mapping[str, Scalar] = field(default_factory=dict)
    failure: str | None = None
    series: Mapping[str, npt.NDArray[np.float64]] = field(default_factory=dict)
