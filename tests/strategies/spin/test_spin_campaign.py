"""``regrasp run spin`` end to end on a small campaign: summary.json's shape, the same
trials.csv bit for bit with 1 and 2 workers, and a campaign cut short that resumes to
the same file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from regrasp.cli import main

SMALL = ["--trials", "2", "--quiet", "--seed", "100"]


def _run(out: Path, workers: int, tmp_path: Path) -> None:
    cfg = tmp_path / "small.toml"
    cfg.write_text("targets_deg = [90, 180]\ntrials = 2\ndemonstrations = 3\n[camera]\nfps = 12.5\nlatency = 0.02\n")
    assert main(["run", "spin", "--out", str(out), "--workers", str(workers), "--config", str(cfg), *SMALL]) == 0


@pytest.mark.slow
def test_the_campaign_is_bit_identical_for_1_and_2_workers_and_resumes(tmp_path: Path) -> None:
    one, two = tmp_path / "one", tmp_path / "two"
    _run(one, 1, tmp_path)
    _run(two, 2, tmp_path)
    assert (one / "trials.csv").read_bytes() == (two / "trials.csv").read_bytes()
    assert (one / "profile.npz").read_bytes() == (two / "profile.npz").read_bytes()
    summary = json.loads((one / "summary.json").read_text())
    for method in ("spin", "gaiting"):
        assert [r["target_deg"] for r in summary[method]] == [90.0, 180.0]
        for row in summary[method]:
            assert {"target_deg", "trials", "successes", "mean_final_deg", "std_deg", "mean_time_s"} <= set(row)
            assert row["trials"] == 2
    learning = summary["learning"]
    assert len(learning["dtw_cost_before"]) == 3 and learning["gmm"]["components"] == 5
    assert all(a <= b for a, b in zip(learning["dtw_cost_after"], learning["dtw_cost_before"]))
    # Cut short: the last two trials' rows gone; the rerun computes them again, the same.
    lines = (two / "trials.csv").read_bytes().splitlines(keepends=True)
    (two / "trials.csv").write_bytes(b"".join(lines[:-2]))
    _run(two, 2, tmp_path)
    assert (one / "trials.csv").read_bytes() == (two / "trials.csv").read_bytes()
