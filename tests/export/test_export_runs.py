"""``regrasp export`` on a stored run of every experiment: the files, read back with
pyarrow alone, hold the run's own numbers (every recorded series, bit for bit; the
trials' rows), the statistics are those of the data, the layout is LeRobot's v3.0, and
the videos decode with one frame a tick. Bad arguments exit 2 naming them."""

from __future__ import annotations

import csv
import json
import math
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq
import pytest
from _export_runs import NAMES, StoredRuns

from regrasp.cli import main
from regrasp.datasets.video import count_frames
from regrasp.export.features import FEATURES
from regrasp.export.render import rendering_unavailable
from regrasp.export.run import open_run, parse_value


def _export(run_dir: Path, out: Path, *extra: str, fmt: str = "lerobot") -> int:
    return main(["export", str(run_dir), "--format", fmt, "--out", str(out), "--quiet", *extra])


def _column(table: pa.Table, name: str) -> np.ndarray:
    column = table.column(name).combine_chunks()
    if pa.types.is_fixed_size_list(column.type) or pa.types.is_list(column.type):
        return np.asarray(column.flatten().to_numpy(zero_copy_only=False)).reshape(len(column), -1)
    return np.asarray(column.to_numpy(zero_copy_only=False))


def _series(run_dir: Path, index: int) -> dict[str, np.ndarray]:
    with np.load(run_dir / "series" / f"{index:05d}.npz") as z:
        return {k: z[k] for k in z.files}


def _csv_rows(run_dir: Path) -> list[dict[str, Any]]:
    with (run_dir / "trials.csv").open(newline="") as f:
        return [{k: parse_value(v) for k, v in row.items()} for row in csv.DictReader(f)]


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)


def _check_series(
    name: str,
    rows: Any,
    episode: dict[str, Any],
    series: dict[str, np.ndarray],
    observation: list[str],
    action: list[str],
    derived: set[str],
) -> None:
    """Every recorded series of one episode is in the dataset once, bit for bit: the
    time, the observation and action blocks, the truth and controller columns, and the
    untimed series in the episode's row."""
    n = len(series["t"])
    seen: set[str] = set()
    np.testing.assert_array_equal(_column(rows, "time"), series["t"])
    seen.add("t")
    for group, names in (("observation.state", observation), ("action", action)):
        if names:
            block = _column(rows, group)
            for i, key in enumerate(names):
                if key not in derived:
                    np.testing.assert_array_equal(block[:, i], series[key])
                    seen.add(key)
    for column in rows.column_names:
        prefix, _, key = column.partition(".")
        if prefix in ("truth", "controller"):
            np.testing.assert_array_equal(_column(rows, column), series[key])
            seen.add(key)
    for key, values in series.items():
        if key not in seen:
            assert episode[f"series/{key}"] == values.tolist(), key
            assert len(values) != n or FEATURES[name].is_untimed(key)


