"""The plug-in point of experiments: what a strategy's experiment provides to the shared
machinery (campaign runner, run store, CLI, benchmarks).

An experiment is a class derived from :class:`Experiment` with

* ``name`` (the registry and CLI name, ``regrasp run <name>``), ``paper`` (the title,
  authors and year of the paper it reproduces), ``description`` (one line);
* ``config_model``: its pydantic config (a :class:`~regrasp.core.config_errors.StrictModel`),
  every field defaulted, so that a TOML file may set any subset, with a ``seed`` field
  (the campaign's random seed, set by ``--seed``);
* ``options``: its own command-line options beside the shared ones (:class:`Option`),
  each setting a config field before validation or passed to the run as a run option;
* ``key_columns`` and ``metric_columns``: the columns of its ``trials.csv``;
* ``quick``: the config fields of a small campaign that still checks the paper's
  headline (the tests' quick mode, the benchmarks);
* ``trial_fn``: a module-level function ``(params, seed) -> TrialResult`` (workers import it
  by name, so it must not be a lambda or a bound method);
* :meth:`specs`: the trials of a campaign of a config, for experiments whose trials do not
  depend on each other; an experiment in stages (one stage's trials computed from the
  results of the previous one) overrides :meth:`run` (and :meth:`expected_trials`) instead;
* :meth:`summarize`, :meth:`report` and :meth:`figures`: what the campaign reports;
* :meth:`fault_specs`: the trials a fault campaign runs once per fault (``--faults``);
* ``calibration``: the parameters somebody chose (:class:`~regrasp.core.calibration.Calibrated`:
  value, how it was chosen, the seeds it was fitted on, the seeds whose results had been
  seen when it was chosen, the paper's value), written to ``summary.json``; every other
  default of its config is a run setting of its package's ``calibration.RUN_SETTINGS``
  (:mod:`regrasp.core.declared_defaults`); ``regrasp run`` evaluates on the evaluation
  block, disjoint from them (``evaluation_seed_count`` of its seeds by default, from 5000 on);
* :meth:`headline`: the figures the campaign is judged by (success counts, Spearman
  correlations with the paper, times), which ``summary.json`` gives with Wilson
  intervals and a run over several seeds combines;
* ``camera`` (optional): the config fields of its camera's rate, latency and noise
  (:class:`CameraFields`), for a strategy that sees through a camera: the sensing sweep
  (``regrasp sweep sensing``) runs every registered experiment that declares them; with
  :meth:`headline_counts` (which trials its headline success rate counts) and
  ``sweep_shared_files`` (run-directory files that do not depend on the camera, reused
  between the sweep's points);
* ``robustness`` (optional): the ways its plant may differ from what its controller
  assumes (:class:`RobustnessFactor`), each swept alone by ``regrasp sweep robustness``,
  and ``robustness_combined`` the factors (by name, grids of the same length) moved
  together, level by level;
* ``seed_shared_files`` (optional): run-directory files that do not depend on the
  campaign seed (an identified model), reused between the seeds of ``--seeds N``;
* :meth:`judge_series` and ``controller_columns``: the judge applied again to a recorded
  trial's series, and which of the series the controller wrote (its phase, commands,
  beliefs): the plug-in contract test checks that scrambling them changes no verdict. A
  judge that watches the plant during the trial instead (the scoop's) returns None and
  says why in ``online_judge``;
* ``unsupported`` (optional): the shared options (``"faults"``, ``"seeds"``,
  ``"executor"``) the plug-in cannot run, each with its reason: the CLI refuses them
  with that reason (exit code 2) instead of failing inside a trial;
* ``realtime`` (optional): its :class:`~regrasp.experiments.realtime_plant.RealtimeSupport`
  (the controller host's strategy name and the trial builder of the plant server), for
  ``regrasp run NAME --realtime`` (:mod:`regrasp.experiments.realtime_campaign`).

Registering it (:func:`regrasp.experiments.registry.register`) is the one line a new
strategy adds to the shared code; the CLI, ``regrasp list`` and the benchmarks find it
there. :meth:`Experiment.execute` runs a whole campaign from a script::

    from regrasp.experiments import registry
    inhand = registry.get("inhand")
    config, _ = inhand.load_config(None, {"repetitions": 1})
    outcome = inhand.execute(config, Path("runs/inhand-quick"))
    print(outcome.summary["success_rate"])
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from argparse import ArgumentParser
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt

from regrasp.campaign.executors import ExecutorChoice, open_executor
from regrasp.campaign.runner import run_campaign
from regrasp.campaign.spec import TrialSpec
from regrasp.campaign.store import RunStore, StoredTrial
from regrasp.core.calibration import Calibrated, calibration_block, seed_role
from regrasp.core.config_errors import ConfigError, StrictModel, read_toml, validate
from regrasp.core.trial import Scalar, TrialResult
from regrasp.core.verdict import Verdict
from regrasp.experiments.headline import Headline, headline_block
from regrasp.experiments.realtime_plant import RealtimeSupport
from regrasp.faults.spec import without_default_faults

TrialFn = Callable[[Any, int], TrialResult]

__all__ = ["CameraFields", "CampaignOptions", "Experiment", "Option", "Outcome", "RobustnessFactor", "Table", "TrialFn"]


@dataclass(frozen=True)
class Table:
    """A table the CLI prints: a title, a header and rows of text."""

    title: str
    header: Sequence[str]
    rows: Sequence[Sequence[str]]


@dataclass(frozen=True)
class Option:
    """A command-line option of one experiment, beside the shared ones.

    ``field`` is the dotted config field it sets before the config is validated (e.g.
    ``"refinement.iterations"``), so that a bad value is refused like one in a TOML file;
    without a field it is a run option (not part of the result, e.g. ``--video``), handed
    to :meth:`Experiment.figures` in :attr:`CampaignOptions.extras`. ``kind`` is ``int``,
    ``float`` or ``str``, or ``bool`` for a switch."""

    flag: str
    help: str
    field: str | None = None
    kind: type[int] | type[float] | type[str] | type[bool] = int

    @property
    def dest(self) -> str:
        """The option's name in the parsed arguments (``--map-trials`` -> ``map_trials``)."""
        return self.flag.lstrip("-").replace("-", "_")


