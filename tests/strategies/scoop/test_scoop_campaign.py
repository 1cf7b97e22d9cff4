"""`regrasp run scoop`: the campaign of the scooping paper's Tables I and II and the (alpha, d) map,
in a quick mode (one trial per setting) that still checks the summary's shape and the
paper's clearest contrasts."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from _cli import run_cli
from regrasp.experiments import registry
from regrasp.experiments.scoop import campaign


@pytest.fixture(scope="module")
def quick(tmp_path_factory: pytest.TempPathFactory) -> dict:
    out = tmp_path_factory.mktemp("scoop") / "run"
    assert run_cli("scoop", out, "--trials", "1", "--map-trials", "1", workers=2) == 0
    assert (out / "table2_sweeps.png").is_file() and (out / "map_alpha_d.png").is_file()
    return json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def quick_ideal_loop(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """Table I alone matters here: one trial per setting, with the ideal loop (encoders read
    at once, commands acting at the instant of their measurement), where a single trial
    scatters less at alpha = 70 deg (the gains are the realistic loop's, found on seed 0;
    under the ideal loop they strike a little slower, v_x still rising with the gain)."""
    root = tmp_path_factory.mktemp("scoop_ideal")
    config = root / "ideal.toml"
    config.write_text("[trial]\nencoder_latency_samples = 0\ncommand_delay_samples = 0\n")
    out = root / "run"
    assert run_cli("scoop", out, "--trials", "1", "--map-trials", "0", config=config, workers=2) == 0
    return json.loads((out / "summary.json").read_text())


def test_summary_has_the_issues_shape(quick: dict) -> None:
    sweeps = quick["sweeps"]
    assert [e["value"] for e in sweeps["alpha"]] == [40.0, 50.0, 55.0, 60.0, 70.0]
    assert [e["value"] for e in sweeps["d"]] == [0.005, 0.010, 0.015, 0.020, 0.028]
    assert [e["value"] for e in sweeps["v"]] == [1.14, 1.40, 1.60, 1.82, 2.03]
    assert [(e["beta"], e["tip"]) for e in sweeps["swivel"]] == [
        (15.0, "swivel"),
        (15.0, "fixed"),
        (25.0, "swivel"),
        (25.0, "fixed"),
    ]
    for entries in sweeps.values():
        for e in entries:
            assert e["trials"] == 1 and 0 <= e["successes"] <= 1
    single = quick["single_digit"]
    assert [e["alpha"] for e in single["alpha"]] == [40.0, 55.0, 70.0]
    for e in single["v"] + single["alpha"]:
        assert {"vx", "vx_after", "omega_y_deg_s"} <= set(e)
    m = quick["map"]
    assert len(m["success_rate"]) == len(campaign.MAP_ALPHA_DEG)
    assert all(len(row) == len(campaign.MAP_D) for row in m["success_rate"])
    for a, d in m["unreachable"]:
        assert m["success_rate"][campaign.MAP_ALPHA_DEG.index(a)][campaign.MAP_D.index(d)] is None


def test_single_digit_extremes_follow_section_iii_a(quick_ideal_loop: dict) -> None:
    """The card slides forward (v'_x > 0) and pitches back (omega_y < 0) more after the
    fastest strike than after the slowest, and more at alpha = 40 deg than at 70 deg
    (Table I). One trial per setting is noisy (omega_y scatters by ~100 deg/s), so only
    the extremes are compared here; the full campaign's means give the table (with the
    realistic loop too: about 0 m/s at 70 deg over 30 trials, where one trial scatters to
    -0.035)."""
    v, alpha = quick_ideal_loop["single_digit"]["v"], quick_ideal_loop["single_digit"]["alpha"]
    assert [e["vx"] for e in v] == sorted(e["vx"] for e in v)
    assert v[-1]["vx_after"] > v[0]["vx_after"] > 0
    assert v[-1]["omega_y_deg_s"] < v[0]["omega_y_deg_s"] < 0
    assert alpha[0]["vx_after"] > alpha[-1]["vx_after"] > -0.01  # the paper: 0.190 and 0.013 m/s


def test_the_clearest_contrasts_of_table_ii(quick: dict) -> None:
    s = quick["sweeps"]
    assert s["alpha"][0]["successes"] == 1 and s["alpha"][-1]["successes"] == 0
    assert s["d"][0]["successes"] == 1 and s["d"][-1]["successes"] == 0
    # Fixed tips on a tilted table push the card (the swivel tips' advantage needs more
    # than one trial: at the mapped gain of the paper's 60 they scoop about half the time).
    assert [e["successes"] for e in s["swivel"][1::2]] == [0, 0]
    assert all(e["failures"] == {"pushed": 1} for e in s["swivel"][1::2])


def test_bad_counts_are_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="trials = 0: Input should be greater than or equal to 1"):
        plugin = registry.get("scoop")
        config, _ = plugin.load_config(None, {"trials": 0})
        plugin.execute(config, tmp_path)
    assert not (tmp_path / "trials.csv").exists()
