"""A stored run as plain Parquet: the run directory's tables in a columnar format any
tool reads (pyarrow, pandas, polars, DuckDB, Spark).

::

    trials.parquet              trials.csv, typed: bools, integers (uint64 for seeds past
                                int64), floats, text (an empty cell is null)
    series/NNNNN.parquet        trial NNNNN's per-tick series, one float64 column each, in
                                the npz file's order; each column's field metadata says its
                                group (observation, action, controller, truth, time)
    series/NNNNN.<group>.parquet  the series not sampled at the ticks (the throw's plan,
                                the camera's frames), one file per group of one length
    videos/NNNNN.mp4            with --video, a rendered view, one frame a tick
    config.json, summary.json   copied from the run directory
    run.json                    the experiment, the versions that made the run, the fps

Only the trials that recorded series have series files (``trials.parquet`` holds all).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from regrasp.datasets.lerobot import arrow_column
from regrasp.export import common
from regrasp.export.features import DatasetFeatures, features_of
from regrasp.export.render import write_video
from regrasp.export.run import StoredRun

__all__ = ["export_parquet", "trials_table"]


def trials_table(run: StoredRun) -> pa.Table:
    """``trials.csv`` as an Arrow table, a column per CSV column (an empty cell is null)."""
    columns = {}
    for name in run.columns:
        values = [t.row.get(name) for t in run.trials]
        columns[name] = arrow_column([None if v == "" else v for v in values])
    return pa.table(columns)


def _series_table(features: DatasetFeatures, columns: dict[str, Any], meta: dict[str, Any]) -> pa.Table:
    fields = []
    arrays = []
    for name, values in columns.items():
        a = np.atleast_1d(np.asarray(values))
        array = pa.array(a) if a.ndim == 1 else pa.FixedSizeListArray.from_arrays(pa.array(a.reshape(-1)), a.shape[1])
        fields.append(pa.field(name, array.type, metadata={"group": features.group(name)}))
        arrays.append(array)
    schema = pa.schema(fields, metadata={"regrasp": json.dumps(meta)})
    return pa.Table.from_arrays(arrays, schema=schema)


def _untimed_groups(features: DatasetFeatures, untimed: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """The untimed series by file: a declared prefix's series of one length together
    (``plan_*`` in ``.plan``), every other one alone (``.<name>``)."""
    groups: dict[str, dict[str, Any]] = {}
    for name, values in untimed.items():
        prefix = next((p for p in features.untimed if name.startswith(p)), None)
        key = prefix.rstrip("_") if prefix else name
        groups.setdefault(key, {})[name] = values
    out: dict[str, dict[str, Any]] = {}
    for key, members in groups.items():
        if len({np.atleast_1d(np.asarray(v)).shape[0] for v in members.values()}) == 1:
            out[key] = members
        else:
            out.update({name: {name: v} for name, v in members.items()})
    return out


def export_parquet(
    run: StoredRun, out: Path | str, options: common.ExportOptions = common.DEFAULT_OPTIONS
) -> common.ExportReport:
    """Writes ``run`` as Parquet in ``out`` (module docs); ``options.trials`` limits the
    series (and videos) written to those trials."""
    out, chosen, without = common.begin_export(run, out, options, "trials.parquet")
    features = features_of(run.experiment)
    video, size, progress = options.video, options.size, options.progress
    with common.removed_on_failure(out):
        report = common.ExportReport(out, "parquet", without_series=without)
        pq.write_table(trials_table(run), out / "trials.parquet")
        (out / "series").mkdir()
        fps: float | None = None
        for done, trial in enumerate(chosen):
            if progress is not None:
                progress(done, len(chosen), trial)
            series = run.series(trial.index)
            ticks, untimed = common.split_series(features, series)
            rate = common.tick_rate(ticks["t"])
            fps = rate if fps is None else fps
            meta = {"experiment": run.experiment.name, "trial": trial.index, "fps": rate}
            pq.write_table(_series_table(features, ticks, meta), out / "series" / f"{trial.index:05d}.parquet")
            for key, members in _untimed_groups(features, untimed).items():
                table = _series_table(features, members, {**meta, "untimed": True})
                pq.write_table(table, out / "series" / f"{trial.index:05d}.{key}.parquet")
            if video:
                write_video(out / "videos" / f"{trial.index:05d}.mp4", rate, run, trial, series, size)
                report.videos += 1
            report.episodes += 1
            report.frames += len(ticks["t"])
        for name in ("config.json", "summary.json"):
            if (run.root / name).exists():
                shutil.copyfile(run.root / name, out / name)
        info = {
            **run.provenance(),
            "fps": fps,
            "trials": len(run.trials),
            "trials_with_series": [t.index for t in chosen],
            "trials_without_series": without,
            "not_recorded": features.not_recorded,
        }
        (out / "run.json").write_text(json.dumps(info, indent=2) + "\n")
    if without:
        report.notes.append(
            f"{len(without)} of {len(run.trials)} trials recorded no series (trials.parquet has them all): "
            + ", ".join(map(str, without))
        )
    return report