@dataclass(frozen=True)
class CameraFields:
    """Where an experiment's config keeps its camera's settings, as dotted field names:
    ``rate`` the frame rate (Hz), ``latency`` the time from exposure to the estimate's
    arrival (s), and ``noise`` the fields of its measurement noise (in the experiment's
    own units: pixels, metres, degrees). The sensing sweep sets the rate and latency,
    and multiplies every noise field by the same factor (its noise axis is a scale of
    the experiment's nominal noise, since strategies measure noise in different units)."""

    rate: str
    latency: str
    noise: tuple[str, ...]

    def __post_init__(self) -> None:
        if not self.noise:
            raise ValueError("CameraFields.noise must name at least one field")


@dataclass(frozen=True)
class RobustnessFactor:
    """One way the plant may differ from what the controller assumes, for the robustness
    sweep (``regrasp sweep robustness``): ``field`` is the dotted config field of a value
    only the plant (or a sensor) reads, so that moving it leaves the controller's model
    and gains at their defaults; ``values`` its grid, as multiples of the config's nominal
    value (``relative``, the default) or as the field's own values; ``name`` the label of
    tables and plots and ``unit`` the unit of an absolute grid."""

    name: str
    field: str
    values: tuple[float, ...]
    relative: bool = True
    unit: str = "x nominal"

    def __post_init__(self) -> None:
        if not self.values or len(set(self.values)) != len(self.values):
            raise ValueError(f"RobustnessFactor {self.name!r}: values must be distinct and at least one")


