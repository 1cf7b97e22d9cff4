"""Calibration kept apart from evaluation: what an experiment declares about the
parameters it chose.

A parameter is *calibrated* when somebody chose its value: from a physical figure (a
datasheet, a measurement), as an input the paper imposes, or by fitting it while watching
a result. Each experiment lists its calibrated parameters in one place
(:attr:`regrasp.experiments.protocol.Experiment.calibration`); the list goes into
``summary.json`` under ``calibration``. A parameter fitted on some campaign seeds names
them in ``seeds``; the evaluation seeds of ``regrasp run`` are disjoint from every one of
them, so that no reported figure comes from a seed a parameter was tuned on.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Literal

__all__ = [
    "EVALUATION_SEED_BASE",
    "Calibrated",
    "How",
    "calibration_block",
    "calibration_seeds",
    "superseded",
    "evaluation_seeds",
    "seed_role",
]

#: The first evaluation seed: ``--seeds N`` runs seeds 100 .. 100 + N - 1 (every parameter
#: was fitted on seeds below it).
EVALUATION_SEED_BASE = 100

How = Literal["physical", "paper", "fitted"]
"""How a value was chosen: ``physical`` a figure of the hardware (datasheet, measured
size or mass), ``paper`` an input the paper states or imposes, ``fitted`` tuned while
watching a simulated result (then ``seeds`` names the campaign seeds it was tuned on)."""


@dataclass(frozen=True)
class Calibrated:
    """One calibrated parameter: its config field (dotted) or model constant, its value
    (with its unit in ``unit``), how it was chosen and why (``note``), and the campaign
    seeds it was fitted on (empty unless ``how == "fitted"``)."""

    name: str
    value: float | int | str | tuple[float, ...]
    unit: str
    how: How
    note: str
    seeds: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        if self.how not in ("physical", "paper", "fitted"):
            raise ValueError(f"Calibrated {self.name!r}: how must be physical, paper or fitted, got {self.how!r}")
        if self.how != "fitted" and self.seeds:
            raise ValueError(f"Calibrated {self.name!r}: only a fitted parameter names seeds")

    def as_json(self) -> dict[str, object]:
        value = list(self.value) if isinstance(self.value, tuple) else self.value
        return {
            "name": self.name,
            "value": value,
            "unit": self.unit,
            "how": self.how,
            "note": self.note,
            "seeds": list(self.seeds),
        }


def calibration_seeds(parameters: Iterable[Calibrated]) -> frozenset[int]:
    """Every campaign seed any of ``parameters`` was fitted on."""
    return frozenset(s for p in parameters for s in p.seeds)


def calibration_block(parameters: Iterable[Calibrated]) -> Mapping[str, object]:
    """``summary.json``'s ``calibration``: the parameters and the seeds they used."""
    params = list(parameters)
    return {
        "parameters": [p.as_json() for p in params],
        "calibration_seeds": sorted(calibration_seeds(params)),
    }


def evaluation_seeds(count: int, parameters: Iterable[Calibrated] = ()) -> tuple[int, ...]:
    """The first ``count`` evaluation seeds (100, 101, ...): refused if one of them is a
    calibration seed of ``parameters``."""
    if count < 1:
        raise ValueError(f"the number of evaluation seeds must be >= 1, got {count}")
    seeds = tuple(range(EVALUATION_SEED_BASE, EVALUATION_SEED_BASE + count))
    overlap = sorted(calibration_seeds(parameters).intersection(seeds))
    if overlap:
        raise ValueError(f"evaluation seeds {overlap} are calibration seeds of a parameter")
    return seeds


def seed_role(seed: int, parameters: Iterable[Calibrated]) -> str:
    """``"calibration"`` when a parameter was fitted on ``seed``, else ``"evaluation"``."""
    return "calibration" if seed in calibration_seeds(parameters) else "evaluation"


def superseded(base: Iterable[Calibrated], newer: Iterable[Calibrated]) -> tuple[Calibrated, ...]:
    """``base`` with every parameter ``newer`` declares again replaced by ``newer``'s
    (a refit keeps one declaration per name), then ``newer``'s own."""
    later = tuple(newer)
    names = {p.name for p in later}
    return tuple(p for p in base if p.name not in names) + later
