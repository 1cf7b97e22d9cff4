"""``regrasp run fourfinger``: bad inputs refused before a trial runs, the lift of the
paper's section 5.3 judged from ground truth, and (slow) the headline regrasp, smooth
against instantaneous, and a whole quick campaign."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from _cli import run_cli
from regrasp.campaign import StoredTrial
from regrasp.core.config_errors import ConfigError
from regrasp.experiments import registry
from regrasp.experiments.fourfinger import campaign
from regrasp.experiments.fourfinger.config import FourFingerConfig
from regrasp.experiments.fourfinger.trial import FourFingerTrial, run_trial
from regrasp.experiments.protocol import CampaignOptions, Table


def _load(overrides: dict[str, object]) -> FourFingerConfig:
    config, _ = registry.get("fourfinger").load_config(None, overrides)
    assert isinstance(config, FourFingerConfig)
    return config


def test_a_shift_that_does_not_end_after_it_starts_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"regrasp\.tf must be > regrasp\.t0: got tf = 6.0 s, t0 = 6.0 s"):
        _load({"regrasp.tf": 6.0})


def test_a_negative_grasp_force_is_refused() -> None:
    with pytest.raises(ConfigError, match="grasp_force"):
        _load({"regrasp.grasp_force": -1.0})


def test_a_grasp_no_force_holds_is_refused_at_config_time_naming_finger_angle_and_friction(tmp_path: Path) -> None:
    # A slippery pipe: atan(0.3) = 0.29 rad, below the index finger's angle in {1,2,3}
    # however hard the hand grasps (0.305 rad: the grasping forces alone).
    with pytest.raises(ConfigError, match=r"grasp \{1,2,3\}: finger 2's force stays at 0\.305\d rad.*friction = 0\.3"):
        _load({"object.friction": 0.3})
    # From the CLI: exit code 2, no trial run.
    config = tmp_path / "slippery.toml"
    config.write_text("[object]\nfriction = 0.3\n")
    out = tmp_path / "run"
    assert run_cli("fourfinger", out, config=config) == 2
    assert not (out / "trials.csv").exists()


def test_a_fixed_grasp_force_the_pipe_slips_in_is_refused_at_config_time() -> None:
    pipe = {"object.mass": 0.30, "object.diameter": 0.060, "object.length": 0.120, "object.friction": 0.5}
    with pytest.raises(ConfigError, match=r"grasp_force = 1\.5 N leaves the grasp .* finger \d's force is at"):
        _load({**pipe, "regrasp.grasp_force": 1.5})
    assert _load(pipe).grasp_force > 1.5  # unset: the law's, which holds it


def test_the_two_modes_of_a_repetition_share_their_seed_and_their_window() -> None:
    config = _load({"repetitions": 3, "seed": 150})
    specs = campaign.specs(config)
    by_pair: dict[tuple[object, ...], set[int]] = {}
    for s in specs[3:]:
        by_pair.setdefault((s.key["from"], s.key["to"], s.seed), set()).add(0 if s.key["mode"] == "smooth" else 1)
    assert len(by_pair) == 4 * 3 and all(v == {0, 1} for v in by_pair.values())
    assert specs[1].seed == specs[2].seed != specs[0].seed  # the headline pair
    inst, smooth = (FourFingerTrial.of(config, m) for m in ("instantaneous", "smooth"))
    assert (inst.transition_start, smooth.transition_start) == (7.0, 6.0)
    assert inst.duration == smooth.duration == 7.0 + config.vibration_window + 0.2
    with pytest.raises(ConfigError, match="vibration_window = 1.0 s must cover the whole shift"):
        _load({"vibration_window": 1.0})


def test_the_lift_holds_the_pipe_inside_its_friction_cones_within_a_millimetre() -> None:
    result = run_trial(FourFingerTrial.of(FourFingerConfig(), "hold"), 0)
    assert result.success
    m = result.metrics
    assert float(m["lift_error_mm"]) < 1.0
    assert float(m["max_friction_angle_rad"]) < math.atan(0.686)
    # Fig. 8: finger 1's joints follow the lift (the thumb's opposition joint stays).
    q = result.series
    assert abs(q["q0"][-1] - q["q0"][0]) < 0.01
    assert abs(q["q2"][-1] - q["q2"][0]) > 0.05


@pytest.mark.parametrize(
    "transition", campaign.TRANSITIONS, ids=lambda t: f"{campaign.name(t[0])}-{campaign.name(t[1])}"
)
def test_each_of_the_four_transitions_is_accepted_and_the_smooth_shift_holds_the_pipe_still(
    transition: tuple[tuple[int, int, int], tuple[int, int, int]],
) -> None:
    """A short shift (1-2 s) of each transition: the controller accepts both grasps at
    the start, the pipe is held, moves less than 1 mm and 1 deg, and every contact force
    stays inside its friction cone, the joining finger's included."""
    config = _load({"regrasp.t0": 1.0, "regrasp.tf": 2.0, "vibration_window": 1.0})
    result = run_trial(FourFingerTrial.of(config, "smooth", *transition), 0)
    assert result.success
    m = result.metrics
    assert float(m["object_displacement_mm"]) < 1.0
    assert float(m["object_rotation_deg"]) < 1.0
    assert float(m["max_friction_angle_rad"]) < math.atan(0.686)


