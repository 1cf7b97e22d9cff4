"""Table II's absolute agreement with the paper (per row our rate minus the paper's, its
mean absolute value per sweep and over the table), in the summary, the report, the
multi-seed report pooled over seeds, and the results page's side-by-side of the two gain
sets; checked against differences worked out by hand."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from regrasp import reproduce
from regrasp.experiments import registry
from regrasp.experiments.protocol import Table
from regrasp.experiments.scoop.agreement import agreement, gain_sets_table, pooled_sweeps


def _summary(alpha: tuple[int, int], swivel: tuple[int, int]) -> dict[str, Any]:
    """Two rows: alpha 40 (the paper's 30/30) and the swivel at beta 15 (the paper's 29/30)."""
    return {
        "sweeps": {
            "alpha": [
                {"value": 40.0, "successes": alpha[0], "trials": alpha[1], "paper_successes": 30, "paper_trials": 30}
            ],
            "swivel": [
                {
                    "beta": 15.0,
                    "tip": "swivel",
                    "successes": swivel[0],
                    "trials": swivel[1],
                    "paper_successes": 29,
                    "paper_trials": 30,
                }
            ],
        },
        "spearman_with_paper": {},
    }


def test_the_differences_and_their_means() -> None:
    a = agreement(_summary((15, 30), (30, 30))["sweeps"])
    rows = {r["row"]: r for r in a["rows"]}
    assert rows["alpha=40"]["difference_pp"] == pytest.approx(50.0 - 100.0)
    assert rows["beta=15/swivel"]["difference_pp"] == pytest.approx(100.0 - 100.0 * 29 / 30)
    assert a["mean_abs_difference_pp"] == pytest.approx((50.0 + 100.0 / 30) / 2)
    assert a["mean_abs_difference_pp_by_sweep"] == pytest.approx({"alpha": 50.0, "swivel": 100.0 / 30})


def test_pooled_over_seeds_and_in_the_headline_and_report() -> None:
    seeds = [_summary((10, 30), (0, 30)), _summary((20, 30), (29, 30))]
    pooled = pooled_sweeps(seeds)
    assert (pooled["alpha"][0]["successes"], pooled["alpha"][0]["trials"]) == (30, 60)
    scoop = registry.get("scoop")
    values = scoop.headline(None, seeds[0]).values
    assert values["table_ii/mean_abs_difference_pp"] == pytest.approx(((100 - 100 / 3) + 100 * 29 / 30) / 2)
    lines = scoop.seeds_report(None, {100: seeds[0], 101: seeds[1]})
    table = next(x for x in lines if isinstance(x, Table))
    assert table.rows[0] == ["alpha=40", "50%", "100%", "-50"]
    assert any(isinstance(x, str) and "Mean absolute difference" in x for x in lines)


def test_the_gain_sets_side_by_side() -> None:
    named = {
        "mapped gains": agreement(_summary((30, 30), (0, 30))["sweeps"]),
        "paper's gains": agreement(_summary((0, 30), (29, 30))["sweeps"]),
    }
    items = gain_sets_table(named)
    table = items[0]
    assert isinstance(table, Table)
    assert table.rows[0] == ["alpha=40", "100%", "100% (+0)", "0% (-100)", "mapped gains"]
    assert table.rows[1] == ["beta=15/swivel", "97%", "0% (-97)", "97% (+0)", "paper's gains"]
    assert (
        "mapped gains: mean |ours - paper| 48 pp; within 10 pp: alpha=40; off by more than 30 pp: beta=15/swivel."
        in items
    )


def _store(root: Path, seeds: dict[int, dict[str, Any]]) -> None:
    root.mkdir(parents=True)
    for seed, summary in seeds.items():
        (root / f"seed-{seed}").mkdir()
        (root / f"seed-{seed}" / "summary.json").write_text(json.dumps(summary))
    top = {"seeds": sorted(seeds), "runs": {str(s): f"seed-{s}" for s in seeds}}
    (root / "summary.json").write_text(json.dumps(top))


def test_the_results_page_compares_the_two_stored_runs(tmp_path: Path) -> None:
    assert reproduce.scoop_gain_sets(tmp_path) == []  # neither run stored: nothing said
    _store(tmp_path / "scoop", {5000: _summary((30, 30), (0, 30)), 5001: _summary((28, 30), (2, 30))})
    assert reproduce.scoop_gain_sets(tmp_path) == []  # one of the two: nothing said
    _store(tmp_path / "scoop-paper-gains", {5000: _summary((0, 30), (29, 30)), 5001: _summary((0, 30), (27, 30))})
    text = "\n".join(reproduce.scoop_gain_sets(tmp_path))
    assert "#### Scooping, Table II: the two gain sets against the paper" in text
    assert "`regrasp run scoop --seeds 5 --map-trials 0`" in text
    assert "| alpha=40 | 100% | 97% (-3) | 0% (-100) | mapped gains |" in text
