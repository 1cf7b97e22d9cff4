"""A stored run as a LeRobot dataset (:mod:`regrasp.datasets.lerobot`, codebase version
v3.0): one episode per trial that recorded series, one frame per control tick.

Each frame holds

* ``observation.state`` (float64, its ``names`` the series): what the controller read,
  as declared in :mod:`regrasp.export.features` (absent where the series hold none);
* ``action`` (float64): what it commanded (absent where the series hold none);
* ``controller.<series>``: the controller's own state (phase, beliefs, references);
* ``truth.<series>``: the simulator's ground truth, flagged by its prefix and listed in
  ``info.json``'s ``regrasp.truth``: never an observation;
* ``time``: the trial's own clock (s; the in-hand trials count from the start of
  rotating); ``timestamp`` is LeRobot's, from the episode's first frame;
* ``next.reward`` (1 on the last frame of a successful trial, else 0), ``next.done``
  (the last frame) and ``next.success`` (the last frame of a successful trial);
* with ``video``, ``truth.images.scene``: a rendered view of the plant (one frame a tick,
  :mod:`regrasp.export.render`), an MP4 per episode.

An episode's row in ``meta/episodes`` carries its trial's row of ``trials.csv``
(``trial/<column>``) and the series that are not sampled at the ticks
(``series/<name>``: the throw's plan, the camera's frames).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from regrasp.datasets.lerobot import DatasetError, DatasetWriter, Feature, video_feature
from regrasp.export.common import (
    DEFAULT_OPTIONS,
    ExportOptions,
    ExportReport,
    begin_export,
    removed_on_failure,
    split_series,
    tick_rate,
)
from regrasp.export.features import DatasetFeatures, features_of
from regrasp.export.render import write_video
from regrasp.export.run import ExportError, StoredRun

__all__ = ["VIDEO_KEY", "export_lerobot"]

VIDEO_KEY = "truth.images.scene"
"""The video feature: a rendered view of the simulator's state (ground truth, not a camera
the controller had)."""


def _layout(features: DatasetFeatures, ticks: dict[str, Any], trial: int) -> dict[str, list[str]]:
    """The per-tick series by group (``observation`` and ``action`` in their declared
    order, the rest in the series' order)."""
    for group in ("observation", "action"):
        missing = [n for n in getattr(features, group) if n not in ticks]
        if missing:
            raise ExportError(
                f"trial {trial}'s series hold no {missing} (its {group}, declared in the export features)"
            )
    out: dict[str, list[str]] = {
        "observation": list(features.observation),
        "action": list(features.action),
        "controller": [],
        "truth": [],
        "time": [],
    }
    for name in ticks:
        group = features.group(name)
        if group in ("controller", "truth", "time"):
            out[group].append(name)
    return out


def _features(layout: dict[str, list[str]], video: tuple[int, int] | None, fps: float) -> dict[str, Feature]:
    out: dict[str, Feature] = {}
    if layout["observation"]:
        out["observation.state"] = Feature("float64", (len(layout["observation"]),), tuple(layout["observation"]))
    if layout["action"]:
        out["action"] = Feature("float64", (len(layout["action"]),), tuple(layout["action"]))
    out["time"] = Feature("float64", (1,))
    for name in layout["controller"]:
        out[f"controller.{name}"] = Feature("float64", (1,))
    for name in layout["truth"]:
        out[f"truth.{name}"] = Feature("float64", (1,))
    out["next.reward"] = Feature("float32", (1,))
    out["next.done"] = Feature("bool", (1,))
    out["next.success"] = Feature("bool", (1,))
    if video is not None:
        width, height = video
        out[VIDEO_KEY] = video_feature(height, width, fps)
    return out


def _frames(layout: dict[str, list[str]], ticks: dict[str, Any], success: bool) -> dict[str, Any]:
    n = len(ticks["t"])
    last = np.arange(n) == n - 1
    out: dict[str, Any] = {}
    if layout["observation"]:
        out["observation.state"] = np.column_stack([ticks[k] for k in layout["observation"]]).astype(np.float64)
    if layout["action"]:
        out["action"] = np.column_stack([ticks[k] for k in layout["action"]]).astype(np.float64)
    out["time"] = np.asarray(ticks["t"], dtype=np.float64)
    for name in layout["controller"]:
        out[f"controller.{name}"] = np.asarray(ticks[name], dtype=np.float64)
    for name in layout["truth"]:
        out[f"truth.{name}"] = np.asarray(ticks[name], dtype=np.float64)
    out["next.reward"] = (last & success).astype(np.float32)
    out["next.done"] = last
    out["next.success"] = last & success
    return out


def export_lerobot(run: StoredRun, out: Path | str, options: ExportOptions = DEFAULT_OPTIONS) -> ExportReport:
    """Writes ``run`` as a LeRobot dataset in ``out`` (module docs), the trials and
    videos ``options`` says. ``out`` must be new or empty (or, with ``overwrite``, a
    dataset written before)."""
    out, chosen, without = begin_export(run, out, options, "meta/info.json")
    features = features_of(run.experiment)
    video, size, progress = options.video, options.size, options.progress
    with removed_on_failure(out):
        report = ExportReport(out, "lerobot", without_series=without)
        writer: DatasetWriter | None = None
        layout: dict[str, list[str]] | None = None
        names: set[str] = set()
        fps = 0.0
        try:
            for done, trial in enumerate(chosen):
                if progress is not None:
                    progress(done, len(chosen), trial)
                series = run.series(trial.index)
                if features.derive is not None:
                    series = {**series, **features.derive(series, run.config)}
                ticks, untimed = split_series(features, series)
                if writer is None:
                    fps = tick_rate(ticks["t"])
                    layout = _layout(features, ticks, trial.index)
                    names = set(ticks)
                    writer = DatasetWriter(
                        out,
                        fps=fps,
                        features=_features(layout, size if video else None, fps),
                        robot_type=features.robot_type,
                        overwrite=True,
                    )
                assert layout is not None
                if set(ticks) != names:
                    raise ExportError(
                        f"trial {trial.index} records other series than trial {chosen[0].index}: "
                        f"{sorted(set(ticks) ^ names)}; export them apart (--trials)"
                    )
                rate = tick_rate(ticks["t"])
                if rate != fps:
                    raise ExportError(
                        f"trial {trial.index} ticks at {rate:g} Hz, trial {chosen[0].index} at {fps:g} Hz"
                    )
                videos = {}
                if video:
                    videos[VIDEO_KEY] = write_video(writer.video_path(VIDEO_KEY), fps, run, trial, series, size)
                    report.videos += 1
                extra: dict[str, Any] = {f"trial/{k}": v for k, v in trial.row.items()}
                extra["trial/failure"] = trial.failure
                extra.update({f"series/{k}": np.asarray(v).tolist() for k, v in untimed.items()})
                writer.add_episode(
                    _frames(layout, ticks, trial.success), features.task(trial.row), extra=extra, videos=videos
                )
                report.episodes += 1
                report.frames += len(ticks["t"])
            assert writer is not None and layout is not None
            writer.close({"regrasp": _provenance(run, features, layout, without, report)})
        except DatasetError as e:
            raise ExportError(str(e)) from None
    report.notes += _notes(run, features, without)
    return report


def _provenance(
    run: StoredRun, features: DatasetFeatures, layout: dict[str, list[str]], without: list[int], report: ExportReport
) -> dict[str, Any]:
    """``info.json``'s ``regrasp`` block: where the dataset comes from and what its features are."""
    return {
        **run.provenance(),
        "seed": run.config_json.get("seed"),
        "observation": layout["observation"],
        "action": layout["action"],
        "controller": [f"controller.{n}" for n in layout["controller"]],
        "truth": [f"truth.{n}" for n in layout["truth"]] + ([VIDEO_KEY] if report.videos else []),
        "derived": list(features.derived),
        "derived_note": features.derived_note,
        "not_recorded": features.not_recorded,
        "reward": "next.reward is 1 on the last frame of a successful trial (the judge's verdict), else 0",
        "trials": len(run.trials),
        "trials_without_series": without,
    }


def _notes(run: StoredRun, features: DatasetFeatures, without: list[int]) -> list[str]:
    notes = []
    if without:
        notes.append(
            f"{len(without)} of {len(run.trials)} trials recorded no series and are not episodes: "
            + ", ".join(map(str, without))
        )
    if features.not_recorded:
        notes.append(f"not in the series: {features.not_recorded}")
    if features.derived_note:
        notes.append(features.derived_note)
    return notes
