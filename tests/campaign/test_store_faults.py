"""The run store under faults: kill -9 at 50 random points while trials are written
(also in the middle of a row and of a series file), a full disk, a read-only run
directory, a run directory of another version. Oracle: an uninterrupted run of the same
campaign, byte for byte; or a clear error with every row written before it intact.
"""

from __future__ import annotations

import errno
import json
import os
import random
import signal
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from _campaign_toys import noisy_square
from regrasp.campaign import CampaignMismatch, RunStore, TrialSpec, run_campaign
from regrasp.core.seeds import trial_seed

HERE = Path(__file__).resolve().parent  # this test's folder (the child imports it)
TESTS = HERE.parent  # the tests folder: its helper modules
SPECS = [TrialSpec(i, {"x": i}, {"x": i}, trial_seed(7, i)) for i in range(10)]
KILL_POINTS = 50

# The child runs the campaign and SIGKILLs itself at trial `k` (in finishing order), at
# `phase`: before the trial's series, with a torn series temp file, between the series
# and the row, with its row torn after `cut` bytes (what a kill mid-write leaves), or
# just after the row was fsynced.
CHILD = textwrap.dedent(
    """
    import os, signal, sys
    sys.path[:0] = [{here!r}, {tests!r}]
    from test_store_faults import SPECS, store
    from _campaign_toys import noisy_square
    from regrasp.campaign import RunStore, run_campaign

    root, k, phase, cut = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
    original = RunStore.append
    count = [0]

    def append(self, index, seed, result):
        if count[0] == k:
            if phase == "before":
                os.kill(os.getpid(), signal.SIGKILL)
            if phase == "torn-series":
                self.series_path(index).with_suffix(".tmp.npz").write_bytes(b"PK\\x03\\x04 torn")
                os.kill(os.getpid(), signal.SIGKILL)
            if phase == "after-series":
                original(self, index, seed, result)  # then the row is taken back
                data = self._csv_path.read_bytes()
                last = data.rstrip(b"\\n").rfind(b"\\n") + 1
                self._csv_path.write_bytes(data[:last])
                os.kill(os.getpid(), signal.SIGKILL)
            original(self, index, seed, result)
            if phase == "mid-row":
                data = self._csv_path.read_bytes()
                last = data.rstrip(b"\\n").rfind(b"\\n") + 1
                row = len(data) - last
                self._csv_path.write_bytes(data[: last + 1 + cut % (row - 1)])
            os.kill(os.getpid(), signal.SIGKILL)
        count[0] += 1
        original(self, index, seed, result)

    RunStore.append = append
    run_campaign(SPECS, noisy_square, store(root), workers=1, progress=False)
    """
).format(here=str(HERE), tests=str(TESTS))


def store(root: Path | str) -> RunStore:
    return RunStore(root, config={"toy": "faults"}, key_columns=("x",), metric_columns=("value",))


def reference(tmp_path: Path) -> RunStore:
    s = store(tmp_path / "reference")
    run_campaign(SPECS, noisy_square, s, workers=1, progress=False)
    return s


def assert_same_run(s: RunStore, ref: RunStore) -> None:
    assert sorted(s.stored()) == [spec.index for spec in SPECS]
    assert (s.root / "trials.csv").read_bytes() == (ref.root / "trials.csv").read_bytes()
    for spec in SPECS:
        assert s.series_path(spec.index).exists() == ref.series_path(spec.index).exists()
        if not ref.series_path(spec.index).exists():
            continue  # the trial that raises has no series
        a, b = s.series(spec.index), ref.series(spec.index)
        assert a.keys() == b.keys()
        for name in a:
            np.testing.assert_array_equal(a[name], b[name])


