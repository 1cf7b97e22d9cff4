"""The judge's decision on one trial, the same type for every experiment.

A judge reads ground truth only (never the controller's beliefs) and returns a
:class:`Verdict`: success, the class of failure when it failed, and what it measured,
which become the trial's metric columns in ``trials.csv``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from regrasp.core.trial import Scalar

__all__ = ["Verdict"]


@dataclass(frozen=True)
class Verdict:
    """``success`` and ``failure`` (None exactly when successful: the experiment's own
    failure class otherwise, e.g. ``"catching"`` or ``"drift_x"``), and the judge's
    ``measured`` quantities by column name (SI units, ``*_deg`` in degrees)."""

    success: bool
    failure: str | None
    measured: Mapping[str, Scalar] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.success != (self.failure is None):
            raise ValueError(
                f"a verdict has a failure class exactly when it is not a success, got "
                f"success={self.success}, failure={self.failure!r}"
            )

    def __getitem__(self, name: str) -> Scalar:
        """One measured quantity, by its column name."""
        return self.measured[name]

    def metrics(self) -> dict[str, Scalar]:
        """The measured quantities as the trial's metric columns (a fresh dict)."""
        return dict(self.measured)