@pytest.mark.slow
def test_the_smooth_shift_vibrates_less_and_moves_the_pipe_less_than_the_switch() -> None:
    config = FourFingerConfig()
    inst = run_trial(FourFingerTrial.of(config, "instantaneous"), 0)
    smooth = run_trial(FourFingerTrial.of(config, "smooth"), 0)
    assert inst.success and smooth.success
    ratio = float(inst.metrics["grasp_force_vibration_rms_n"]) / float(smooth.metrics["grasp_force_vibration_rms_n"])
    assert ratio >= 5.0
    assert float(smooth.metrics["object_displacement_mm"]) < 1.0
    assert float(smooth.metrics["object_rotation_deg"]) < 1.0
    again = run_trial(FourFingerTrial.of(config, "smooth"), 0)
    for name, series in smooth.series.items():
        np.testing.assert_array_equal(again.series[name], series, err_msg=name)


@pytest.mark.slow
def test_a_quick_campaign_writes_the_summary_the_issue_specifies(tmp_path: Path) -> None:
    plugin = registry.get("fourfinger")
    config, _ = plugin.load_config(None, {"repetitions": 1, "seed": 100})
    outcome = plugin.execute(config, tmp_path)
    s = outcome.summary
    assert set(s["lift"]) >= {"max_friction_angle_rad", "friction_limit_rad", "lift_error_mm"}
    assert len(s["transitions"]) == 8
    for e in s["transitions"]:
        assert {"from", "to", "mode", "trials", "successes", "grasp_force_vibration_rms_n"} <= set(e)
        assert {"object_displacement_mm", "object_rotation_deg", "vibration_ratio"} <= set(e)
        assert e["vibration_ratio_min"] <= e["vibration_ratio"] <= e["vibration_ratio_max"]
        assert e["trials"] == 1
    assert [(e["from"], e["to"]) for e in s["transitions"][::2]] == [
        ("124", "123"),
        ("123", "124"),
        ("124", "134"),
        ("123", "134"),
    ]
    paths = plugin.figures(config, outcome.store, s, CampaignOptions())
    assert [p.name for p in paths] == ["fig08_09_lift.png", "fig10_12_instantaneous.png", "fig13_15_smooth.png"]
    assert all(p.stat().st_size > 10_000 for p in paths)


def test_a_campaign_of_only_failures_summarises_and_prints_its_table() -> None:
    """Every trial raised before it ran (its cells empty, as the run store reads them):
    the summary, the headline and the table are still made, the figures NaN, none held."""
    plugin = registry.get("fourfinger")
    config = _load({"repetitions": 2})
    trials = [
        StoredTrial(
            s.index, s.seed, False, "ValueError: refused", {**s.key, **dict.fromkeys(campaign.METRIC_COLUMNS, "")}
        )
        for s in campaign.specs(config)
    ]
    summary = campaign.summarize(config, trials)
    assert summary["lift"]["held"] is False and math.isnan(summary["lift"]["lift_error_mm"])
    assert math.isnan(summary["headline_regrasps"]["vibration_ratio"])
    assert len(summary["transitions"]) == 8
    assert all(e["successes"] == 0 and e["trials"] == 2 for e in summary["transitions"])
    assert all(math.isnan(e["vibration_ratio"]) and e["vibration_pairs"] == 0 for e in summary["transitions"])
    header, rows = campaign.table_rows(summary)
    assert len(rows) == 8 and all(len(r) == len(header) for r in rows)
    tables = [t for t in plugin.report(config, summary) if isinstance(t, Table)]
    assert len(tables) == 1 and "Randomised regrasps" in tables[0].title
    headline = plugin.headline(config, summary)
    assert headline.successes["124->123/smooth"] == (0, 2)


@pytest.mark.slow
def test_a_run_whose_every_trial_fails_writes_its_summary_and_table(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Motors at 5 % of their strength drop the pipe in every trial: the run still writes
    its summary and prints its table."""
    config = tmp_path / "weak.toml"
    config.write_text("repetitions = 1\n[plant]\nactuator_scale = 0.05\n")
    out = tmp_path / "run"
    assert run_cli("fourfinger", out, config=config) == 0
    summary = json.loads((out / "summary.json").read_text())
    cells = summary["headline"]["success"]
    assert len(cells) == 8 and all(c["successes"] == 0 and c["trials"] == 1 for c in cells.values())
    assert summary["lift"]["held"] is False
    assert "124" in capsys.readouterr().out
