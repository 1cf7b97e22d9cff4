"""LeRobot's dataset layout, ``LeRobotDataset`` codebase version v3.0, written and read
with pyarrow alone (LeRobot itself, which needs torch, is not a dependency).

A dataset is a directory::

    meta/info.json                              codebase_version, robot_type, fps, features
                                                (name -> dtype, shape, names), totals, splits,
                                                data_path and video_path templates
    meta/stats.json                             per feature: min, max, mean, std, count and
                                                the quantiles q01, q10, q50, q90, q99
    meta/tasks.parquet                          the tasks (strings) and their task_index
    meta/episodes/chunk-000/file-000.parquet    one row per episode: its length, tasks, where
                                                its frames and videos are, its own stats
    data/chunk-000/file-000.parquet             one row per frame, every episode in turn:
                                                timestamp, frame_index, episode_index, index,
                                                task_index and the features
    videos/<key>/chunk-000/file-NNN.mp4         a video feature's frames

as LeRobot's own writer makes it (``lerobot/datasets/utils.py``: the same file names,
path templates, info keys and episode columns), with these differences:

* every episode's video is a file of its own (``file-NNN`` is the episode's index within
  its chunk), where LeRobot packs episodes into files up to a size; the episodes table
  says where each one is, as LeRobot's does (``videos/<key>/from_timestamp`` is 0);
* data files roll over at :data:`DATA_FILES_SIZE_IN_MB` of Arrow data, not of Parquet;
* the statistics are exact (numpy over every frame, NaN ignored; images over a sample of
  frames), where LeRobot approximates quantiles with histograms;
* a feature may be ``float64`` (LeRobot's recorder writes ``float32``): the numbers are
  kept as they were computed;
* no Hugging Face ``datasets`` schema is embedded in the Parquet files (LeRobot's loader
  casts to the features of ``info.json`` anyway).

:class:`DatasetWriter` writes one, episode by episode; :func:`open_dataset` reads one
back (this package's or LeRobot's own, whose vectors may be variable-length lists).
"""

from __future__ import annotations

import json
import math
import shutil
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import pyarrow as pa
import pyarrow.parquet as pq

from regrasp.datasets.video import CODEC, PIX_FMT, VideoStats, aggregate_video_stats

__all__ = [
    "CHUNKS_SIZE",
    "CODEBASE_VERSION",
    "DATA_PATH",
    "EPISODES_PATH",
    "INDEX_FEATURES",
    "QUANTILES",
    "VIDEO_PATH",
    "Dataset",
    "DatasetError",
    "DatasetWriter",
    "Feature",
    "arrow_column",
    "feature_stats",
    "open_dataset",
    "video_feature",
]

CODEBASE_VERSION = "v3.0"
CHUNKS_SIZE = 1000
"""Files per chunk directory, LeRobot's default."""
DATA_FILES_SIZE_IN_MB = 100
VIDEO_FILES_SIZE_IN_MB = 200
INFO_PATH = "meta/info.json"
STATS_PATH = "meta/stats.json"
TASKS_PATH = "meta/tasks.parquet"
DATA_PATH = "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
VIDEO_PATH = "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4"
EPISODES_PATH = "meta/episodes/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
QUANTILES = (0.01, 0.10, 0.50, 0.90, 0.99)
_QUANTILE_KEYS = tuple(f"q{round(q * 100):02d}" for q in QUANTILES)
_ARROW = {
    "float32": pa.float32(),
    "float64": pa.float64(),
    "int32": pa.int32(),
    "int64": pa.int64(),
    "bool": pa.bool_(),
}
_NUMPY = {"float32": np.float32, "float64": np.float64, "int32": np.int32, "int64": np.int64, "bool": np.bool_}

Array = npt.NDArray[Any]


class DatasetError(ValueError):
    """A dataset that cannot be written or read as asked (the message names the file or feature)."""