@dataclass(frozen=True)
class CampaignOptions:
    """How a campaign runs: not part of its result (the same config and seed give the
    same files whatever these are). ``executor`` says where the trials run (the local
    pool by default, or Dask); ``workers`` the pool's (or LocalCluster's) processes;
    ``extras`` holds the experiment's run options; ``trial_fn``, when given, runs each
    trial in place of the plug-in's own (the same params and seed: the real-time path's
    :class:`~regrasp.experiments.realtime_campaign.RealtimeTrialFn`)."""

    workers: int | None = None
    progress: bool = True
    extras: Mapping[str, Scalar] = field(default_factory=dict)
    executor: ExecutorChoice = field(default_factory=ExecutorChoice)
    trial_fn: TrialFn | None = None

    def trial_function(self, own: TrialFn) -> TrialFn:
        """What runs a trial: ``trial_fn``, else the plug-in's ``own``."""
        return self.trial_fn if self.trial_fn is not None else own


@dataclass(frozen=True)
class Outcome:
    """A finished (or resumed) campaign: its run directory and ``summary.json``'s content."""

    store: RunStore
    summary: Mapping[str, Any]


def _set_dotted(data: dict[str, Any], dotted: str, value: object) -> None:
    """Sets ``data[a][b][c] = value`` for ``dotted = "a.b.c"``, copying the sections on
    the way (the caller's mappings are left as they were)."""
    *parents, leaf = dotted.split(".")
    node = data
    for depth, name in enumerate(parents):
        child = node.get(name, {})
        if not isinstance(child, Mapping):
            where = ".".join(parents[: depth + 1])
            raise ConfigError(f"invalid config:\n  {where} = {child!r}: must be a table (it holds {dotted})")
        node[name] = dict(child)
        node = node[name]
    node[leaf] = value


