"""The fault campaign: ``regrasp run NAME --faults FILE`` runs a subset of the
experiment's trials (:meth:`~regrasp.experiments.protocol.Experiment.fault_specs`) once
with no fault and once per named fault of ``FILE``, each with the same seed (so each
fault's row compares with the no-fault row trial by trial), and reports per fault the
trials, successes (the experiment's own judge, from ground truth), safe stops, crashes
(an exception out of a trial: there must be none) and the largest command against its
limit. ``FILE`` is TOML::

    trials = 12                      # trials of the subset (default 12)

    [[fault]]
    name = "camera NaN 30 ms"
    [[fault.camera]]
    kind = "nan"
    start = 0.05
    duration = 0.03

    [[fault]]
    name = "overruns 25 ms"
    [fault.timing]
    compute = 0.0015
    start = 0.05
    duration = 0.025

Each ``[[fault]]`` holds a ``name`` and the fields of a ``[faults]`` table
(:class:`~regrasp.faults.spec.Faults`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import Field, model_validator

from regrasp.campaign import CampaignMismatch, RunStore, TrialSpec, run_campaign
from regrasp.campaign.executors import open_executor
from regrasp.core.config_errors import StrictModel, read_toml, validate
from regrasp.core.trial import Scalar, TrialResult
from regrasp.experiments.fault_session import FAULT_METRICS
from regrasp.experiments.protocol import CampaignOptions, Experiment, Table, TrialFn, stored_trials
from regrasp.faults.spec import Faults

__all__ = [
    "FaultCase",
    "FaultFile",
    "FaultTrial",
    "fault_specs",
    "fault_table",
    "load_fault_file",
    "run_fault_campaign",
    "run_fault_trial",
    "summarize_faults",
]

#: The row every fault campaign starts with: the same trials without a fault.
NOMINAL = "none"
#: The subdirectory where a staged experiment runs the nominal stages its subset needs.
NOMINAL_STAGES = "nominal-stages"
METRICS = ("crashed", "crash", *FAULT_METRICS, "held")
"""The stored columns: the fault metrics, and ``held`` where the experiment's judge has it
(the throw-and-catch's "caught and held", whatever the grasp's accuracy)."""


class FaultCase(Faults):
    """One named fault of a fault file: a name and a ``[faults]`` table's fields."""

    name: str = Field(min_length=1, max_length=80)

    @model_validator(mode="after")
    def _is_a_fault(self) -> FaultCase:
        if self.name == NOMINAL:
            raise ValueError(f"the name {NOMINAL!r} is the campaign's no-fault row; choose another")
        if not self.active:
            raise ValueError(f"fault {self.name!r} configures no fault (camera, encoders or timing)")
        return self

    def faults(self) -> Faults:
        """The ``[faults]`` table of this case."""
        return Faults(camera=self.camera, encoders=self.encoders, timing=self.timing)


class FaultFile(StrictModel):
    """A fault file: the subset's size and the named faults (names unique)."""

    trials: int = Field(default=12, ge=1, le=10_000, description="trials of the subset each fault runs")
    fault: tuple[FaultCase, ...] = Field(min_length=1)

    @model_validator(mode="after")
    def _unique_names(self) -> FaultFile:
        names = [c.name for c in self.fault]
        if len(set(names)) != len(names):
            raise ValueError(f"fault names must be unique, got {names}")
        return self


def load_fault_file(path: Path | str) -> FaultFile:
    """The validated fault file at ``path``; :class:`ConfigError` naming what is wrong."""
    return validate(FaultFile, read_toml(path, "fault file")[1])


@dataclass(frozen=True)
class FaultTrial:
    """One trial of a fault campaign: the experiment's trial ``params`` with the fault
    ``name`` set in them, its ``sample`` number and the key of the trial it copies, and
    the experiment's trial function (a worker runs it without the registry, so a plug-in
    registered by a script runs there too)."""

    experiment: str
    trial_fn: TrialFn
    fault: str
    sample: int
    key: Mapping[str, Scalar]
    params: Any


def run_fault_trial(trial: FaultTrial, seed: int) -> TrialResult:
    """Runs the experiment's trial; an exception out of it is a *crash*, recorded as a
    failed trial (``failure == "crash"``), never lost. Series are not kept."""
    key: dict[str, Scalar] = {**trial.key, "fault": trial.fault, "sample": trial.sample}
    try:
        result = trial.trial_fn(trial.params, seed)
    except Exception as e:  # every crash is counted, none lost
        crash = f"{type(e).__name__}: {e}"[:300]
        return TrialResult(key=key, success=False, metrics={"crashed": True, "crash": crash}, failure="crash")
    metrics = {**result.metrics, "crashed": False, "crash": ""}
    return TrialResult(key={**result.key, **key}, success=result.success, metrics=metrics, failure=result.failure)


def fault_specs(experiment: Experiment, config: Any, cases: FaultFile, workdir: Path) -> list[TrialSpec]:
    """The subset once with no fault, then once per fault, every trial with its seed."""
    base = list(experiment.fault_specs(config, cases.trials, workdir))
    named = [(NOMINAL, Faults()), *((c.name, c.faults()) for c in cases.fault)]
    specs: list[TrialSpec] = []
    for name, faults in named:
        for sample, spec in enumerate(base):
            params = spec.params.model_copy(update={"faults": faults})
            trial = FaultTrial(experiment.name, type(experiment).trial_fn, name, sample, dict(spec.key), params)
            key: dict[str, Scalar] = {**trial.key, "fault": name, "sample": sample}
            specs.append(TrialSpec(len(specs), key, trial, spec.seed))
    return specs