@pytest.mark.parametrize("name", NAMES)
def test_the_lerobot_dataset_holds_the_runs_numbers(name: str, stored_run: StoredRuns, tmp_path: Path) -> None:
    run_dir = stored_run(name)
    out = tmp_path / "dataset"
    assert _export(run_dir, out) == 0
    info = json.loads((out / "meta" / "info.json").read_text())
    assert info["codebase_version"] == "v3.0"
    assert info["data_path"] == "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet"
    features = info["features"]
    data = pq.read_table(out / "data" / "chunk-000" / "file-000.parquet")
    episodes = pq.read_table(out / "meta" / "episodes" / "chunk-000" / "file-000.parquet").to_pylist()
    tasks = pq.read_table(out / "meta" / "tasks.parquet").to_pylist()
    # Every column is a declared feature and every numeric feature a column.
    assert set(data.column_names) == {k for k, f in features.items() if f["dtype"] != "video"}
    for key, feature in features.items():
        if feature["dtype"] != "video":
            assert data.schema.field(key).type.num_fields in (0, 1)
    # The episodes: the trials that recorded series, in index order; the others listed.
    recorded = sorted(int(p.stem) for p in (run_dir / "series").glob("*.npz"))
    trials = _csv_rows(run_dir)
    assert [e["trial/index"] for e in episodes] == recorded
    assert info["regrasp"]["trials_without_series"] == [r["index"] for r in trials if r["index"] not in recorded]
    assert info["total_episodes"] == len(episodes) and info["total_frames"] == data.num_rows
    assert info["fps"] == round(1.0 / float(np.diff(_series(run_dir, recorded[0])["t"])[0]))
    observation = features.get("observation.state", {}).get("names") or []
    action = features.get("action", {}).get("names") or []
    derived = set(FEATURES[name].derived)
    start = 0
    for episode, trial_row in zip(episodes, [r for r in trials if r["index"] in recorded]):
        series = _series(run_dir, episode["trial/index"])
        n = len(series["t"])
        assert episode["length"] == n
        assert (episode["dataset_from_index"], episode["dataset_to_index"]) == (start, start + n)
        rows = data.filter(pc.equal(data["episode_index"], episode["episode_index"]))
        assert _column(rows, "frame_index").tolist() == list(range(n))
        assert _column(rows, "index").tolist() == list(range(start, start + n))
        np.testing.assert_allclose(_column(rows, "timestamp"), np.arange(n) / info["fps"], rtol=1e-6)
        start += n
        assert tasks[_column(rows, "task_index")[0]]["task"] == episode["tasks"][0]
        # Every recorded series is in the dataset once, bit for bit.
        _check_series(name, rows, episode, series, observation, action, derived)
        # The ground truth is never an observation or an action.
        assert not (set(observation) | set(action)) & {c.partition(".")[2] for c in info["regrasp"]["truth"]}
        # The trial's row, and the sparse reward of its verdict.
        for key, value in trial_row.items():
            if key != "failure":
                assert _same(episode[f"trial/{key}"], value), key
        assert episode["trial/failure"] == (trial_row["failure"] or None)
        done = _column(rows, "next.done")
        assert done.tolist() == [False] * (n - 1) + [True]
        assert _column(rows, "next.reward").tolist() == [0.0] * (n - 1) + [1.0 if trial_row["success"] else 0.0]
    # meta/stats.json is the data's.
    stats = json.loads((out / "meta" / "stats.json").read_text())
    for key in ("time", "frame_index", *(c for c in data.column_names if c.startswith("truth."))):
        values = _column(data, key).astype(float)
        assert stats[key]["count"] == [data.num_rows]
        for stat, fn in (("min", np.nanmin), ("max", np.nanmax), ("mean", np.nanmean), ("std", np.nanstd)):
            expected = fn(values)
            got = stats[key][stat][0]
            assert (got is None and not np.isfinite(expected)) or got == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_the_rebuilt_camera_observation_is_what_the_controller_got(
    stored_run: StoredRuns, camera_seen: dict[int, list[tuple[int, Any]]], tmp_path: Path
) -> None:
    run_dir = stored_run("throwcatch")
    out = tmp_path / "dataset"
    assert _export(run_dir, out) == 0
    data = pq.read_table(out / "data" / "chunk-000" / "file-000.parquet")
    episodes = pq.read_table(out / "meta" / "episodes" / "chunk-000" / "file-000.parquet").to_pylist()
    assert len(camera_seen) == len(episodes)
    for episode in episodes:
        given = camera_seen[episode["trial/index"]]
        rows = data.filter(pc.equal(data["episode_index"], episode["episode_index"]))
        state = _column(rows, "observation.state")
        expected = np.array([[np.nan] * 3 if seen is None else seen for _, seen in given])
        np.testing.assert_array_equal(state, expected)
        assert np.isnan(state[0]).all() and np.isfinite(state[-1]).all()


@pytest.mark.parametrize("name", NAMES)
def test_the_parquet_export_holds_the_runs_numbers(name: str, stored_run: StoredRuns, tmp_path: Path) -> None:
    run_dir = stored_run(name)
    out = tmp_path / "parquet"
    assert _export(run_dir, out, fmt="parquet") == 0
    trials = pq.read_table(out / "trials.parquet").to_pylist()
    csv_rows = _csv_rows(run_dir)
    assert len(trials) == len(csv_rows)
    for got, row in zip(trials, csv_rows):
        for key, value in row.items():
            assert _same(got[key], None if value == "" else value), key
    run = json.loads((out / "run.json").read_text())
    assert run["experiment"] == name
    features = FEATURES[name]
    for npz in sorted((run_dir / "series").glob("*.npz")):
        series = _series(run_dir, int(npz.stem))
        table = pq.read_table(out / "series" / f"{npz.stem}.parquet")
        for key in table.column_names:
            np.testing.assert_array_equal(_column(table, key), series[key])
            assert table.schema.field(key).metadata[b"group"].decode() == features.group(key)
        rest = set(series) - set(table.column_names)
        for path in (out / "series").glob(f"{npz.stem}.*.parquet"):
            part = pq.read_table(path)
            for key in part.column_names:
                np.testing.assert_array_equal(_column(part, key), series[key])
                rest.discard(key)
        assert not rest
    assert (out / "config.json").read_bytes() == (run_dir / "config.json").read_bytes()


def test_trials_without_series_are_no_episodes(stored_run: StoredRuns, tmp_path: Path) -> None:
    run_dir = stored_run("spin")
    recorded = sorted(int(p.stem) for p in (run_dir / "series").glob("*.npz"))
    assert recorded == [0]  # the spin keeps the series of a target's first trial only
    assert _export(run_dir, tmp_path / "ds") == 0
    info = json.loads((tmp_path / "ds" / "meta" / "info.json").read_text())
    assert info["total_episodes"] == 1 and info["regrasp"]["trials_without_series"] == [1]
    # What the controller read: its encoders and the newest camera angle.
    assert info["features"]["observation.state"]["names"] == ["enc0", "enc1", "enc2", "enc3", "camera_angle"]


