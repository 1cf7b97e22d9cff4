"""A stored run directory read as it is (:func:`open_run`): its experiment (``meta.json``),
its config, its trials (``trials.csv``, typed as the run store types them) and their
series. Nothing is written there, and a run written by another version of regrasp reads
as well (the run store itself refuses to resume one)."""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.campaign.spec import TrialSpec
from regrasp.campaign.store import StoredTrial, parse_value
from regrasp.core.config_errors import ConfigError
from regrasp.experiments import registry
from regrasp.experiments.protocol import Experiment

__all__ = ["ExportError", "StoredRun", "open_run", "parse_value"]

Array = npt.NDArray[np.float64]


class ExportError(ConfigError):
    """A run that cannot be exported as asked (the message names the file or the option)."""


@dataclass
class StoredRun:
    """A run directory (module docs): ``columns`` are those of ``trials.csv`` (a column
    repeated with the same values, as the four-finger key's ``seed``, once)."""

    root: Path
    experiment: Experiment
    config: Any
    config_json: dict[str, Any]
    meta: dict[str, Any]
    columns: list[str]
    trials: list[StoredTrial]
    _specs: list[TrialSpec] | None = field(default=None, repr=False)

    def provenance(self) -> dict[str, Any]:
        """Where an export comes from: the experiment, its paper, the run directory's
        name, and the package version, git revision and config hash that made it."""
        return {
            "experiment": self.experiment.name,
            "paper": self.experiment.paper,
            "run": self.root.name,
            "regrasp_version": self.meta.get("regrasp_version"),
            "git_revision": self.meta.get("git_revision"),
            "config_hash": self.meta.get("config_hash"),
        }

    def series_path(self, index: int) -> Path:
        return self.root / "series" / f"{index:05d}.npz"

    def has_series(self, index: int) -> bool:
        return self.series_path(index).exists()

    def series(self, index: int) -> dict[str, Array]:
        """The recorded series of trial ``index`` (every array of its npz file)."""
        path = self.series_path(index)
        if not path.exists():
            raise ExportError(f"{self.root}: trial {index} recorded no series (no series/{path.name})")
        with np.load(path) as z:
            return {k: z[k] for k in z.files}

    def trial(self, index: int) -> StoredTrial:
        for t in self.trials:
            if t.index == index:
                return t
        raise ExportError(f"{self.root} holds no trial {index} (trials.csv has {len(self.trials)} rows)")

    def spec(self, index: int) -> TrialSpec:
        """The spec trial ``index`` ran from (a flat experiment's: :meth:`Experiment.specs`
        of the stored config), checked against its stored seed."""
        if self.experiment.is_staged():
            raise ExportError(f"{self.experiment.name} runs in stages: its trials' specs are not in its config")
        if self._specs is None:
            self._specs = list(self.experiment.specs(self.config))
        spec = next((s for s in self._specs if s.index == index), None)
        stored = self.trial(index)
        if spec is None or spec.seed != stored.seed:
            raise ExportError(
                f"{self.root}: trial {index} is not the config's trial {index} (its seed differs): the run was "
                "made by another version of the experiment"
            )
        return spec


def _read_trials(path: Path) -> tuple[list[str], list[StoredTrial]]:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return [], []
    header = rows[0]
    # A repeated column (the four-finger key's "seed" beside the shared one) is kept once
    # when it repeats the first's values, else under "<name>.<position>".
    keep: list[tuple[int, str]] = []
    first: dict[str, int] = {}
    for i, name in enumerate(header):
        if name not in first:
            first[name] = i
            keep.append((i, name))
        elif any(len(r) > i and r[i] != r[first[name]] for r in rows[1:]):
            keep.append((i, f"{name}.{i}"))
    trials = []
    for raw in rows[1:]:
        if len(raw) != len(header):
            continue  # a torn last line (the store drops it too)
        row = {name: parse_value(raw[i]) for i, name in keep}
        trials.append(
            StoredTrial(
                index=int(row["index"]),
                seed=int(row["seed"]),
                success=bool(row["success"]),
                failure=None if raw[first["failure"]] == "" else str(raw[first["failure"]]),
                row=row,
            )
        )
    trials.sort(key=lambda t: t.index)
    return [name for _, name in keep], trials


def open_run(root: Path | str) -> StoredRun:
    """Reads the run directory ``root``. Raises :class:`ExportError` naming what is
    missing: the directory, ``meta.json`` (or its experiment), ``config.json`` or
    ``trials.csv``; a directory of a multi-seed run points to its seeds' directories."""
    root = Path(root)
    if not root.is_dir():
        raise ExportError(f"RUN_DIR {root}: no such directory")
    missing = [name for name in ("meta.json", "config.json", "trials.csv") if not (root / name).exists()]
    if missing:
        seeds = sorted(p.name for p in root.glob("seed-*") if p.is_dir())
        hint = f"; a multi-seed run: export one seed's directory ({', '.join(seeds)})" if seeds else ""
        raise ExportError(f"RUN_DIR {root} is no run directory: {', '.join(missing)} missing{hint}")
    meta = json.loads((root / "meta.json").read_text())
    name = meta.get("experiment")
    if not isinstance(name, str):
        raise ExportError(f"{root}/meta.json names no experiment")
    try:
        experiment = registry.get(name)
    except KeyError as e:
        raise ExportError(f"{root}: {e.args[0]}") from None
    config_json = json.loads((root / "config.json").read_text())
    try:
        config = experiment.config_from_store(config_json)
    except ConfigError as e:
        raise ExportError(f"{root}/config.json is not a config of {name}: {e}") from None
    columns, trials = _read_trials(root / "trials.csv")
    return StoredRun(root, experiment, config, config_json, meta, columns, trials)