def summarize_faults(experiment: Experiment, cases: FaultFile, store: RunStore) -> dict[str, Any]:
    """``summary.json`` of a fault campaign: per fault, its trials, successes, safe stops,
    crashes, refused ticks, overruns, held commands and the largest command against its
    limit (1 is at the limit)."""
    trials = stored_trials(store)
    out: dict[str, Any] = {}
    for name in [NOMINAL, *(c.name for c in cases.fault)]:
        rows = [t.row for t in trials if t.row["fault"] == name]
        ratios = [float(r["max_command_ratio"]) for r in rows if r["max_command_ratio"] not in ("", None)]

        def total(column: str, rows: Sequence[Mapping[str, Any]] = rows) -> int:
            return sum(int(float(r[column])) for r in rows if r[column] not in ("", None))

        out[name] = {
            "trials": len(rows),
            "successes": sum(str(r["success"]) == "True" for r in rows),
            "safe_stops": sum(str(r["safe_stop"]) == "True" for r in rows),
            "crashes": sum(str(r["crashed"]) == "True" for r in rows),
            "held": sum(str(r["held"]) == "True" for r in rows) if any(r["held"] != "" for r in rows) else None,
            "max_command_ratio": max(ratios) if ratios else None,
            "refused_ticks": total("refused_ticks"),
            "overruns": total("overruns"),
            "held_ticks": total("held_ticks"),
        }
    crashes = sum(v["crashes"] for v in out.values())
    worst = [v["max_command_ratio"] for v in out.values() if v["max_command_ratio"] is not None]
    return {
        "experiment": experiment.name,
        "paper": experiment.paper,
        "trials_per_fault": cases.trials,
        "trials": len(trials),
        "crashes": crashes,
        "max_command_ratio": max(worst) if worst else None,
        "faults": out,
    }


def fault_table(summary: Mapping[str, Any]) -> Table:
    """The printed table of a fault campaign's summary."""
    rows = []
    for name, f in summary["faults"].items():
        ratio = f["max_command_ratio"]
        rows.append(
            [
                name,
                str(f["trials"]),
                f"{f['successes']}",
                "-" if f["held"] is None else f"{f['held']}",
                f"{f['safe_stops']}",
                f"{f['crashes']}",
                "-" if ratio is None or math.isnan(ratio) else f"{ratio:.3f}",
                f"{f['refused_ticks']}",
                f"{f['overruns']}/{f['held_ticks']}",
            ]
        )
    header = [
        "fault",
        "trials",
        "successes",
        "held",
        "safe stops",
        "crashes",
        "max |cmd|/limit",
        "refused ticks",
        "overruns/held cmds",
    ]
    return Table(f"{summary['experiment']}: faults (each row the same trials and seeds)", header, rows)


def run_fault_campaign(
    experiment: Experiment, config: Any, cases: FaultFile, out: Path, options: CampaignOptions | None = None
) -> tuple[RunStore, dict[str, Any]]:
    """Runs (or resumes) the fault campaign of ``config`` in ``out`` and writes its
    ``summary.json``; returns the store and the summary."""
    options = options or CampaignOptions()
    identity = {
        "fault_campaign": experiment.name,
        "config": experiment.store_config(config),
        "faults": cases.model_dump(mode="json"),
    }
    # The run directory is claimed (or checked) before any stage runs in it.
    out.mkdir(parents=True, exist_ok=True)
    claimed = out / "config.json"
    if claimed.exists() and json.loads(claimed.read_text()) != json.loads(json.dumps(identity, default=str)):
        raise CampaignMismatch(f"{out} holds another campaign (its config.json differs); choose another directory")
    with open_executor(options.executor, options.workers):
        specs = fault_specs(experiment, config, cases, out / NOMINAL_STAGES)
        key_columns: list[str] = ["fault", "sample"]
        for spec in specs:
            key_columns += [k for k in spec.key if k not in key_columns]
        store = RunStore(
            out,
            config=identity,
            key_columns=key_columns,
            metric_columns=METRICS,
            meta={"experiment": experiment.name, "workers": options.workers, "executor": options.executor.kind},
        )
        run_campaign(
            specs,
            run_fault_trial,
            store,
            workers=options.workers,
            progress=options.progress,
            description=f"{experiment.name} faults",
        )
    summary = summarize_faults(experiment, cases, store)
    store.write_json("summary.json", summary)
    return store, summary


def describe(cases: FaultFile, config: Any, experiment: Experiment) -> Sequence[str]:
    """One line per fault: its name and what it injects."""
    lines = []
    for c in cases.fault:
        parts = [f"camera {f.kind} {f.start:g}+{f.duration:g} s" for f in c.camera]
        parts += [f"encoder[{f.channel}] {f.kind} {f.start:g}+{f.duration:g} s" for f in c.encoders]
        if c.timing is not None:
            t = c.timing
            parts.append(f"ticks of {t.compute * 1e3:g} ms ({t.policy}) {t.start:g}+{t.duration:g} s")
        lines.append(f"  {c.name}: " + ", ".join(parts))
    return lines
