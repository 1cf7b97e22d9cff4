"""The registry of experiment plug-ins and the pieces of the protocol the CLI is built
from: the built-in strategies and their papers, command-line options mapped onto config
fields before validation, config files, and the one verdict type."""

from __future__ import annotations

from pathlib import Path

import pytest

from regrasp.cli import build_parser
from regrasp.core.config_errors import ConfigError
from regrasp.core.verdict import Verdict
from regrasp.experiments import registry
from regrasp.experiments.throwcatch.config import RefinementSection

PAPERS = {
    "inhand": "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision",
    "throwcatch": "Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic System",
    "scoop": "High-Speed Scooping through Dynamic Manipulation: Model and Practice (Cha, Lee and Seo)",
    "spin": "Nonprehensile Manipulation for Rapid Object Spinning via Multisensory Learning from Demonstration "
    "(Shin, Jeon, 2024)",
}


def test_the_builtin_strategies_are_registered_with_their_papers() -> None:
    assert registry.names()[:3] == ["inhand", "throwcatch", "scoop"]
    for name, paper in PAPERS.items():
        e = registry.get(name)
        assert e.paper == paper and e.description
        assert "seed 0" not in e.paper + e.description
        assert "seed" in e.config_model.model_fields  # --seed sets it


def test_unknown_and_duplicate_names_are_errors() -> None:
    with pytest.raises(KeyError, match="no experiment named 'juggle' \\(registered: .*inhand"):
        registry.get("juggle")
    with pytest.raises(ValueError, match="an experiment named 'inhand' is registered already"):
        registry.register(registry.get("inhand"))


def test_the_help_names_papers_and_says_what_seed_means(capsys: pytest.CaptureFixture[str]) -> None:
    parser = build_parser()
    with pytest.raises(SystemExit):
        parser.parse_args(["run", "--help"])
    text = capsys.readouterr().out.replace("\n", " ")
    for paper in PAPERS.values():
        assert " ".join(paper.split()[:4]) in " ".join(text.split())
    for name in PAPERS:
        with pytest.raises(SystemExit):
            parser.parse_args(["run", name, "--help"])
        text = " ".join(capsys.readouterr().out.split())
        assert "--seed SEED one campaign seed" in text
        assert "--seeds SEEDS run the campaign on this many seeds of the evaluation block, 5000, 5001, ..." in text
        assert "--development-seeds" in text
        assert "--calibration-seed" in text
        assert "seed 00" not in text


def test_options_set_config_fields_before_validation() -> None:
    throwcatch = registry.get("throwcatch")
    args = build_parser().parse_args(["run", "throwcatch", "--iterations", "3", "--trials", "5", "--seed", "7"])
    overrides = throwcatch.config_overrides(vars(args))
    assert overrides == {"refinement": {"iterations": 3}, "evaluation_trials": 5}
    config, text = throwcatch.load_config(None, {**overrides, "seed": 7})
    assert (config.refinement.iterations, config.evaluation_trials, config.seed, text) == (3, 5, 7, None)
    assert config.refinement.gain == RefinementSection().gain  # the section's other fields kept
    inhand = registry.get("inhand")
    args = build_parser().parse_args(["run", "inhand", "--video"])
    assert inhand.config_overrides(vars(args)) == {} and inhand.run_extras(vars(args)) == {"video": True}


def test_a_config_file_is_merged_with_the_options(tmp_path: Path) -> None:
    cfg = tmp_path / "c.toml"
    cfg.write_text("trials = 2\n[trial]\ncard_mass = 0.02\n")
    scoop = registry.get("scoop")
    config, text = scoop.load_config(cfg, {"map_trials": 0, "trial": {"alpha_deg": 50.0}})
    assert (config.trials, config.map_trials, config.trial.card_mass, config.trial.alpha_deg) == (2, 0, 0.02, 50.0)
    assert text == cfg.read_text()
    with pytest.raises(ConfigError, match="not valid TOML"):
        cfg.write_text("trials = = 2")
        scoop.load_config(cfg)
    with pytest.raises(ConfigError, match="config file .*missing.toml"):
        scoop.load_config(tmp_path / "missing.toml")


def test_a_verdict_has_a_failure_class_exactly_when_it_failed() -> None:
    v = Verdict(False, "dropped", {"held": False, "apex_s": 0.16})
    assert v["apex_s"] == 0.16 and v.metrics() == {"held": False, "apex_s": 0.16}
    assert v.metrics() is not v.metrics()
    Verdict(True, None)
    with pytest.raises(ValueError, match="success=True, failure='dropped'"):
        Verdict(True, "dropped")
    with pytest.raises(ValueError, match="success=False, failure=None"):
        Verdict(False, None)


@pytest.mark.parametrize("name", list(PAPERS))
def test_the_quick_campaign_is_a_valid_smaller_config(name: str) -> None:
    e = registry.get(name)
    quick, _ = e.load_config(None, e.quick)
    default, _ = e.load_config(None)
    assert 0 < e.expected_trials(quick) < e.expected_trials(default)


def test_an_option_inside_a_section_that_is_not_a_table_is_refused(tmp_path: Path) -> None:
    cfg = tmp_path / "c.toml"
    cfg.write_text("refinement = 3\n")
    with pytest.raises(ConfigError, match=r"refinement = 3: must be a table \(it holds refinement.iterations\)"):
        registry.get("throwcatch").load_config(cfg, {"refinement": {"iterations": 2}})