@dataclass(frozen=True)
class Feature:
    """One feature of ``meta/info.json``: its ``dtype`` (``float32``, ``float64``,
    ``int32``, ``int64``, ``bool`` or ``video``), ``shape`` (``(1,)`` for a scalar,
    ``(k,)`` for a vector, ``(height, width, 3)`` for a video), ``names`` (one per
    element of a vector; ``height, width, channels`` for a video) and, for a video,
    ``info`` (codec, pixel format, fps)."""

    dtype: str
    shape: tuple[int, ...]
    names: tuple[str, ...] | None = None
    info: Mapping[str, Any] | None = None

    def __post_init__(self) -> None:
        if self.dtype != "video" and self.dtype not in _ARROW:
            raise DatasetError(f"feature dtype must be one of {[*_ARROW, 'video']}, got {self.dtype!r}")
        if not self.shape or any(int(s) < 0 for s in self.shape):
            raise DatasetError(f"feature shape must be a non-empty tuple of sizes, got {self.shape}")
        if self.dtype != "video" and len(self.shape) != 1:
            raise DatasetError(f"a numeric feature is a scalar (1,) or a vector (k,), got shape {self.shape}")
        if self.dtype == "video" and (len(self.shape) != 3 or self.shape[2] != 3):
            raise DatasetError(f"a video feature has shape (height, width, 3), got {self.shape}")
        if self.dtype != "video" and self.names is not None and len(self.names) != self.shape[0]:
            raise DatasetError(f"a feature of shape {self.shape} needs {self.shape[0]} names, got {len(self.names)}")

    @property
    def is_video(self) -> bool:
        return self.dtype == "video"

    @property
    def is_scalar(self) -> bool:
        return self.shape == (1,)

    def arrow_type(self) -> pa.DataType:
        """The Parquet column's type: the scalar, or a fixed-size list of ``shape[0]``."""
        scalar = _ARROW[self.dtype]
        return scalar if self.is_scalar else pa.list_(scalar, self.shape[0])

    def as_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "dtype": self.dtype,
            "shape": list(self.shape),
            "names": list(self.names) if self.names is not None else None,
        }
        if self.info is not None:
            out["info"] = dict(self.info)
        return out

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Feature:
        names = data.get("names")
        # LeRobot writes some names as a mapping ({"motors": [...]}) or a list of lists.
        if isinstance(names, Mapping):
            names = next(iter(names.values()), None)
        flat = (
            tuple(str(n) for n in names) if isinstance(names, list) and all(isinstance(n, str) for n in names) else None
        )
        dtype = str(data["dtype"])
        shape = tuple(int(s) for s in data["shape"])
        if dtype not in _ARROW and dtype != "video":
            dtype = "float64" if dtype.startswith("float") else "int64" if dtype.startswith(("int", "uint")) else dtype
        if dtype != "video" and flat is not None and len(flat) != shape[0]:
            flat = None
        return cls(dtype, shape, flat, data.get("info"))


INDEX_FEATURES: dict[str, Feature] = {
    "timestamp": Feature("float32", (1,)),
    "frame_index": Feature("int64", (1,)),
    "episode_index": Feature("int64", (1,)),
    "index": Feature("int64", (1,)),
    "task_index": Feature("int64", (1,)),
}
"""The columns every frame has (LeRobot's ``DEFAULT_FEATURES``): seconds from the
episode's start, the frame's index in its episode, the episode's, the frame's in the
dataset and its task's."""


def video_feature(height: int, width: int, fps: float) -> Feature:
    """A video feature of frames of this size played at ``fps`` (LeRobot's ``info`` keys)."""
    fps = int(fps) if float(fps).is_integer() else float(fps)
    return Feature(
        "video",
        (height, width, 3),
        ("height", "width", "channels"),
        {
            "video.height": height,
            "video.width": width,
            "video.codec": CODEC,
            "video.pix_fmt": PIX_FMT,
            "video.is_depth_map": False,
            "video.fps": fps,
            "video.channels": 3,
            "has_audio": False,
        },
    )


