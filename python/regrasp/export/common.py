"""What both export formats share: the trials that become episodes, a trial's series
split into per-tick and untimed ones, the tick rate, the output directory and the
report of an export."""

from __future__ import annotations

import shutil
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import numpy.typing as npt

from regrasp.campaign.store import StoredTrial
from regrasp.export.features import DatasetFeatures
from regrasp.export.render import DEFAULT_SIZE
from regrasp.export.run import ExportError, StoredRun

__all__ = [
    "DEFAULT_OPTIONS",
    "ExportOptions",
    "ExportReport",
    "Progress",
    "episode_trials",
    "prepare_out",
    "removed_on_failure",
    "split_series",
    "tick_rate",
]

Array = npt.NDArray[np.float64]
Progress = Callable[[int, int, StoredTrial], None]
"""``progress(done, total, trial)``, called before each episode is written."""


@dataclass(frozen=True)
class ExportOptions:
    """How a run is exported: ``trials`` (their indices; default every one that recorded
    series), ``video`` an MP4 per episode of ``size`` (width, height) pixels, ``overwrite``
    a dataset written before, ``progress`` called before each episode."""

    trials: Sequence[int] | None = None
    video: bool = False
    size: tuple[int, int] = DEFAULT_SIZE
    overwrite: bool = False
    progress: Progress | None = None


#: Every trial with series, no video.
DEFAULT_OPTIONS = ExportOptions()


def begin_export(
    run: StoredRun, out: Path | str, options: ExportOptions, marker: str
) -> tuple[Path, list[StoredTrial], list[int]]:
    """The output directory (new, empty, or with ``overwrite`` one holding ``marker``),
    the trials to export and those without series."""
    out = Path(out)
    chosen, without = episode_trials(run, options.trials)
    prepare_out(out, marker, overwrite=options.overwrite)
    return out, chosen, without


@dataclass
class ExportReport:
    """What an export wrote: its directory, the episodes (trials with series) and their
    frames, the videos, and the trials left out because they recorded no series."""

    out: Path
    format: str
    episodes: int = 0
    frames: int = 0
    videos: int = 0
    without_series: list[int] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def episode_trials(run: StoredRun, trials: Sequence[int] | None) -> tuple[list[StoredTrial], list[int]]:
    """The trials to export (``trials``: their indices, default every one with series)
    and the indices of the run's trials without series (``--trials`` names a bad one)."""
    without = [t.index for t in run.trials if not run.has_series(t.index)]
    if trials:
        chosen = []
        for index in trials:
            if not any(t.index == index for t in run.trials):
                raise ExportError(f"--trials: {run.root} holds no trial {index} (trials 0 to {len(run.trials) - 1})")
            if index in without:
                raise ExportError(f"--trials: trial {index} recorded no series, so it cannot be an episode")
            chosen.append(run.trial(index))
        return chosen, without
    chosen = [t for t in run.trials if run.has_series(t.index)]
    if not chosen:
        raise ExportError(f"{run.root}: no trial recorded series (series/ is empty): nothing to export")
    return chosen, without


def split_series(features: DatasetFeatures, series: Mapping[str, Array]) -> tuple[dict[str, Array], dict[str, Array]]:
    """A trial's series split into the per-tick ones (as long as ``t``) and the untimed
    ones (declared so, or of another length)."""
    if "t" not in series:
        raise ExportError("the trial's series hold no clock t")
    n = len(series["t"])
    ticks: dict[str, Array] = {}
    untimed: dict[str, Array] = {}
    for name, values in series.items():
        a = np.asarray(values)
        if features.is_untimed(name) or a.ndim == 0 or a.shape[0] != n:
            untimed[name] = a
        else:
            ticks[name] = a
    return ticks, untimed


def tick_rate(t: Array) -> float:
    """The control rate (Hz) of a trial's clock, which must tick evenly."""
    t = np.asarray(t, dtype=np.float64)
    if len(t) < 2:
        raise ExportError("a trial with fewer than 2 ticks has no rate")
    steps = np.diff(t)
    period = float(np.median(steps))
    if period <= 0 or not np.allclose(steps, period, rtol=1e-6, atol=1e-12):
        raise ExportError(f"the trial's clock does not tick evenly (steps from {steps.min()} to {steps.max()} s)")
    fps = 1.0 / period
    return float(round(fps)) if abs(fps - round(fps)) < 1e-6 * fps else fps


def prepare_out(out: Path, marker: str, *, overwrite: bool) -> None:
    """Makes ``out`` ready for an export: new or empty, or with ``overwrite`` a previous
    export of the format (it holds ``marker``) that is removed first."""
    if out.exists() and not out.is_dir():
        raise ExportError(f"--out {out}: a file is there")
    if out.exists() and any(out.iterdir()):
        if not overwrite:
            raise ExportError(f"--out {out} is not empty: choose a new directory, or --overwrite a previous export")
        if not (out / marker).exists():
            raise ExportError(f"--out {out} is not empty and holds no previous export ({marker}): not overwritten")
        shutil.rmtree(out)
    out.mkdir(parents=True, exist_ok=True)


@contextmanager
def removed_on_failure(out: Path) -> Iterator[None]:
    """Removes ``out`` (made ready by :func:`prepare_out`: it held nothing else) when the
    export inside fails, so that no half-written dataset is left."""
    try:
        yield
    except BaseException:
        shutil.rmtree(out, ignore_errors=True)
        raise
