"""The LeRobot v3.0 layout of :mod:`regrasp.datasets.lerobot`, on small made-up episodes:
the files and keys LeRobot reads, the index columns, the statistics, the tasks table as
pandas reads it (its pandas metadata), a dataset written by LeRobot's own tools (vectors
as variable-length lists) read back, and the errors that name what is wrong."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from regrasp.datasets.lerobot import (
    DatasetError,
    DatasetWriter,
    Feature,
    feature_stats,
    open_dataset,
    video_feature,
)
from regrasp.datasets.video import VideoWriter, count_frames

FEATURES = {
    "observation.state": Feature("float64", (3,), ("a", "b", "c")),
    "action": Feature("float32", (2,), ("u", "v")),
    "truth.x": Feature("float64", (1,)),
    "next.done": Feature("bool", (1,)),
}


def _frames(n: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
    state = rng.standard_normal((n, 3))
    state[0, 1] = np.nan  # a reading not there yet
    return {
        "observation.state": state,
        "action": rng.standard_normal((n, 2)),
        "truth.x": rng.standard_normal(n),
        "next.done": np.arange(n) == n - 1,
    }


def _write(root: Path, lengths: list[int], tasks: list[str]) -> list[dict[str, np.ndarray]]:
    rng = np.random.default_rng(3)
    writer = DatasetWriter(root, fps=500, features=FEATURES, robot_type="toy")
    episodes = []
    for n, task in zip(lengths, tasks):
        frames = _frames(n, rng)
        writer.add_episode(frames, task, extra={"trial/seed": 2**64 - 1, "trial/name": task})
        episodes.append(frames)
    writer.close({"regrasp": {"experiment": "toy"}})
    return episodes


def test_the_layout_is_lerobots_v3(tmp_path: Path) -> None:
    episodes = _write(tmp_path, [5, 7, 4], ["lift", "turn", "lift"])
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*") if p.is_file()) == [
        "data/chunk-000/file-000.parquet",
        "meta/episodes/chunk-000/file-000.parquet",
        "meta/info.json",
        "meta/stats.json",
        "meta/tasks.parquet",
    ]
    info = json.loads((tmp_path / "meta/info.json").read_text())
    assert info["codebase_version"] == "v3.0" and info["robot_type"] == "toy" and info["fps"] == 500
    assert (info["total_episodes"], info["total_frames"], info["total_tasks"]) == (3, 16, 2)
    assert info["splits"] == {"train": "0:3"}
    assert info["features"]["timestamp"] == {"dtype": "float32", "shape": [1], "names": None}
    assert info["features"]["observation.state"]["names"] == ["a", "b", "c"]
    assert info["regrasp"] == {"experiment": "toy"}
    data = pq.read_table(tmp_path / "data/chunk-000/file-000.parquet")
    assert data.schema.field("observation.state").type == pa.list_(pa.float64(), 3)
    assert data.column("index").to_pylist() == list(range(16))
    assert data.column("episode_index").to_pylist() == [0] * 5 + [1] * 7 + [2] * 4
    assert data.column("task_index").to_pylist() == [0] * 5 + [1] * 7 + [0] * 4
    np.testing.assert_allclose(data.column("timestamp").to_numpy()[5:12], np.arange(7) / 500, rtol=1e-6)
    rows = pq.read_table(tmp_path / "meta/episodes/chunk-000/file-000.parquet").to_pylist()
    assert [(r["dataset_from_index"], r["dataset_to_index"], r["length"]) for r in rows] == [
        (0, 5, 5),
        (5, 12, 7),
        (12, 16, 4),
    ]
    assert rows[1]["tasks"] == ["turn"] and rows[1]["trial/seed"] == 2**64 - 1
    assert rows[2]["stats/truth.x/max"] == [float(np.max(episodes[2]["truth.x"]))]
    tasks = pq.read_table(tmp_path / "meta/tasks.parquet")
    assert tasks.to_pylist() == [{"task_index": 0, "task": "lift"}, {"task_index": 1, "task": "turn"}]
    pandas = json.loads(tasks.schema.metadata[b"pandas"])
    assert pandas["index_columns"] == ["task"]  # pandas reads the tasks as the index, as LeRobot does


def test_the_stats_are_the_datas(tmp_path: Path) -> None:
    episodes = _write(tmp_path, [50, 30], ["a", "b"])
    stats = json.loads((tmp_path / "meta/stats.json").read_text())
    state = np.concatenate([e["observation.state"] for e in episodes])
    np.testing.assert_allclose(stats["observation.state"]["mean"], np.nanmean(state, axis=0), rtol=1e-12)
    np.testing.assert_allclose(stats["observation.state"]["std"], np.nanstd(state, axis=0), rtol=1e-12)
    np.testing.assert_allclose(stats["observation.state"]["q50"], np.nanmedian(state, axis=0), rtol=1e-12)
    assert stats["observation.state"]["count"] == [80]
    action = np.concatenate([e["action"] for e in episodes]).astype(np.float32).astype(np.float64)
    np.testing.assert_allclose(stats["action"]["min"], action.min(axis=0))
    assert stats["frame_index"]["max"] == [49.0]
    assert set(stats["truth.x"]) == {"min", "max", "mean", "std", "count", "q01", "q10", "q50", "q90", "q99"}
    all_nan = feature_stats(np.full((4, 2), np.nan))
    assert np.isnan(all_nan["mean"]).all() and all_nan["count"].tolist() == [4]


def test_it_reads_back_what_it_wrote(tmp_path: Path) -> None:
    episodes = _write(tmp_path, [5, 7], ["a", "b"])
    dataset = open_dataset(tmp_path)
    assert dataset.tasks == ["a", "b"] and dataset.fps == 500.0
    frames = dataset.frames(1)
    np.testing.assert_array_equal(frames["observation.state"], episodes[1]["observation.state"])
    np.testing.assert_array_equal(frames["truth.x"], episodes[1]["truth.x"])
    assert frames["action"].dtype == np.float32 and frames["next.done"].dtype == np.bool_
    assert dataset.features["action"].names == ("u", "v")


def test_it_reads_a_dataset_with_variable_length_lists(tmp_path: Path) -> None:
    """As LeRobot's writer may store vectors: ``list<float>`` columns, names nested in a mapping."""
    n = 4
    state = np.arange(n * 2, dtype=np.float32).reshape(n, 2)
    table = pa.table(
        {
            "timestamp": pa.array(np.arange(n) / 30, type=pa.float32()),
            "frame_index": pa.array(range(n), type=pa.int64()),
            "episode_index": pa.array([0] * n, type=pa.int64()),
            "index": pa.array(range(n), type=pa.int64()),
            "task_index": pa.array([0] * n, type=pa.int64()),
            "observation.state": pa.array(state.tolist(), type=pa.list_(pa.float32())),
        }
    )
    (tmp_path / "data/chunk-000").mkdir(parents=True)
    pq.write_table(table, tmp_path / "data/chunk-000/file-000.parquet")
    (tmp_path / "meta/episodes/chunk-000").mkdir(parents=True)
    pq.write_table(
        pa.table(
            {
                "episode_index": [0],
                "tasks": [["grab"]],
                "length": [n],
                "data/chunk_index": [0],
                "data/file_index": [0],
                "dataset_from_index": [0],
                "dataset_to_index": [n],
            }
        ),
        tmp_path / "meta/episodes/chunk-000/file-000.parquet",
    )
    pq.write_table(pa.table({"task_index": [0], "__index_level_0__": ["grab"]}), tmp_path / "meta/tasks.parquet")
    info = {
        "codebase_version": "v3.0",
        "fps": 30,
        "data_path": "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
        "features": {
            "observation.state": {"dtype": "float32", "shape": [2], "names": {"motors": ["p", "q"]}},
            "timestamp": {"dtype": "float32", "shape": [1], "names": None},
        },
    }
    (tmp_path / "meta/info.json").write_text(json.dumps(info))
    dataset = open_dataset(tmp_path)
    assert dataset.tasks == ["grab"] and dataset.features["observation.state"].names == ("p", "q")
    np.testing.assert_array_equal(dataset.frames(0)["observation.state"], state)