@pytest.mark.slow
def test_50_random_kill_9_points_each_resume_to_the_uninterrupted_run(tmp_path: Path) -> None:
    ref = reference(tmp_path)
    rng = random.Random(14)
    phases = ["before", "torn-series", "after-series", "mid-row", "after-row"]
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(TESTS.parent / "python"), os.environ.get("PYTHONPATH", "")]),
    }
    seen = set()
    for n in range(KILL_POINTS):
        k, phase, cut = rng.randrange(len(SPECS)), phases[n % len(phases)], rng.randrange(1, 10**6)
        seen.add(phase)
        root = tmp_path / f"kill{n:02d}"
        child = subprocess.run([sys.executable, str(script), str(root), str(k), phase, str(cut)], env=env, check=False)
        assert child.returncode == -signal.SIGKILL, f"kill point {n} ({k}, {phase}) did not die by SIGKILL"
        resumed = store(root)
        already = set(resumed.stored())
        assert len(already) == k + (phase == "after-row"), (n, k, phase, sorted(already))
        ran = run_campaign(SPECS, noisy_square, resumed, workers=1 + n % 2, progress=False)
        assert ran == len(SPECS) - len(already), "each trial ran exactly once over both runs"
        assert_same_run(store(root), ref)
    assert seen == set(phases)


def _fail_appends_after(monkeypatch: pytest.MonkeyPatch, rows: int, error: OSError) -> None:
    """The `rows`-th append of a row and after raise `error` (mid-row: half the row is
    written first, as a disk that fills during the write leaves it)."""
    original = RunStore.append
    count = [0]

    def append(self: RunStore, index: int, seed: int, result: Any) -> None:
        if count[0] >= rows:
            if error.errno == errno.ENOSPC:
                with self._csv_path.open("a") as f:
                    f.write(f"{index},{seed},Tr")
            raise error
        count[0] += 1
        original(self, index, seed, result)

    monkeypatch.setattr(RunStore, "append", append)


@pytest.mark.parametrize(
    "error",
    [OSError(errno.ENOSPC, "No space left on device"), OSError(errno.EROFS, "Read-only file system")],
    ids=["ENOSPC", "read-only"],
)
def test_a_full_disk_or_read_only_dir_stops_with_the_error_and_keeps_earlier_rows(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, error: OSError
) -> None:
    ref = reference(tmp_path)
    root = tmp_path / "run"
    with monkeypatch.context() as m:
        _fail_appends_after(m, 4, error)
        with pytest.raises(OSError) as info:
            run_campaign(SPECS, noisy_square, store(root), workers=1, progress=False)
    assert info.value.errno == error.errno and error.strerror in str(info.value)
    kept = store(root).stored()
    assert sorted(kept) == [0, 1, 2, 3], "the rows written before the fault are intact"
    expected = {i: s.row for i, s in ref.stored().items() if i < 4}
    assert {i: s.row for i, s in kept.items()} == expected
    assert run_campaign(SPECS, noisy_square, store(root), workers=2, progress=False) == len(SPECS) - 4
    assert_same_run(store(root), ref)


def test_a_run_directory_of_another_version_is_refused(tmp_path: Path) -> None:
    s = store(tmp_path / "run")
    run_campaign(SPECS[:3], noisy_square, s, workers=1, progress=False)
    meta = json.loads((s.root / "meta.json").read_text())
    meta["regrasp_version"] = "0.0.0-elsewhere"
    (s.root / "meta.json").write_text(json.dumps(meta))
    before = (s.root / "trials.csv").read_bytes()
    with pytest.raises(CampaignMismatch, match=r"written by regrasp 0\.0\.0-elsewhere"):
        store(tmp_path / "run")
    assert (s.root / "trials.csv").read_bytes() == before, "nothing written is lost"


def test_a_run_directory_of_another_config_is_refused_and_kept(tmp_path: Path) -> None:
    s = store(tmp_path / "run")
    run_campaign(SPECS[:3], noisy_square, s, workers=1, progress=False)
    before = (s.root / "trials.csv").read_bytes()
    with pytest.raises(CampaignMismatch, match="holds another campaign"):
        RunStore(s.root, config={"toy": "other"}, key_columns=("x",), metric_columns=("value",))
    assert (s.root / "trials.csv").read_bytes() == before
