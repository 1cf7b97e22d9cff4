"""Calibration kept apart from evaluation: what an experiment declares about the
parameters it chose.

A parameter is *calibrated* when somebody chose its value: from a physical figure (a
datasheet, a measurement), as an input the paper imposes, or by fitting it while watching
a result. Each experiment lists its calibrated parameters in one place
(:attr:`regrasp.experiments.protocol.Experiment.calibration`); the list goes into
``summary.json`` under ``calibration``. A parameter fitted on some campaign seeds names
them in ``seeds``; one chosen after the results of some other seeds had been seen names
those in ``exposed`` (they were meant as evaluation seeds, and no longer are).

Three kinds of seed follow (:func:`seed_role`):

* *calibration* seeds: a parameter was fitted on them (``seeds``);
* *development* seeds: their results were seen while parameters were still being chosen
  (:data:`DEVELOPMENT_SEEDS`, and every parameter's ``exposed``): seeds 100-104, the
  first evaluation block, whose results were read before several refits, and seed 150,
  the byte-identity check's;
* *evaluation* seeds: :data:`EVALUATION_BLOCK`, run once after every parameter is frozen
  (``regrasp run NAME --seeds N`` takes its first N). A parameter changed after its
  results were seen moves its seeds to ``exposed``, and the next evaluation takes a new
  block.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Literal

__all__ = [
    "DEVELOPMENT_SEEDS",
    "EVALUATION_BLOCK",
    "EVALUATION_SEED_BASE",
    "FIRST_BLOCK",
    "Calibrated",
    "How",
    "SeedRole",
    "calibration_block",
    "calibration_seeds",
    "development_block",
    "development_seeds",
    "evaluation_seeds",
    "exposed_seeds",
    "seed_role",
    "superseded",
]

#: The first evaluation block (seeds 100-104): every experiment's results on it were read
#: while parameters were still being refitted (see each ``exposed``), so it is a
#: development block now.
FIRST_BLOCK: tuple[int, ...] = tuple(range(100, 105))

#: Every seed whose results were seen during development, whatever parameter they touched:
#: the first block and seed 150, on which every quick campaign is run to check that a change
#: leaves the results byte for byte (its results were read, and one success rule was
#: changed after them: the four-finger judge's stop).
DEVELOPMENT_SEEDS: frozenset[int] = frozenset((*FIRST_BLOCK, 150))

#: The evaluation block: seeds no run had touched when the parameters were frozen.
#: ``regrasp run NAME --seeds N`` runs its first N (N up to its length; past it, the seeds
#: that follow, none of which was ever run either).
EVALUATION_BLOCK: tuple[int, ...] = tuple(range(5000, 5005))

#: The first evaluation seed.
EVALUATION_SEED_BASE = EVALUATION_BLOCK[0]

How = Literal["physical", "paper", "fitted", "numerical"]
"""How a value was chosen: ``physical`` a figure of the hardware (datasheet, measured
size or mass, or an assumed one where the paper gives none), ``paper`` an input the paper
states or imposes, ``fitted`` tuned or kept while watching a simulated result (then
``seeds`` names the campaign seeds it was watched on), ``numerical`` a setting of the
simulation itself (a time step, a trial's length) that no result was tuned on."""

SeedRole = Literal["calibration", "development", "evaluation"]


@dataclass(frozen=True)
class Calibrated:
    """One calibrated parameter: its config field (dotted) or model constant, its value
    (with its unit in ``unit``), how it was chosen and why (``note``), the campaign seeds
    it was fitted on (empty unless ``how == "fitted"``), the seeds meant for evaluation
    whose results had been seen when it was chosen (``exposed``: empty when it was chosen
    before any of them was run), and the paper's own value where the paper gives one
    (``paper_value``, with ``paper_source`` naming where)."""

    name: str
    value: float | int | str | tuple[float, ...]
    unit: str
    how: How
    note: str
    seeds: tuple[int, ...] = ()
    exposed: tuple[int, ...] = ()
    paper_value: float | int | str | tuple[float, ...] | None = None
    paper_source: str = ""

    def __post_init__(self) -> None:
        if self.how not in ("physical", "paper", "fitted", "numerical"):
            raise ValueError(
                f"Calibrated {self.name!r}: how must be physical, paper, fitted or numerical, got {self.how!r}"
            )
        if self.how != "fitted" and self.seeds:
            raise ValueError(f"Calibrated {self.name!r}: only a fitted parameter names seeds")
        if (self.paper_value is None) != (not self.paper_source):
            raise ValueError(f"Calibrated {self.name!r}: a paper value needs its source, and a source its value")
        fitted_and_exposed = sorted(set(self.seeds) & set(self.exposed))
        if fitted_and_exposed:
            raise ValueError(f"Calibrated {self.name!r}: seeds {fitted_and_exposed} are both fitted on and exposed")

    def as_json(self) -> dict[str, object]:
        def plain(v: object) -> object:
            return list(v) if isinstance(v, tuple) else v

        return {
            "name": self.name,
            "value": plain(self.value),
            "unit": self.unit,
            "how": self.how,
            "note": self.note,
            "seeds": list(self.seeds),
            "exposed": list(self.exposed),
            "paper_value": plain(self.paper_value),
            "paper_source": self.paper_source,
        }


def calibration_seeds(parameters: Iterable[Calibrated]) -> frozenset[int]:
    """Every campaign seed any of ``parameters`` was fitted on."""
    return frozenset(s for p in parameters for s in p.seeds)


def exposed_seeds(parameters: Iterable[Calibrated]) -> frozenset[int]:
    """Every seed whose results had been seen when one of ``parameters`` was chosen."""
    return frozenset(s for p in parameters for s in p.exposed)


def development_seeds(parameters: Iterable[Calibrated]) -> frozenset[int]:
    """:data:`DEVELOPMENT_SEEDS` and every seed ``parameters`` were exposed to."""
    return DEVELOPMENT_SEEDS | exposed_seeds(parameters)


def calibration_block(parameters: Iterable[Calibrated]) -> Mapping[str, object]:
    """``summary.json``'s ``calibration``: the parameters, the seeds they were fitted on,
    the seeds whose results had been seen while they were chosen, and the evaluation block."""
    params = list(parameters)
    return {
        "parameters": [p.as_json() for p in params],
        "calibration_seeds": sorted(calibration_seeds(params)),
        "exposed_seeds": sorted(exposed_seeds(params)),
        "development_seeds": sorted(development_seeds(params)),
        "evaluation_block": list(EVALUATION_BLOCK),
    }


def evaluation_seeds(count: int, parameters: Iterable[Calibrated] = ()) -> tuple[int, ...]:
    """The first ``count`` evaluation seeds (5000, 5001, ...): refused if one of them is a
    calibration or development seed of ``parameters``."""
    if count < 1:
        raise ValueError(f"the number of evaluation seeds must be >= 1, got {count}")
    params = list(parameters)
    seeds = tuple(range(EVALUATION_SEED_BASE, EVALUATION_SEED_BASE + count))
    overlap = sorted(calibration_seeds(params).intersection(seeds))
    if overlap:
        raise ValueError(f"evaluation seeds {overlap} are calibration seeds of a parameter")
    seen = sorted(development_seeds(params).intersection(seeds))
    if seen:
        raise ValueError(
            f"evaluation seeds {seen} are development seeds (a parameter was chosen after their results "
            "were seen): evaluate on a new block"
        )
    return seeds


def development_block(count: int) -> tuple[int, ...]:
    """The first ``count`` seeds of the first block (100, 101, ...): the development runs
    that rebuild the figures quoted before the evaluation block."""
    if not 1 <= count <= len(FIRST_BLOCK):
        raise ValueError(f"the number of development seeds must be in 1..{len(FIRST_BLOCK)}, got {count}")
    return FIRST_BLOCK[:count]


def seed_role(seed: int, parameters: Iterable[Calibrated]) -> SeedRole:
    """``"calibration"`` when a parameter was fitted on ``seed``, ``"development"`` when its
    results were seen while parameters were chosen, else ``"evaluation"``."""
    params = list(parameters)
    if seed in calibration_seeds(params):
        return "calibration"
    if seed in development_seeds(params):
        return "development"
    return "evaluation"


def superseded(base: Iterable[Calibrated], newer: Iterable[Calibrated]) -> tuple[Calibrated, ...]:
    """``base`` with every parameter ``newer`` declares again replaced by ``newer``'s
    (a refit keeps one declaration per name), then ``newer``'s own."""
    later = tuple(newer)
    names = {p.name for p in later}
    return tuple(p for p in base if p.name not in names) + later