def test_videos_are_files_of_their_episodes(tmp_path: Path) -> None:
    features = {**FEATURES, "cam": video_feature(32, 48, 500)}
    writer = DatasetWriter(tmp_path, fps=500, features=features)
    rng = np.random.default_rng(0)
    for n in (6, 9):
        video = VideoWriter(writer.video_path("cam"), 500, expected=n)
        for k in range(n):
            video.append(np.full((32, 48, 3), 20 * k, dtype=np.uint8))
        writer.add_episode(_frames(n, rng), "a", videos={"cam": video.close()})
    writer.close()
    dataset = open_dataset(tmp_path)
    assert dataset.video_path("cam", 1) == tmp_path / "videos/cam/chunk-000/file-001.mp4"
    assert count_frames(dataset.video_path("cam", 1)) == 9
    assert dataset.episode(1)["videos/cam/to_timestamp"] == pytest.approx(9 / 500)
    stats = json.loads((tmp_path / "meta/stats.json").read_text())["cam"]
    assert np.asarray(stats["max"]).shape == (3, 1, 1) and stats["count"] == [15]


def test_errors_name_what_is_wrong(tmp_path: Path) -> None:
    with pytest.raises(DatasetError, match="index columns"):
        DatasetWriter(tmp_path / "a", fps=10, features={"timestamp": Feature("float32", (1,))})
    with pytest.raises(DatasetError, match="3 names"):
        Feature("float64", (3,), ("a",))
    writer = DatasetWriter(tmp_path / "b", fps=10, features=FEATURES)
    frames = _frames(5, np.random.default_rng(1))
    with pytest.raises(DatasetError, match=r"missing \['truth.x'\]"):
        writer.add_episode({k: v for k, v in frames.items() if k != "truth.x"}, "t")
    with pytest.raises(DatasetError, match="one length"):
        writer.add_episode({**frames, "truth.x": np.zeros(4)}, "t")
    with pytest.raises(DatasetError, match="at least one episode"):
        writer.close()
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "notes.txt").write_text("mine")
    with pytest.raises(DatasetError, match="not empty"):
        DatasetWriter(tmp_path / "c", fps=10, features=FEATURES, overwrite=True)
    with pytest.raises(DatasetError, match="meta/info.json is missing"):
        open_dataset(tmp_path / "c")
    video = {**FEATURES, "cam": video_feature(8, 8, 10)}
    writer = DatasetWriter(tmp_path / "d", fps=10, features=video)
    with pytest.raises(DatasetError, match="every video feature"):
        writer.add_episode(frames, "t")
