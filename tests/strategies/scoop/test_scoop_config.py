"""The scoop config: defaults from the paper, unknown fields and out-of-range values
rejected with messages naming the field and the allowed range, an unreachable attack
angle rejected with the range the gripper can reach; the campaign's config
(``regrasp run scoop --config``) refused the same way before any trial runs."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from pydantic import ValidationError

from _cli import assert_refused
from regrasp import _native
from regrasp.experiments.scoop import TABLE_I, TABLE_II, ScoopTrial, campaign, config_for
from regrasp.experiments.scoop.config import ScoopConfig


def test_defaults_are_the_papers() -> None:
    c = ScoopTrial()
    assert (c.alpha_deg, c.d, c.approach_speed) == (55.0, 0.015, 0.38)
    assert c.approach_gains == (20.0, 20.0) and c.strike_gains == (50.0, 100.0)
    assert (c.card_width, c.card_thickness, c.card_mass) == (0.057, 0.00076, 0.019)
    assert c.tip == "swivel" and c.beta_deg == 0.0


def test_an_unknown_field_is_an_error_naming_it() -> None:
    with pytest.raises(ValidationError) as info:
        ScoopTrial(alpah_deg=40.0)  # type: ignore[call-arg]
    assert "alpah_deg" in str(info.value) and "Extra inputs are not permitted" in str(info.value)


@pytest.mark.parametrize(
    ("field", "value", "words"),
    [
        ("strike_gains", (50.0, -1.0), ["strike_gains.1", "greater than or equal to 0"]),
        ("approach_gains", (-20.0, 20.0), ["approach_gains.0", "greater than or equal to 0"]),
        ("velocity_gain", 0.0, ["velocity_gain", "greater than 0"]),
        ("alpha_deg", 95.0, ["alpha_deg", "less than 90"]),
        ("alpha_deg", math.nan, ["alpha_deg"]),
        ("d", -0.001, ["d", "greater than or equal to 0"]),
        ("beta_deg", 60.0, ["beta_deg", "less than 45"]),
        ("friction_card_table", (0.5, 0.3), ["friction_card_table", "low <= high"]),
        ("control_rate", 700.0, ["control_rate", "whole number of timesteps"]),
        ("tip", "rubber", ["tip", "'swivel' or 'fixed'"]),
    ],
)
def test_out_of_range_values_name_the_field_and_range(field: str, value: object, words: list[str]) -> None:
    with pytest.raises(ValidationError) as info:
        ScoopTrial(**{field: value})
    message = str(info.value)
    for w in words:
        assert w in message, message


def test_an_unreachable_attack_angle_names_alpha_and_the_reachable_range() -> None:
    lo, hi = ScoopTrial().alpha_range_deg()
    assert 30.0 < lo < 40.0 and hi > 70.0
    for alpha in (20.0, 30.0):
        with pytest.raises(ValidationError) as info:
            ScoopTrial(alpha_deg=alpha)
        message = str(info.value)
        assert f"alpha_deg = {alpha:g} is outside the attack angles the gripper can reach" in message
        assert f"[{lo:.2f}, {hi:.2f}] deg" in message, message
    # The native error carries the same facts as data.
    with pytest.raises(_native.UnreachableTask) as native:
        _native.ScoopPlan({"alpha": math.radians(20.0)})
    _, name, value, nlo, nhi = native.value.args
    assert (name, value) == ("alpha", math.radians(20.0))
    assert math.degrees(nlo) == pytest.approx(lo) and math.degrees(nhi) == pytest.approx(hi)
    assert isinstance(native.value, ValueError)


def test_every_setting_of_the_paper_is_a_valid_config() -> None:
    for table in (TABLE_I, TABLE_II):
        for sweep in table.values():
            for setting in sweep:
                config_for(setting)


def test_configs_are_frozen_values() -> None:
    a, b = ScoopTrial(alpha_deg=40), ScoopTrial(alpha_deg=40)
    assert a == b and a != ScoopTrial()
    with pytest.raises(ValidationError):
        a.alpha_deg = 50  # type: ignore[misc]


CAMPAIGN = """
trials = 1
map_trials = 0
[trial]
card_mass = 0.019
"""


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("map_trials = 0", "map_trials = 0\nspeed = 3"), "speed: unknown field"),
        (("card_mass = 0.019", "card_mass = 0.019\nalpah_deg = 40.0"), "trial.alpah_deg: unknown field"),
        (("trials = 1", 'trials = "many"'), "trials = 'many': Input should be a valid integer"),
        (("map_trials = 0", "map_trials = -1"), "map_trials = -1: Input should be greater than or equal to 0"),
        (("card_mass = 0.019", "card_mass = -0.019"), "trial.card_mass = -0.019: Input should be greater than 0"),
        (
            ("card_mass = 0.019", "alpha_deg = 85.0"),
            "trial: alpha_deg = 85 is outside the attack angles the gripper can reach",
        ),
        (
            ("card_mass = 0.019", "thumb_proximal_angle_deg = 150.0"),
            "Table I, alpha sweep, setting 0: d = 0.015 m is outside the finger distances",
        ),
    ],
)
def test_a_bad_campaign_config_is_refused_before_any_trial_naming_the_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], edit: tuple[str, str], message: str
) -> None:
    cfg = tmp_path / "bad.toml"
    cfg.write_text(CAMPAIGN.replace(*edit))
    out = tmp_path / "run"
    assert_refused(capsys, "scoop", out, message, config=cfg)


def test_the_campaign_config_sets_every_trials_fields() -> None:
    experiment = ScoopConfig.model_validate({"trials": 2, "map_trials": 0, "trial": {"card_mass": 0.025}})
    specs = campaign.specs(experiment.trials, experiment.map_trials, experiment.seed, experiment.trial)
    assert len(specs) == 2 * (sum(map(len, TABLE_I.values())) + sum(map(len, TABLE_II.values())))
    assert {s.params.card_mass for s in specs} == {0.025}
    # Each setting's own fields still win over the campaign's: Table II's d sweep.
    d_sweep = [s.params.d for s in specs if s.key["table"] == "II" and s.key["sweep"] == "d"]
    assert d_sweep == [d for d in (0.005, 0.010, 0.015, 0.020, 0.028) for _ in range(2)]
    # The defaults give the same trials as no campaign config at all.
    assert campaign.specs(30, 10, 0, ScoopConfig().trial) == campaign.specs(30, 10, 0)


def test_table_ii_runs_the_mapped_thumb_gains_or_the_papers_own() -> None:
    from regrasp.experiments.scoop.settings import TABLE_II_THUMB_GAINS

    def thumb_gains(gains: campaign.TableIIGains) -> dict[tuple[str, int], float]:
        specs = campaign.specs(1, 0, 0, None, gains)
        return {(s.key["sweep"], s.key["setting"]): s.params.strike_gains[1] for s in specs if s.key["table"] == "II"}

    paper = {(sweep, i): s["paper_strike_gains"][1] for sweep, rows in TABLE_II.items() for i, s in enumerate(rows)}
    assert thumb_gains("paper") == paper
    assert set(paper.values()) == {60.0, 80.0, 90.0, 100.0, 110.0}
    assert thumb_gains("mapped") == {k: TABLE_II_THUMB_GAINS[g] for k, g in paper.items()}
    # Table I is the same under both.
    table_i = [s for s in campaign.specs(1, 0, 0, None, "paper") if s.key["table"] == "I"]
    assert table_i == [s for s in campaign.specs(1, 0, 0) if s.key["table"] == "I"]
    with pytest.raises(ValidationError, match="table_ii_gains"):
        ScoopConfig.model_validate({"table_ii_gains": "fitted"})
