"""A campaign repeated on several seeds: one run directory with a sub-directory per seed
(``seed-100/``, ``seed-101/``, ...), each exactly the run directory a single-seed run of
that seed makes (the same ``trials.csv``, series and ``summary.json``), and a combined
``summary.json`` at the top: the headline figures pooled and per seed
(:func:`regrasp.experiments.headline.combine`). Rerunning resumes every seed's campaign.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from regrasp.campaign.store import CampaignMismatch
from regrasp.core.calibration import calibration_block, seed_role
from regrasp.experiments.headline import combine
from regrasp.experiments.protocol import CampaignOptions, Experiment, Outcome

__all__ = ["SeedsOutcome", "combined_summary", "is_multiseed", "run_seeds", "seed_dir"]


class Execute(Protocol):
    """Runs (or resumes) one seed's campaign of a config in a directory."""

    def __call__(
        self, config: Any, out: Path, options: CampaignOptions | None = None, *, config_text: str | None = None
    ) -> Outcome: ...


def seed_dir(root: Path, seed: int) -> Path:
    """Where seed ``seed``'s run lives inside a multi-seed run directory."""
    return root / f"seed-{seed}"


@dataclass(frozen=True)
class SeedsOutcome:
    """A finished (or resumed) multi-seed run: each seed's outcome and the combined summary."""

    root: Path
    outcomes: Mapping[int, Outcome]
    summary: Mapping[str, Any]


def is_multiseed(summary: Mapping[str, Any]) -> bool:
    """Whether a ``summary.json``'s content is a multi-seed run's combined summary."""
    return "runs" in summary and "seeds" in summary


def run_seeds(
    experiment: Experiment,
    config: Any,
    out: Path,
    seeds: Sequence[int],
    options: CampaignOptions | None = None,
    *,
    config_text: str | None = None,
    execute: Execute | None = None,
) -> SeedsOutcome:
    """Runs (or resumes) the campaign of ``config`` once per seed of ``seeds`` (the
    config's own seed replaced), each in :func:`seed_dir` by ``execute`` (default the
    experiment's own :meth:`~regrasp.experiments.protocol.Experiment.execute`; the
    real-time path's), and writes the combined ``summary.json``. Raises
    :class:`~regrasp.campaign.store.CampaignMismatch` when ``out`` holds a single-seed run."""
    out = Path(out)
    if (out / "config.json").exists():
        raise CampaignMismatch(f"{out} holds a single-seed run; choose another output directory for several seeds")
    if len(set(seeds)) != len(seeds) or not seeds:
        raise ValueError(f"seeds must be distinct and at least one, got {list(seeds)}")
    out.mkdir(parents=True, exist_ok=True)
    outcomes: dict[int, Outcome] = {}
    for seed in seeds:
        _reuse_shared_files(experiment, out, seed, seeds)
        run = config.model_copy(update={"seed": seed})
        run_one = execute if execute is not None else experiment.execute
        outcomes[seed] = run_one(run, seed_dir(out, seed), options, config_text=config_text)
    summary = combined_summary(experiment, config, out, seeds, outcomes)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return SeedsOutcome(out, outcomes, summary)


def _reuse_shared_files(experiment: Experiment, out: Path, seed: int, seeds: Sequence[int]) -> None:
    """Copies into seed ``seed``'s directory each of the experiment's seed-independent
    files another seed's run already made (the experiment checks a reused file before
    using it, as it does on resume)."""
    target = seed_dir(out, seed)
    for name in experiment.seed_shared_files:
        if (target / name).exists():
            continue
        source = next((seed_dir(out, s) / name for s in seeds if (seed_dir(out, s) / name).exists()), None)
        if source is not None:
            target.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source, target / name)


def combined_summary(
    experiment: Experiment, config: Any, out: Path, seeds: Sequence[int], outcomes: Mapping[int, Outcome]
) -> dict[str, Any]:
    """The top ``summary.json`` of a multi-seed run."""
    headlines = [experiment.headline(config, outcomes[s].summary) for s in seeds]
    roles = {seed_role(s, experiment.calibration) for s in seeds}
    return {
        "experiment": experiment.name,
        "paper": experiment.paper,
        "seeds": list(seeds),
        "runs": {str(s): seed_dir(Path("."), s).name for s in seeds},
        "complete": all(experiment.complete(config.model_copy(update={"seed": s}), outcomes[s].store) for s in seeds),
        "seed_role": roles.pop() if len(roles) == 1 else "mixed",
        "calibration": calibration_block(experiment.calibration),
        "headline": combine(seeds, headlines),
    }