class Experiment(ABC):
    """Base class of every experiment plug-in (see the module's docstring)."""

    name: ClassVar[str]
    paper: ClassVar[str]
    description: ClassVar[str]
    config_model: ClassVar[type[StrictModel]]
    key_columns: ClassVar[tuple[str, ...]]
    metric_columns: ClassVar[tuple[str, ...]]
    trial_fn: ClassVar[TrialFn]
    options: ClassVar[tuple[Option, ...]] = ()
    quick: ClassVar[Mapping[str, Any]] = {}
    camera: ClassVar[CameraFields | None] = None
    robustness: ClassVar[tuple[RobustnessFactor, ...]] = ()
    robustness_combined: ClassVar[tuple[tuple[str, ...], ...]] = ()
    sweep_shared_files: ClassVar[tuple[str, ...]] = ()
    seed_shared_files: ClassVar[tuple[str, ...]] = ()
    calibration: ClassVar[tuple[Calibrated, ...]] = ()
    evaluation_seed_count: ClassVar[int] = 5
    controller_columns: ClassVar[tuple[str, ...]] = ()
    online_judge: ClassVar[str] = ""
    unsupported: ClassVar[Mapping[str, str]] = {}
    realtime: ClassVar[RealtimeSupport | None] = None

    # ----- the config ----------------------------------------------------------------
    def add_arguments(self, parser: ArgumentParser) -> None:
        """Adds the experiment's own options (:attr:`options`) to its ``regrasp run`` parser."""
        for option in self.options:
            if option.kind is bool:
                parser.add_argument(option.flag, dest=option.dest, action="store_true", help=option.help)
            else:
                default = self._default(option.field) if option.field else None
                suffix = f" (default: the config's, {default})" if default is not None else ""
                parser.add_argument(option.flag, dest=option.dest, type=option.kind, help=option.help + suffix)

    def _default(self, dotted: str) -> object:
        value: object = self.config_model()
        for name in dotted.split("."):
            value = getattr(value, name)
        return value

    def config_overrides(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """The config fields the given option values set (nested by section): every
        option with a field whose value is not None."""
        out: dict[str, Any] = {}
        for option in self.options:
            if option.field is not None and values.get(option.dest) is not None:
                _set_dotted(out, option.field, values[option.dest])
        return out

    def run_extras(self, values: Mapping[str, Any]) -> dict[str, Scalar]:
        """The values of the experiment's run options (those without a config field)."""
        return {o.dest: values[o.dest] for o in self.options if o.field is None and values.get(o.dest) is not None}

    def load_config(
        self, path: Path | str | None, overrides: Mapping[str, Any] | None = None
    ) -> tuple[Any, str | None]:
        """The validated config of a TOML file (None: the defaults) with ``overrides``
        (nested fields, e.g. from the command line) applied before validation, and the
        file's text. Raises :class:`ConfigError` naming every bad field."""
        text = None
        data: dict[str, Any] = {}
        if path is not None:
            text, data = read_toml(path)
        for dotted, value in _flatten(overrides or {}):
            _set_dotted(data, dotted, value)
        return validate(self.config_model, data), text

    # ----- the campaign --------------------------------------------------------------
    def specs(self, config: Any) -> Sequence[TrialSpec]:
        """The campaign's trials, in index order (flat experiments)."""
        raise NotImplementedError(f"{self.name}: override specs() or run()")

    def expected_trials(self, config: Any) -> int:
        """How many trials a complete campaign of ``config`` holds."""
        return len(self.specs(config))

    def sample_specs(self, config: Any, n: int) -> Sequence[TrialSpec]:
        """``n`` trials spread evenly over the campaign (so over its settings), for
        benchmarks (``benches/campaign_overhead.py``). A staged experiment, which has no
        flat trial list, overrides it with trials of its main stage."""
        specs = self.specs(config)
        return list(specs[:: max(1, len(specs) // max(n, 1))][:n])

    def fault_specs(self, config: Any, n: int, workdir: Path) -> Sequence[TrialSpec]:
        """The ``n`` trials a fault campaign (``regrasp run NAME --faults FILE``,
        :mod:`regrasp.experiments.fault_campaign`) runs once per fault: by default
        :meth:`sample_specs`. Their ``params`` must have a ``faults`` field. ``workdir``
        is a directory of the fault campaign's for what the subset is computed from (a
        staged experiment runs its nominal stages there), on the ambient executor."""
        return self.sample_specs(config, n)

    def store_config(self, config: Any) -> Mapping[str, Any]:
        """What identifies a campaign in its run directory (``config.json``): resuming
        with another one is refused."""
        # A config without faults is stored as it was before faults existed (runs resume).
        return without_default_faults(config.model_dump(mode="json"))

    def store(
        self, config: Any, out: Path, *, config_text: str | None = None, meta: Mapping[str, Any] | None = None
    ) -> RunStore:
        """The run directory of a campaign of ``config``."""
        return RunStore(
            out,
            config=self.store_config(config),
            key_columns=self.key_columns,
            metric_columns=self.metric_columns,
            config_text=config_text,
            meta={"experiment": self.name, **(meta or {})},
        )

    def run(self, config: Any, store: RunStore, options: CampaignOptions) -> None:
        """Runs (or resumes) every trial ``store`` does not hold yet, on the ambient
        executor (:meth:`execute` opens the one ``options`` names)."""
        run_campaign(
            self.specs(config),
            options.trial_function(type(self).trial_fn),
            store,
            workers=options.workers,
            progress=options.progress,
            description=self.name,
        )

    @classmethod
    def is_staged(cls) -> bool:
        """Whether the campaign runs in stages (the plug-in overrides :meth:`run`)."""
        return cls.run is not Experiment.run

    def execute(
        self, config: Any, out: Path, options: CampaignOptions | None = None, *, config_text: str | None = None
    ) -> Outcome:
        """Runs (or resumes) the campaign of ``config`` in ``out`` on the executor
        ``options`` names and writes ``summary.json``. Raises
        :class:`~regrasp.campaign.executors.ExecutorError` (an unreachable scheduler, a
        worker of another version) before any trial runs."""
        options = options or CampaignOptions()
        meta = {"workers": options.workers, "executor": options.executor.kind}
        store = self.store(config, Path(out), config_text=config_text, meta=meta)
        with open_executor(options.executor, options.workers):
            self.run(config, store, options)
        summary = self.full_summary(config, store)
        store.write_json("summary.json", summary)
        return Outcome(store, summary)

    def full_summary(self, config: Any, store: RunStore) -> dict[str, Any]:
        """``summary.json``: :meth:`summarize`'s content, the seed's role (``seed_role``:
        calibration, development or evaluation, :func:`~regrasp.core.calibration.seed_role`),
        the calibration block and the headline figures with their Wilson intervals."""
        summary = dict(self.summarize(config, store))
        return {
            **summary,
            "seed": config.seed,
            "seed_role": seed_role(config.seed, self.calibration),
            "calibration": calibration_block(self.calibration),
            "headline": headline_block(self.headline(config, summary)),
        }

    def headline(self, config: Any, summary: Mapping[str, Any]) -> Headline:
        """The figures the campaign is judged by, from :meth:`summarize`'s content (see
        :mod:`regrasp.experiments.headline`): by default the summary's ``successes``
        of ``trials``, when it has them."""
        if "successes" in summary and "trials" in summary:
            return Headline(successes={"all": (int(summary["successes"]), int(summary["trials"]))})
        return Headline()

    def config_from_store(self, stored: Mapping[str, Any]) -> Any:
        """The config of a run directory from its ``config.json`` (what
        :meth:`store_config` wrote; a real-time run's ``realtime`` block, its host
        options, is not part of it), for reports of stored runs."""
        return validate(self.config_model, {k: v for k, v in stored.items() if k != "realtime"})

    def judge_series(self, params: Any, series: Mapping[str, npt.NDArray[np.float64]]) -> Verdict | None:
        """The judge's verdict on the recorded ``series`` of a trial of ``params`` (ground
        truth only), or None for a judge that watches the plant during the trial
        (:attr:`online_judge` says why)."""
        return None

    def headline_counts(self, config: Any, trials: Sequence[StoredTrial]) -> tuple[int, int]:
        """``(successes, trials)`` of the headline success rate of a campaign of
        ``config`` whose stored trials are ``trials`` (the sensing sweep's measure): by
        default every trial; an experiment whose headline counts only some (an
        evaluation stage) overrides it."""
        return sum(t.success for t in trials), len(trials)

    def robustness_counts(self, config: Any, trials: Sequence[StoredTrial]) -> tuple[int, int]:
        """``(successes, trials)`` the robustness sweep counts at a point: by default the
        headline's (:meth:`headline_counts`); an experiment whose campaign holds settings
        meant to fail (the scoop's tables) counts only those the paper succeeds in."""
        return self.headline_counts(config, trials)

    def complete(self, config: Any, store: RunStore) -> bool:
        """Whether ``store`` holds every trial of the campaign."""
        return len(store.stored()) == self.expected_trials(config)

    # ----- the report ----------------------------------------------------------------
    @abstractmethod
    def summarize(self, config: Any, store: RunStore) -> Mapping[str, Any]:
        """``summary.json`` of a campaign from the trials (and any files) ``store`` holds."""

    def announce(self, config: Any, out: Path) -> str:
        """The line printed before the campaign starts."""
        return f"{self.paper}: {self.expected_trials(config)} trials, seed {config.seed}, results in {out}"

    def report(self, config: Any, summary: Mapping[str, Any]) -> Sequence[Table | str]:
        """What the CLI prints after the campaign, in order: tables (the paper's, where
        it has one) and lines of text."""
        return ()

    def seeds_report(self, config: Any, summaries: Mapping[int, Mapping[str, Any]]) -> Sequence[Table | str]:
        """Tables of a multi-seed run beyond its pooled headline, from each seed's
        ``summary.json`` (``summaries``: seed -> summary), printed after the headline's
        tables (e.g. a sweep over a judge's tolerance, pooled over the seeds)."""
        return ()

    def figures(
        self, config: Any, store: RunStore, summary: Mapping[str, Any], options: CampaignOptions
    ) -> Sequence[Path]:
        """Plots (and videos) written into the run directory; returns their paths."""
        return ()


def _flatten(data: Mapping[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    out: list[tuple[str, Any]] = []
    for key, value in data.items():
        if isinstance(value, Mapping):
            out += _flatten(value, f"{prefix}{key}.")
        else:
            out.append((f"{prefix}{key}", value))
    return out


def stored_trials(store: RunStore) -> list[StoredTrial]:
    """The trials ``store`` holds, in index order."""
    return sorted(store.stored().values(), key=lambda s: s.index)
