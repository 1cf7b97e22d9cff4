"""The run directory of a campaign.

Layout::

    config.json      the validated campaign config (and config.toml, when given as a file)
    meta.json        package version, git revision, library versions, command, seed
    trials.csv       one row per finished trial, appended as trials finish; rewritten
                     in index order when the campaign completes
    series/NNNNN.npz per-trial time series (written before the trial's row; an npz
                     deflated at level 1, which ``np.load`` reads)
    summary.json     the campaign's summary, written by the experiment
    *.png, *.mp4     plots and videos

A row in ``trials.csv`` means the trial is done: its series file was written first, and
the row is flushed and fsynced. On resume, a torn last line (the process died while
writing it) is dropped and its trial runs again.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import platform
import subprocess
import sys
import zipfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from regrasp.core.trial import Scalar, TrialResult

BASE_COLUMNS = ("index", "seed", "success", "failure")
# Deflate level of the series files: level 1 writes float series about twice as fast as
# np.savez_compressed's default level and within 1 % of its size.
SERIES_COMPRESSION = 1


def _save_npz(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    """``np.savez_compressed(path, **arrays)`` at deflate level SERIES_COMPRESSION."""
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED, compresslevel=SERIES_COMPRESSION) as zf:
        for name, array in arrays.items():
            with zf.open(f"{name}.npy", "w", force_zip64=True) as f:
                np.lib.format.write_array(f, np.asanyarray(array), allow_pickle=False)


class CampaignMismatch(RuntimeError):
    """The run directory holds another campaign (a different config)."""


@dataclass(frozen=True)
class StoredTrial:
    index: int
    seed: int
    success: bool
    failure: str | None
    row: dict[str, Scalar]


def _git_revision() -> str | None:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=Path(__file__).resolve().parent,
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None if out.returncode == 0 else None


def parse_value(value: str) -> Scalar:
    """A ``trials.csv`` cell as the run store reads it: a bool, an int, a float or text."""
    if value in ("True", "False"):
        return value == "True"
    for cast in (int, float):
        try:
            return cast(value)
        except ValueError:
            pass
    return value


class RunStore:
    """A campaign's run directory. ``key_columns`` and ``metric_columns`` fix the CSV
    header; ``config`` (JSON-able) identifies the campaign: resuming with another config
    raises :class:`CampaignMismatch`."""

    def __init__(
        self,
        root: Path | str,
        *,
        config: Mapping[str, Any],
        key_columns: Sequence[str],
        metric_columns: Sequence[str],
        config_text: str | None = None,
        meta: Mapping[str, Any] | None = None,
    ) -> None:
        self.root = Path(root)
        self.columns = [*BASE_COLUMNS, *key_columns, *metric_columns]
        self.key_columns = list(key_columns)
        self.metric_columns = list(metric_columns)
        self.config_json = json.dumps(config, sort_keys=True, indent=2, default=str)
        self.config_hash = hashlib.sha256(self.config_json.encode()).hexdigest()[:16]
        self.root.mkdir(parents=True, exist_ok=True)
        (self.root / "series").mkdir(exist_ok=True)
        config_path = self.root / "config.json"
        if config_path.exists():
            if config_path.read_text() != self.config_json:
                raise CampaignMismatch(
                    f"{self.root} holds another campaign (its config.json differs from this "
                    "config); choose another output directory or delete it"
                )
        else:
            config_path.write_text(self.config_json)
            if config_text is not None:
                (self.root / "config.toml").write_text(config_text)
        meta_path = self.root / "meta.json"
        if meta_path.exists():
            from regrasp import __version__

            written_by = json.loads(meta_path.read_text()).get("regrasp_version")
            if written_by != __version__:
                # Resuming would mix the trials of two versions in one table.
                raise CampaignMismatch(
                    f"{self.root} was written by regrasp {written_by}, this is {__version__}; "
                    "choose another output directory or delete it"
                )
        else:
            import mujoco

            from regrasp import __version__

            info = {
                "regrasp_version": __version__,
                "git_revision": _git_revision(),
                "config_hash": self.config_hash,
                "python": platform.python_version(),
                "numpy": np.__version__,
                "mujoco": mujoco.__version__,
                "command": [Path(sys.argv[0]).name, *sys.argv[1:]],
                **(meta or {}),
            }
            meta_path.write_text(json.dumps(info, indent=2, default=str))
        self._csv_path = self.root / "trials.csv"
        self._repair()

    # ----- reading -----------------------------------------------------------------
    def _repair(self) -> None:
        """Drops a torn last line, so the file holds whole rows only."""
        if not self._csv_path.exists():
            return
        data = self._csv_path.read_bytes()
        if data and not data.endswith(b"\n"):
            data = data[: data.rfind(b"\n") + 1]
            self._csv_path.write_bytes(data)

    def stored(self) -> dict[int, StoredTrial]:
        if not self._csv_path.exists():
            return {}
        out: dict[int, StoredTrial] = {}
        with self._csv_path.open(newline="") as f:
            reader = csv.DictReader(f)
            if reader.fieldnames is not None and list(reader.fieldnames) != self.columns:
                raise CampaignMismatch(f"{self._csv_path} has columns {reader.fieldnames}, expected {self.columns}")
            for raw in reader:
                row = {k: parse_value(v) for k, v in raw.items()}
                index = int(row["index"])
                out[index] = StoredTrial(
                    index=index,
                    seed=int(row["seed"]),
                    success=bool(row["success"]),
                    failure=None if raw["failure"] == "" else str(raw["failure"]),
                    row=row,
                )
        return out

    def series(self, index: int) -> dict[str, np.ndarray]:
        with np.load(self.series_path(index)) as z:
            return {k: z[k] for k in z.files}

    def series_path(self, index: int) -> Path:
        return self.root / "series" / f"{index:05d}.npz"

    # ----- writing -----------------------------------------------------------------
    def append(self, index: int, seed: int, result: TrialResult) -> None:
        """Records a finished trial: its series first, then its row, flushed to disk."""
        if result.series:
            tmp = self.series_path(index).with_suffix(".tmp.npz")
            arrays: dict[str, Any] = {k: np.asarray(v) for k, v in result.series.items()}
            _save_npz(tmp, arrays)
            os.replace(tmp, self.series_path(index))
        row = {"index": index, "seed": seed, "success": result.success, "failure": result.failure or ""}
        row.update({k: result.key.get(k, "") for k in self.key_columns})
        row.update({k: result.metrics.get(k, "") for k in self.metric_columns})
        new = not self._csv_path.exists() or self._csv_path.stat().st_size == 0
        buf = io.StringIO()
        writer = csv.DictWriter(buf, fieldnames=self.columns, lineterminator="\n")
        if new:
            writer.writeheader()
        writer.writerow(row)
        with self._csv_path.open("a", newline="") as f:
            f.write(buf.getvalue())
            f.flush()
            os.fsync(f.fileno())

    def finalize(self) -> None:
        """Rewrites ``trials.csv`` in index order (the file is otherwise in finishing order)."""
        rows = sorted(self.stored().values(), key=lambda s: s.index)
        tmp = self._csv_path.with_suffix(".tmp")
        with tmp.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=self.columns, lineterminator="\n")
            writer.writeheader()
            for s in rows:
                writer.writerow({k: s.row[k] for k in self.columns})
        os.replace(tmp, self._csv_path)

    def write_json(self, name: str, payload: Mapping[str, Any]) -> Path:
        path = self.root / name
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(payload, indent=2, default=_json_default) + "\n")
        os.replace(tmp, path)
        return path


def _json_default(value: object) -> object:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON-serialisable: {type(value).__name__}")


def failure_counts(trials: Iterable[StoredTrial]) -> dict[str, int]:
    """How many of ``trials`` failed, by failure class (``"unknown"`` where a failed trial
    names none), in the order the classes first occur in ``trials``."""
    out: dict[str, int] = {}
    for t in trials:
        if not t.success:
            name = t.failure or "unknown"
            out[name] = out.get(name, 0) + 1
    return out


def rows_of(stored: Iterable[StoredTrial]) -> list[dict[str, Scalar]]:
    return [s.row for s in sorted(stored, key=lambda s: s.index)]