_SHORTEST = {"inhand": None, "scoop": None, "fourfinger": 0, "throwcatch": None, "spin": 0}
# The replays of the arm's meshes and the spin's and four-finger's long trials take seconds.
_VIDEO_SLOW = {"throwcatch", "spin", "fourfinger"}


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.slow) if n in _VIDEO_SLOW else n for n in NAMES])
def test_every_experiment_renders_a_video_a_frame_a_tick(name: str, stored_run: StoredRuns, tmp_path: Path) -> None:
    reason = rendering_unavailable()
    if reason is not None:
        pytest.skip(f"MuJoCo cannot render here: {reason}")
    run_dir = stored_run(name)
    lengths = {int(p.stem): len(_series(run_dir, int(p.stem))["t"]) for p in (run_dir / "series").glob("*.npz")}
    trial = min(lengths, key=lengths.__getitem__) if _SHORTEST[name] is None else _SHORTEST[name]
    out = tmp_path / "dataset"
    assert _export(run_dir, out, "--video", "--video-size", "96x64", "--trials", str(trial)) == 0
    info = json.loads((out / "meta" / "info.json").read_text())
    video = info["features"]["truth.images.scene"]
    assert video["dtype"] == "video" and video["shape"] == [64, 96, 3]
    assert video["info"]["video.fps"] == info["fps"]
    episode = pq.read_table(out / "meta" / "episodes" / "chunk-000" / "file-000.parquet").to_pylist()[0]
    path = out / info["video_path"].format(
        video_key="truth.images.scene",
        chunk_index=episode["videos/truth.images.scene/chunk_index"],
        file_index=episode["videos/truth.images.scene/file_index"],
    )
    assert count_frames(path) == episode["length"] == lengths[trial]
    assert episode["videos/truth.images.scene/to_timestamp"] == pytest.approx(lengths[trial] / info["fps"])
    stats = json.loads((out / "meta" / "stats.json").read_text())["truth.images.scene"]
    assert np.asarray(stats["mean"]).shape == (3, 1, 1) and 0.0 < stats["mean"][0][0][0] < 1.0


def test_a_rerun_that_does_not_reproduce_the_run_makes_no_video(
    stored_run: StoredRuns, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    if rendering_unavailable() is not None:
        pytest.skip("MuJoCo cannot render here")
    run_dir = tmp_path / "run"
    shutil.copytree(stored_run("inhand"), run_dir)
    series = _series(run_dir, 0)
    series["x"] = series["x"] + 1e-9  # as if the trial had changed since the run
    np.savez(run_dir / "series" / "00000.npz", **series)
    assert _export(run_dir, tmp_path / "ds", "--video", "--trials", "0") == 2
    assert "does not reproduce its stored series" in capsys.readouterr().err
    assert not (tmp_path / "ds").exists()  # no half-written dataset is left


def test_bad_arguments_exit_2_naming_them(
    stored_run: StoredRuns, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _export(tmp_path / "nowhere", tmp_path / "a") == 2
    assert "RUN_DIR" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert _export(tmp_path / "empty", tmp_path / "a") == 2
    assert "trials.csv" in capsys.readouterr().err
    run_dir = stored_run("spin")
    with pytest.raises(SystemExit) as exit_:
        _export(run_dir, tmp_path / "a", fmt="hdf5")
    assert exit_.value.code == 2
    assert "--format" in capsys.readouterr().err
    assert _export(run_dir, tmp_path / "a", "--video-size", "big") == 2
    assert "--video-size" in capsys.readouterr().err
    assert _export(run_dir, tmp_path / "a", "--trials", "1") == 2
    assert "--trials: trial 1 recorded no series" in capsys.readouterr().err
    assert _export(run_dir, tmp_path / "a", "--trials", "99") == 2
    assert "--trials" in capsys.readouterr().err
    assert _export(run_dir, tmp_path / "b") == 0
    capsys.readouterr()
    assert _export(run_dir, tmp_path / "b") == 2
    assert "--out" in capsys.readouterr().err
    assert _export(run_dir, tmp_path / "b", "--overwrite") == 0
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "mine.txt").write_text("not a dataset")
    assert _export(run_dir, tmp_path / "c", "--overwrite") == 2
    assert (tmp_path / "c" / "mine.txt").exists()


def test_a_run_of_another_version_exports_and_is_left_as_it_was(stored_run: StoredRuns, tmp_path: Path) -> None:
    run_dir = tmp_path / "run"
    shutil.copytree(stored_run("scoop"), run_dir)
    meta = json.loads((run_dir / "meta.json").read_text())
    (run_dir / "meta.json").write_text(json.dumps({**meta, "regrasp_version": "0.0.1"}))
    before = {p: p.read_bytes() for p in run_dir.rglob("*") if p.is_file()}
    assert _export(run_dir, tmp_path / "ds") == 0
    assert {p: p.read_bytes() for p in run_dir.rglob("*") if p.is_file()} == before
    assert open_run(run_dir).meta["regrasp_version"] == "0.0.1"
