"""The campaign runner and run store, on a toy trial: results independent of the worker
count, a breaking trial recorded rather than losing the campaign, torn rows repaired."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from _campaign_toys import noisy_square
from regrasp.campaign import CampaignMismatch, RunStore, StoredTrial, TrialSpec, failure_counts, run_campaign
from regrasp.core.seeds import trial_seed

SPECS = [TrialSpec(i, {"x": i}, {"x": i}, trial_seed(7, i)) for i in range(8)]


def store(root: Path, config: dict | None = None) -> RunStore:
    return RunStore(root, config=config or {"toy": 1}, key_columns=("x",), metric_columns=("value",))


@pytest.mark.parametrize("workers", [1, 2])
def test_results_do_not_depend_on_workers_and_errors_are_recorded(tmp_path: Path, workers: int) -> None:
    s = store(tmp_path / f"w{workers}")
    assert run_campaign(SPECS, noisy_square, s, workers=workers, progress=False) == 8
    rows = s.stored()
    assert sorted(rows) == list(range(8))
    assert rows[3].failure == "error: RuntimeError: the plant exploded" and not rows[3].success
    reference = store(tmp_path / "ref")
    run_campaign(SPECS, noisy_square, reference, workers=1, progress=False)
    assert (s.root / "trials.csv").read_bytes() == (reference.root / "trials.csv").read_bytes()
    np.testing.assert_array_equal(s.series(5)["v"], reference.series(5)["v"])
    meta = json.loads((s.root / "meta.json").read_text())
    assert {"regrasp_version", "git_revision", "mujoco", "numpy", "config_hash"} <= set(meta)


def test_a_torn_last_row_is_dropped_and_rerun(tmp_path: Path) -> None:
    s = store(tmp_path / "run")
    run_campaign(SPECS[:5], noisy_square, s, workers=1, progress=False)
    path = s.root / "trials.csv"
    path.write_bytes(path.read_bytes() + b"5,123,Tr")  # the process died mid-row
    s = store(tmp_path / "run")
    assert sorted(s.stored()) == [0, 1, 2, 3, 4]
    assert run_campaign(SPECS, noisy_square, s, workers=1, progress=False) == 3
    assert sorted(s.stored()) == list(range(8))
    assert path.read_text().count("\n") == 9  # header + 8 rows, in index order
    assert [int(line.split(",")[0]) for line in path.read_text().splitlines()[1:]] == list(range(8))


def test_another_config_in_the_same_directory_is_refused(tmp_path: Path) -> None:
    store(tmp_path / "run")
    with pytest.raises(CampaignMismatch, match="holds another campaign"):
        store(tmp_path / "run", config={"toy": 2})


def test_duplicate_indices_and_bad_worker_counts_are_errors(tmp_path: Path) -> None:
    s = store(tmp_path / "run")
    with pytest.raises(ValueError, match="indices must be unique"):
        run_campaign([SPECS[0], SPECS[0]], noisy_square, s, progress=False)
    with pytest.raises(ValueError, match="workers must be >= 1, got 0"):
        run_campaign(SPECS, noisy_square, s, workers=0, progress=False)


def test_failure_counts_count_each_class_in_order_of_first_occurrence(tmp_path: Path) -> None:
    s = store(tmp_path / "run")
    run_campaign(SPECS, noisy_square, s, workers=1, progress=False)
    trials = sorted(s.stored().values(), key=lambda t: t.index)
    # Counted by hand from the rows: every failed trial once, under its class.
    expected: dict[str, int] = {}
    for t in trials:
        if t.row["success"] is False:
            expected[str(t.row["failure"])] = expected.get(str(t.row["failure"]), 0) + 1
    counts = failure_counts(trials)
    assert counts == expected and sum(counts.values()) == sum(not t.success for t in trials)
    assert list(counts) == list(dict.fromkeys(str(t.row["failure"]) for t in trials if not t.success))
    assert counts["error: RuntimeError: the plant exploded"] == 1
    stored = StoredTrial(index=0, seed=0, success=False, failure=None, row={})
    assert failure_counts([stored, stored]) == {"unknown": 2}
