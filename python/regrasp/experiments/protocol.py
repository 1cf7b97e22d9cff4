"""The plug-in point of experiments: what a strategy's experiment provides to the shared
machinery (campaign runner, run store, CLI, benchmarks).

An experiment is a class derived from :class:`Experiment` with

* ``name`` (the registry and CLI name, ``regrasp run <name>``), ``paper`` (the title,
  authors and year of the paper it reproduces), ``description`` (one line);
* ``config_model``: its pydantic config (a :class:`~regrasp.experiments.config_errors.StrictModel`),
  every field defaulted, so that a TOML file may set any subset;
* ``key_columns`` and ``metric_columns``: the columns of its ``trials.csv``;
* ``trial_fn``: a module-level function ``(params, seed) -> TrialResult`` (workers import it
  by name, so it must not be a lambda or a bound method);
* :meth:`specs`: the trials of a campaign of a config, for experiments whose trials do not
  depend on each other; an experiment in stages (one stage's trials computed from the
  results of the previous one) overrides :meth:`run` instead;
* :meth:`summarize`, :meth:`tables` and :meth:`figures`: what the campaign reports.

Registering it (:func:`regrasp.experiments.registry.register`) is the one line a new
strategy adds to the shared code; the CLI, ``regrasp list`` and the benchmarks find it
there.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from regrasp.campaign.spec import TrialSpec
from regrasp.campaign.store import RunStore, StoredTrial
from regrasp.experiments.config_errors import StrictModel
from regrasp.experiments.trial import TrialResult

TrialFn = Callable[[Any, int], TrialResult]


@dataclass(frozen=True)
class Table:
    """A table the CLI prints: a title, a header and rows of text."""

    title: str
    header: Sequence[str]
    rows: Sequence[Sequence[str]]
    notes: Sequence[str] = field(default_factory=tuple)


@dataclass(frozen=True)
class CampaignOptions:
    """How a campaign runs: not part of its result (the same config and seed give the
    same files whatever these are)."""

    workers: int | None = None
    progress: bool = True


class Experiment(ABC):
    """Base class of every experiment plug-in (see the module's docstring)."""

    name: ClassVar[str]
    paper: ClassVar[str]
    description: ClassVar[str]
    config_model: ClassVar[type[StrictModel]]
    key_columns: ClassVar[tuple[str, ...]]
    metric_columns: ClassVar[tuple[str, ...]]
    trial_fn: ClassVar[TrialFn]

    def specs(self, config: Any) -> Sequence[TrialSpec]:
        """The campaign's trials, in index order (flat experiments)."""
        raise NotImplementedError(f"{self.name}: override specs() or run()")

    def expected_trials(self, config: Any) -> int:
        return len(self.specs(config))

    def store(self, config: Any, out: Path, *, config_text: str | None = None) -> RunStore:
        """The run directory of a campaign of ``config``."""
        return RunStore(
            out,
            config={"experiment": self.name, **config.model_dump(mode="json")},
            key_columns=self.key_columns,
            metric_columns=self.metric_columns,
            config_text=config_text,
        )

    def run(self, config: Any, store: RunStore, options: CampaignOptions) -> None:
        """Runs (or resumes) every trial ``store`` does not hold yet."""
        from regrasp.campaign.runner import run_campaign

        run_campaign(
            self.specs(config),
            type(self).trial_fn,
            store,
            workers=options.workers,
            progress=options.progress,
            description=self.name,
        )

    @abstractmethod
    def summarize(self, config: Any, trials: Sequence[StoredTrial]) -> Mapping[str, Any]:
        """``summary.json`` of a campaign from its stored trials."""

    def tables(self, config: Any, summary: Mapping[str, Any]) -> Sequence[Table]:
        """The tables the CLI prints (the paper's, where it has one)."""
        return ()

    def figures(self, config: Any, store: RunStore, summary: Mapping[str, Any]) -> Sequence[Path]:
        """Plots (and videos) written into the run directory; returns their paths."""
        return ()