# ----- statistics ------------------------------------------------------------------
def feature_stats(values: Array) -> dict[str, Array]:
    """``min``, ``max``, ``mean``, ``std``, ``count`` and the quantiles (``q01`` ...
    ``q99``) of ``values`` ((n,) or (n, k)) over its frames, per element (shape (k,);
    (1,) for a scalar), NaN ignored; ``count`` is the number of frames."""
    a = np.asarray(values, dtype=np.float64)
    a = a.reshape(len(a), -1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # an all-NaN element gives NaN
        out: dict[str, Array] = {
            "min": np.nanmin(a, axis=0) if len(a) else np.full(a.shape[1], np.nan),
            "max": np.nanmax(a, axis=0) if len(a) else np.full(a.shape[1], np.nan),
            "mean": np.nanmean(a, axis=0),
            "std": np.nanstd(a, axis=0),
            "count": np.array([len(a)]),
        }
        quantiles = np.nanquantile(a, QUANTILES, axis=0) if len(a) else np.full((len(QUANTILES), a.shape[1]), np.nan)
    for key, q in zip(_QUANTILE_KEYS, quantiles):
        out[key] = q
    return out


def _json_number(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _stats_json(stats: Mapping[str, Array]) -> dict[str, Any]:
    """Lists for ``stats.json`` (a NaN, an element never finite, is written as null)."""
    out: dict[str, Any] = {}
    for key, value in stats.items():
        a = np.asarray(value)
        if key == "count":
            out[key] = [int(v) for v in a.reshape(-1)]
        else:
            out[key] = _nested(a.astype(np.float64).tolist())
    return out


def _nested(value: Any) -> Any:
    if isinstance(value, list):
        return [_nested(v) for v in value]
    return _json_number(float(value))


# ----- Arrow columns -----------------------------------------------------------------
def _feature_array(name: str, feature: Feature, values: Array, n: int) -> pa.Array:
    a = np.asarray(values)
    width = feature.shape[0]
    expected = (n,) if feature.is_scalar else (n, width)
    if feature.is_scalar and a.shape == (n, 1):
        a = a[:, 0]
    if a.shape != expected:
        raise DatasetError(f"feature {name!r} must have shape {expected} for {n} frames, got {a.shape}")
    a = a.astype(_NUMPY[feature.dtype], copy=False)
    if feature.is_scalar:
        return pa.array(a, type=_ARROW[feature.dtype])
    flat = pa.array(np.ascontiguousarray(a).reshape(-1), type=_ARROW[feature.dtype])
    return pa.FixedSizeListArray.from_arrays(flat, width)


def arrow_column(values: Sequence[Any]) -> pa.Array:
    """An Arrow column of Python values of one kind (None allowed): bools, integers
    (int64, or uint64 past its range), numbers, strings or lists."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return pa.array(values, type=pa.bool_())
    if present and all(isinstance(v, int) and not isinstance(v, bool) for v in present):
        big = any(v > np.iinfo(np.int64).max for v in present)
        return pa.array(values, type=pa.uint64() if big and min(present) >= 0 else pa.int64())
    if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return pa.array([None if v is None else float(v) for v in values], type=pa.float64())
    if present and all(isinstance(v, str) for v in present):
        return pa.array(values, type=pa.string())
    return pa.array(values)


def _python(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_python(v) for v in value]
    return value


def _write_table(rows: Sequence[Mapping[str, Any]], path: Path) -> None:
    """Rows of Python values (the union of their keys, in first-seen order) as Parquet."""
    names: list[str] = []
    for row in rows:
        names += [k for k in row if k not in names]
    columns = {name: arrow_column([_python(row.get(name)) for row in rows]) for name in names}
    path.parent.mkdir(parents=True, exist_ok=True)
    pq.write_table(pa.table(columns), path)


def _pandas_tasks_metadata() -> bytes:
    """The pandas metadata of ``meta/tasks.parquet`` (as LeRobot's ``DataFrame.to_parquet``
    writes it): the task strings are the frame's index, ``task_index`` its column."""
    return json.dumps(
        {
            "index_columns": ["task"],
            "column_indexes": [
                {
                    "name": None,
                    "field_name": None,
                    "pandas_type": "unicode",
                    "numpy_type": "object",
                    "metadata": {"encoding": "UTF-8"},
                }
            ],
            "columns": [
                {
                    "name": "task_index",
                    "field_name": "task_index",
                    "pandas_type": "int64",
                    "numpy_type": "int64",
                    "metadata": None,
                },
                {
                    "name": "task",
                    "field_name": "task",
                    "pandas_type": "unicode",
                    "numpy_type": "object",
                    "metadata": None,
                },
            ],
            "creator": {"library": "pyarrow", "version": pa.__version__},
            "pandas_version": "2.2.3",
        }
    ).encode()


# ----- writing -----------------------------------------------------------------------
def _chunk_file(index: int) -> tuple[int, int]:
    return index // CHUNKS_SIZE, index % CHUNKS_SIZE


@dataclass
class _Episode:
    row: dict[str, Any]
    video_stats: dict[str, VideoStats] = field(default_factory=dict)


class DatasetWriter:
    """Writes a dataset into ``root`` (module docs), episode by episode.

    ``features`` are the dataset's own (beside :data:`INDEX_FEATURES`): numeric ones are
    columns of the data files, video ones MP4 files the caller writes at
    :meth:`video_path` before :meth:`add_episode`. ``root`` must be new or empty; with
    ``overwrite`` a dataset already there (a ``meta/info.json``) is replaced. Call
    :meth:`close` to write the metadata."""

    def __init__(
        self,
        root: Path | str,
        *,
        fps: float,
        features: Mapping[str, Feature],
        robot_type: str | None = None,
        overwrite: bool = False,
    ) -> None:
        self.root = Path(root)
        if not (math.isfinite(fps) and fps > 0):
            raise DatasetError(f"fps must be finite and > 0, got {fps}")
        self.fps: float = int(fps) if float(fps).is_integer() else float(fps)
        clash = sorted(set(features) & set(INDEX_FEATURES))
        if clash:
            raise DatasetError(f"features {clash} are the index columns every frame has; choose other names")
        bad = sorted(k for k in features if "/" in k or not k)
        if bad:
            raise DatasetError(f"feature names must be non-empty and hold no '/', got {bad}")
        self.features = dict(features)
        self.robot_type = robot_type
        if self.root.exists() and any(self.root.iterdir()):
            if not (overwrite and (self.root / INFO_PATH).exists()):
                raise DatasetError(
                    f"{self.root} is not empty: write the dataset into a new directory"
                    + ("" if overwrite else " (or overwrite a dataset there)")
                )
            shutil.rmtree(self.root)
        self.root.mkdir(parents=True, exist_ok=True)
        self._numeric = {k: f for k, f in self.features.items() if not f.is_video}
        self._videos = {k: f for k, f in self.features.items() if f.is_video}
        self._schema = pa.schema([pa.field(k, f.arrow_type()) for k, f in {**INDEX_FEATURES, **self._numeric}.items()])
        self._episodes: list[_Episode] = []
        self._tasks: dict[str, int] = {}
        self._frames = 0
        self._file_index = 0
        self._file_bytes = 0
        self._writer: pq.ParquetWriter | None = None
        self._data_files: list[Path] = []
        self._closed = False

    @property
    def next_episode(self) -> int:
        """The index the next :meth:`add_episode` gets."""
        return len(self._episodes)

    def video_path(self, key: str, episode: int | None = None) -> Path:
        """Where the MP4 of video feature ``key`` of ``episode`` (default: the next) goes."""
        if key not in self._videos:
            raise DatasetError(f"{key!r} is no video feature of this dataset (video features: {sorted(self._videos)})")
        chunk, file = _chunk_file(self.next_episode if episode is None else episode)
        path = self.root / VIDEO_PATH.format(video_key=key, chunk_index=chunk, file_index=file)
        path.parent.mkdir(parents=True, exist_ok=True)
        return path

    def _data_writer(self, nbytes: int) -> tuple[pq.ParquetWriter, int]:
        if self._writer is not None and self._file_bytes and self._file_bytes + nbytes > DATA_FILES_SIZE_IN_MB * 2**20:
            self._writer.close()
            self._writer = None
            self._file_index += 1
            self._file_bytes = 0
        if self._writer is None:
            chunk, file = _chunk_file(self._file_index)
            path = self.root / DATA_PATH.format(chunk_index=chunk, file_index=file)
            path.parent.mkdir(parents=True, exist_ok=True)
            self._writer = pq.ParquetWriter(path, self._schema)
            self._data_files.append(path)
        self._file_bytes += nbytes
        return self._writer, self._file_index

    def _checked_length(
        self,
        episode: int,
        frames: Mapping[str, Array],
        timestamp: Array | None,
        extra: Mapping[str, Any] | None,
        videos: Mapping[str, VideoStats],
    ) -> int:
        """The episode's frame count, once its frames, videos and extra columns fit the
        dataset's features; else a :class:`DatasetError` saying what does not."""
        if self._closed:
            raise DatasetError("the dataset is closed")
        missing = sorted(set(self._numeric) - set(frames))
        unknown = sorted(set(frames) - set(self._numeric))
        if missing or unknown:
            raise DatasetError(f"an episode's frames must hold the features: missing {missing}, unknown {unknown}")
        lengths = {k: len(np.asarray(v)) for k, v in frames.items()}
        if timestamp is not None:
            lengths["timestamp"] = len(np.asarray(timestamp))
        if not lengths:
            raise DatasetError("an episode needs at least one feature")
        if len(set(lengths.values())) != 1:
            raise DatasetError(f"an episode's features must have one length, got {lengths}")
        n = next(iter(lengths.values()))
        if n == 0:
            raise DatasetError("an episode needs at least one frame")
        if set(videos) != set(self._videos):
            raise DatasetError(f"an episode needs every video feature {sorted(self._videos)}, got {sorted(videos)}")
        for key, stats in videos.items():
            if stats.frames != n:
                raise DatasetError(f"video {key!r} of episode {episode} has {stats.frames} frames, its episode {n}")
            if not self.video_path(key, episode).exists():
                raise DatasetError(f"video {key!r} of episode {episode} is missing: {self.video_path(key, episode)}")
        own = {"episode_index", "tasks", "length", "dataset_from_index", "dataset_to_index"}
        clash = sorted(k for k in (extra or {}) if k in own or k.startswith(("data/", "videos/", "meta/", "stats/")))
        if clash:
            raise DatasetError(f"extra columns {clash} of episode {episode} are the layout's own")
        return n

    def add_episode(
        self,
        frames: Mapping[str, Array],
        task: str,
        *,
        timestamp: Array | None = None,
        extra: Mapping[str, Any] | None = None,
        videos: Mapping[str, VideoStats] | None = None,
    ) -> int:
        """Appends an episode: ``frames`` holds every numeric feature ((n,) for a scalar,
        (n, k) for a vector), ``timestamp`` its seconds from the start (default
        ``frame_index / fps``), ``extra`` columns of its row in ``meta/episodes``
        (scalars, strings or lists), ``videos`` the stats of each video feature's MP4
        (written at :meth:`video_path`). Returns the episode's index."""
        episode = self.next_episode
        videos = dict(videos or {})
        n = self._checked_length(episode, frames, timestamp, extra, videos)
        task_index = self._tasks.get(task, len(self._tasks))
        frame_index = np.arange(n, dtype=np.int64)
        stamps = frame_index / self.fps if timestamp is None else np.asarray(timestamp, dtype=np.float64)
        index_columns: dict[str, Array] = {
            "timestamp": stamps.astype(np.float32),
            "frame_index": frame_index,
            "episode_index": np.full(n, episode, dtype=np.int64),
            "index": np.arange(self._frames, self._frames + n, dtype=np.int64),
            "task_index": np.full(n, task_index, dtype=np.int64),
        }
        columns = {**index_columns, **{k: np.asarray(frames[k]) for k in self._numeric}}
        arrays = [_feature_array(k, f, columns[k], n) for k, f in {**INDEX_FEATURES, **self._numeric}.items()]
        table = pa.Table.from_arrays(arrays, schema=self._schema)
        writer, file_index = self._data_writer(table.nbytes)
        writer.write_table(table)
        self._tasks.setdefault(task, task_index)
        chunk, file = _chunk_file(file_index)
        row: dict[str, Any] = {
            "episode_index": episode,
            "tasks": [task],
            "length": n,
            "data/chunk_index": chunk,
            "data/file_index": file,
            "dataset_from_index": self._frames,
            "dataset_to_index": self._frames + n,
        }
        for key in videos:
            v_chunk, v_file = _chunk_file(episode)
            row[f"videos/{key}/chunk_index"] = v_chunk
            row[f"videos/{key}/file_index"] = v_file
            row[f"videos/{key}/from_timestamp"] = 0.0
            row[f"videos/{key}/to_timestamp"] = n / self.fps
        row["meta/episodes/chunk_index"] = 0
        row["meta/episodes/file_index"] = 0
        for key in {**INDEX_FEATURES, **self._numeric}:
            for stat, value in feature_stats(columns[key]).items():
                row[f"stats/{key}/{stat}"] = value.tolist()
        for key, stats in videos.items():
            for stat, value in stats.stats.items():
                row[f"stats/{key}/{stat}"] = np.asarray(value).tolist()
        row.update(extra or {})
        self._episodes.append(_Episode(row, videos))
        self._frames += n
        return episode

    def close(self, extra_info: Mapping[str, Any] | None = None) -> Path:
        """Writes ``meta/`` (``extra_info``: more keys of ``info.json``) and returns the root."""
        if self._closed:
            return self.root
        if not self._episodes:
            raise DatasetError(f"{self.root}: a dataset needs at least one episode")
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        self._closed = True
        _write_table([e.row for e in self._episodes], self.root / EPISODES_PATH.format(chunk_index=0, file_index=0))
        tasks = sorted(self._tasks, key=self._tasks.__getitem__)
        table = pa.table({"task_index": pa.array(range(len(tasks)), type=pa.int64()), "task": pa.array(tasks)})
        pq.write_table(table.replace_schema_metadata({b"pandas": _pandas_tasks_metadata()}), self.root / TASKS_PATH)
        # The dataset's statistics, exact over every frame (read back from the data files).
        data = pa.concat_tables([pq.read_table(p) for p in self._data_files])
        stats: dict[str, Any] = {}
        for key, feature in {**INDEX_FEATURES, **self._numeric}.items():
            stats[key] = _stats_json(feature_stats(_numpy(data.column(key), feature)))
        for key in self._videos:
            stats[key] = _stats_json(aggregate_video_stats([e.video_stats[key] for e in self._episodes]))
        (self.root / STATS_PATH).write_text(json.dumps(stats, indent=4) + "\n")
        info: dict[str, Any] = {
            "codebase_version": CODEBASE_VERSION,
            "robot_type": self.robot_type,
            "total_episodes": len(self._episodes),
            "total_frames": self._frames,
            "total_tasks": len(tasks),
            "chunks_size": CHUNKS_SIZE,
            "data_files_size_in_mb": DATA_FILES_SIZE_IN_MB,
            "video_files_size_in_mb": VIDEO_FILES_SIZE_IN_MB,
            "fps": self.fps,
            "splits": {"train": f"0:{len(self._episodes)}"},
            "data_path": DATA_PATH,
            "video_path": VIDEO_PATH if self._videos else None,
            "features": {k: f.as_json() for k, f in {**INDEX_FEATURES, **self.features}.items()},
        }
        for key, value in (extra_info or {}).items():
            if key in info:
                raise DatasetError(f"info.json key {key!r} is one of the layout's own")
            info[key] = value
        (self.root / INFO_PATH).write_text(json.dumps(info, indent=4) + "\n")
        return self.root


# ----- reading -----------------------------------------------------------------------
def _numpy(column: pa.ChunkedArray | pa.Array, feature: Feature) -> Array:
    """A data column as numpy: (n,) for a scalar, (n, k) for a vector."""
    array = column.combine_chunks() if isinstance(column, pa.ChunkedArray) else column
    n = len(array)
    dtype = _NUMPY.get(feature.dtype, np.float64)
    if pa.types.is_list(array.type) or pa.types.is_fixed_size_list(array.type) or pa.types.is_large_list(array.type):
        values: Array = np.asarray(array.flatten().to_numpy(zero_copy_only=False), dtype=dtype)
        if n and values.size % n:
            raise DatasetError("a vector column holds rows of different lengths")
        return values.reshape(n, -1 if n else max(feature.shape[0], 1))
    return np.asarray(array.to_numpy(zero_copy_only=False), dtype=dtype)


@dataclass
class Dataset:
    """A dataset read back (:func:`open_dataset`): ``info`` (``meta/info.json``),
    ``episodes`` (the rows of ``meta/episodes``, in episode order, their stats left out)
    and ``tasks`` (by task index)."""

    root: Path
    info: dict[str, Any]
    episodes: list[dict[str, Any]]
    tasks: list[str]
    _tables: dict[Path, pa.Table] = field(default_factory=dict, repr=False)

    @property
    def fps(self) -> float:
        return float(self.info["fps"])

    @property
    def features(self) -> dict[str, Feature]:
        return {k: Feature.from_json(v) for k, v in self.info["features"].items()}

    def _table(self, path: Path) -> pa.Table:
        if path not in self._tables:
            if not path.exists():
                raise DatasetError(f"{self.root}: data file {path.relative_to(self.root)} is missing")
            self._tables[path] = pq.read_table(path)
        return self._tables[path]

    def episode(self, index: int) -> dict[str, Any]:
        """The row of ``meta/episodes`` of episode ``index``."""
        for row in self.episodes:
            if int(row["episode_index"]) == index:
                return row
        raise DatasetError(f"{self.root} has no episode {index} (episodes 0 to {len(self.episodes) - 1})")

    def frames(self, index: int) -> dict[str, Array]:
        """Every numeric feature of episode ``index`` over its frames, in frame order:
        (n,) for a scalar, (n, k) for a vector."""
        row = self.episode(index)
        path = self.root / str(self.info["data_path"]).format(
            chunk_index=int(row["data/chunk_index"]), file_index=int(row["data/file_index"])
        )
        table = self._table(path)
        episode = np.asarray(table.column("episode_index").to_numpy(zero_copy_only=False))
        rows = np.flatnonzero(episode == index)
        if len(rows) != int(row["length"]):
            raise DatasetError(f"{path.name} holds {len(rows)} frames of episode {index}, its row says {row['length']}")
        part = table.take(pa.array(rows))
        order = np.argsort(np.asarray(part.column("frame_index").to_numpy(zero_copy_only=False)), kind="stable")
        part = part.take(pa.array(order))
        features = self.features
        return {
            name: _numpy(part.column(name), features[name])
            for name in part.column_names
            if name in features and not features[name].is_video
        }

    def video_path(self, key: str, index: int) -> Path:
        """The MP4 of video feature ``key`` holding episode ``index``."""
        row = self.episode(index)
        template = self.info.get("video_path")
        if not template or f"videos/{key}/chunk_index" not in row:
            raise DatasetError(f"{self.root}: episode {index} has no video {key!r}")
        return self.root / str(template).format(
            video_key=key,
            chunk_index=int(row[f"videos/{key}/chunk_index"]),
            file_index=int(row[f"videos/{key}/file_index"]),
        )

    def stats(self) -> dict[str, Any]:
        """``meta/stats.json``."""
        data: dict[str, Any] = json.loads((self.root / STATS_PATH).read_text())
        return data


def _read_tasks(path: Path) -> list[str]:
    table = pq.read_table(path)
    names = table.column_names
    text = next((c for c in ("task", "__index_level_0__") if c in names), None)
    if text is None:
        text = next((c for c in names if pa.types.is_string(table.schema.field(c).type)), None)
    if text is None or "task_index" not in names:
        raise DatasetError(f"{path}: holds no task strings and task_index (columns {names})")
    index = table.column("task_index").to_pylist()
    strings = table.column(text).to_pylist()
    out = [""] * len(index)
    for i, s in zip(index, strings):
        out[int(i)] = str(s)
    return out


def open_dataset(root: Path | str) -> Dataset:
    """Reads the metadata of the dataset in ``root`` (a :class:`Dataset`; its frames are
    read on demand). Raises :class:`DatasetError` naming a missing or unreadable file,
    or a codebase version other than v3.x."""
    root = Path(root)
    info_path = root / INFO_PATH
    if not info_path.exists():
        raise DatasetError(f"{root} is no LeRobot dataset: {INFO_PATH} is missing")
    try:
        info = json.loads(info_path.read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise DatasetError(f"{info_path}: not readable JSON: {e}") from None
    version = str(info.get("codebase_version", ""))
    if not version.startswith("v3."):
        raise DatasetError(f"{root}: codebase_version {version!r}; this reader reads the v3 layout")
    for key in ("fps", "features", "data_path"):
        if key not in info:
            raise DatasetError(f"{info_path}: has no {key!r}")
    files = sorted((root / "meta" / "episodes").glob("*/*.parquet"))
    if not files:
        raise DatasetError(f"{root}: meta/episodes holds no Parquet file")
    rows: list[dict[str, Any]] = []
    for path in files:
        table = pq.read_table(path)
        table = table.select([c for c in table.column_names if not c.startswith("stats/")])
        rows += table.to_pylist()
    rows.sort(key=lambda r: int(r["episode_index"]))
    tasks_path = root / TASKS_PATH
    tasks = _read_tasks(tasks_path) if tasks_path.exists() else []
    return Dataset(root, info, rows, tasks)
