"""Calibration apart from evaluation in the shared machinery: evaluation seeds by
default, calibration seeds refused unless marked, a run over several seeds whose
sub-directories equal single-seed runs byte for byte, its combined summary (pooled
Wilson intervals, per-seed figures), and reports from the stored files."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any, ClassVar

import pytest

import _toy_strategy as toy
from regrasp import reproduce
from regrasp.cli import build_parser, main
from regrasp.core.calibration import Calibrated, calibration_seeds, evaluation_seeds
from regrasp.experiments import registry
from regrasp.experiments.headline import Headline, combine
from regrasp.statistics import wilson_interval

CONFIG = "repetitions = 1\ntargets_deg = [30.0, -45.0]\nduration = 0.5\n[judge]\nsettle_time = 0.05\n"


class CalibratedToy(toy.ToyPlugin):
    name: ClassVar[str] = "toycal"
    calibration: ClassVar[tuple[Calibrated, ...]] = (
        Calibrated("controller.kp", 400.0, "1/s^2", "fitted", "tuned on seed 0 and 2", (0, 2)),
        Calibrated("controller.torque_limit", 5.0, "N m", "physical", "the motor's"),
    )


@pytest.fixture(autouse=True)
def registered() -> Iterator[None]:
    registry.register(CalibratedToy())
    yield
    registry.unregister("toycal")


def run(tmp_path: Path, out: str, *args: str) -> tuple[int, Path]:
    cfg = tmp_path / "toy.toml"
    cfg.write_text(CONFIG)
    return main(["run", "toycal", "--config", str(cfg), "--out", str(tmp_path / out), "--quiet", *args]), tmp_path / out


def test_evaluation_seeds_are_disjoint_from_calibration_seeds() -> None:
    assert evaluation_seeds(3) == (5000, 5001, 5002)
    assert calibration_seeds(CalibratedToy.calibration) == {0, 2}
    with pytest.raises(ValueError, match=r"evaluation seeds \[5001\] are calibration seeds"):
        evaluation_seeds(3, [Calibrated("x", 1.0, "", "fitted", "", (5001,))])
    with pytest.raises(ValueError, match="only a fitted parameter names seeds"):
        Calibrated("x", 1.0, "", "paper", "", (0,))
    # The project's experiments: every calibration seed is below the development seeds.
    for e in registry.experiments():
        assert all(s < 100 for s in calibration_seeds(e.calibration)), e.name


def test_a_calibration_seed_is_refused_unless_marked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out = run(tmp_path, "refused", "--seed", "2")
    assert code == 2 and not (out / "trials.csv").exists()
    assert "seed 2 is a calibration seed of toycal" in capsys.readouterr().err
    code, out = run(tmp_path, "marked", "--seed", "2", "--calibration-seed")
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["seed_role"] == "calibration" and summary["seed"] == 2
    names = [p["name"] for p in summary["calibration"]["parameters"]]
    assert names == ["controller.kp", "controller.torque_limit"]
    assert summary["calibration"]["calibration_seeds"] == [0, 2]
    assert run(tmp_path, "both", "--seed", "5", "--seeds", "2")[0] == 2
    assert run(tmp_path, "lone", "--calibration-seed")[0] == 2


def test_seeds_run_equals_single_seed_runs_and_combines_them(tmp_path: Path) -> None:
    code, multi = run(tmp_path, "multi", "--seeds", "2", "--workers", "1")
    assert code == 0
    assert sorted(p.name for p in multi.iterdir()) == ["seed-5000", "seed-5001", "summary.json"]
    singles = {}
    for seed in (5000, 5001):
        code, single = run(tmp_path, f"single{seed}", "--seed", str(seed), "--workers", "1")
        assert code == 0
        for name in ("trials.csv", "summary.json", "config.json", "config.toml"):
            assert (multi / f"seed-{seed}" / name).read_bytes() == (single / name).read_bytes(), (seed, name)
        singles[seed] = json.loads((single / "summary.json").read_text())
    combined = json.loads((multi / "summary.json").read_text())
    assert combined["seeds"] == [5000, 5001] and combined["seed_role"] == "evaluation" and combined["complete"]
    pooled = combined["headline"]["success"]["all"]
    k = sum(s["successes"] for s in singles.values())
    n = sum(s["trials"] for s in singles.values())
    assert (pooled["successes"], pooled["trials"]) == (k, n) and n == 4
    assert pooled["ci95"] == list(wilson_interval(k, n))
    assert [p["successes"] for p in pooled["per_seed"]] == [singles[5000]["successes"], singles[5001]["successes"]]
    # Resuming runs nothing new and rewrites the same combined summary.
    before = (multi / "summary.json").read_bytes()
    assert run(tmp_path, "multi", "--seeds", "2", "--workers", "1")[0] == 0
    assert (multi / "summary.json").read_bytes() == before
    # A single-seed directory is not taken for a multi-seed one.
    assert run(tmp_path, "single5000", "--seeds", "2")[0] == 2


def test_report_prints_the_stored_tables(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run(tmp_path, "multi", "--seeds", "2", "--workers", "1")
    run(tmp_path, "single", "--seed", "5000", "--workers", "1")
    capsys.readouterr()
    assert main(["report", str(tmp_path / "single"), "--markdown"]) == 0
    single = capsys.readouterr().out
    assert (
        "seed 5000 (evaluation seed)" in single
        and "DEVELOPMENT" not in single
        and "**Success (95 % Wilson interval)**" in single
    )
    assert "| figure | successes | rate | 95 % CI |" in single and "reached and settled" in single
    assert main(["report", str(tmp_path / "multi"), "--markdown"]) == 0
    multi = capsys.readouterr().out
    assert "| figure | pooled | rate | 95 % CI | seed 5000 | seed 5001 |" in multi
    assert main(["report", str(tmp_path / "nothing")]) == 2
    # A seed whose run went missing since: the pooled headline still prints, with a line
    # instead of the experiment's own tables.
    (tmp_path / "multi" / "seed-5001" / "summary.json").unlink()
    assert main(["report", str(tmp_path / "multi"), "--markdown"]) == 0
    assert "seeds [5001] have none" in capsys.readouterr().out


def test_combine_pools_counts_and_spreads_figures() -> None:
    a = Headline(successes={"all": (9, 10)}, correlations={"v": 1.0}, values={"t": 0.1})
    b = Headline(successes={"all": (7, 10)}, correlations={"v": 0.5}, values={"t": None})
    c = combine([5000, 5001], [a, b])
    assert c["success"]["all"]["successes"] == 16 and c["success"]["all"]["ci95"] == list(wilson_interval(16, 20))
    v = c["spearman_with_paper"]["v"]
    assert (v["mean"], v["min"], v["max"], v["n"]) == (0.75, 0.5, 1.0, 2)
    assert v["std"] == pytest.approx(0.3535533905932738)
    assert c["values"]["t"]["n"] == 1 and [p["value"] for p in c["values"]["t"]["per_seed"]] == [0.1, None]


def test_every_declared_parameter_is_the_configs_default() -> None:
    """Each calibrated config field (a dotted name into the experiment's config) holds
    the value the config defaults to: the declaration cannot drift from the code. A
    name whose first part is no config field names a model constant (``settings.``, a
    plant's figure) and is not looked up."""
    for e in registry.experiments():
        default: Any = e.config_model()
        assert e.calibration, e.name
        for p in e.calibration:
            # A list of fields ("a, b") is checked in tests/core/test_declared_defaults.py.
            if "," in p.name or p.name.split(".")[0] not in type(default).model_fields:
                continue
            value: Any = default
            for part in p.name.split("."):
                value = getattr(value, part)
            expected = list(value) if isinstance(value, tuple) else value
            assert p.as_json()["value"] == expected, (e.name, p.name)


def test_the_results_block_is_replaced_between_its_markers() -> None:
    text = f"intro\n{reproduce.BEGIN}\nold\n{reproduce.END}\nafter\n"
    block = f"{reproduce.BEGIN}\nnew\n{reproduce.END}"
    assert reproduce.replace_block(text, block) == f"intro\n{block}\nafter\n"
    with pytest.raises(ValueError, match="no results block"):
        reproduce.replace_block("no markers", block)
    root = Path(__file__).resolve().parents[2]
    page = (root / "docs" / "results.md").read_text()
    assert page.count(reproduce.BEGIN) == 1 and page.count(reproduce.END) == 1
    assert page.index(reproduce.BEGIN) < page.index(reproduce.END)
    # The block lives on the results page alone; the README links to it.
    readme = (root / "README.md").read_text()
    assert reproduce.END not in readme and "docs/results.md" in readme


def test_reproduce_takes_results_and_its_old_name_readme() -> None:
    parser = build_parser()
    assert parser.parse_args(["reproduce", "--results", "docs/results.md"]).results == "docs/results.md"
    assert parser.parse_args(["reproduce", "--readme", "page.md"]).results == "page.md"
    assert parser.parse_args(["reproduce"]).results is None


def test_the_results_block_names_each_command_and_a_missing_run(tmp_path: Path) -> None:
    code, _ = run(tmp_path, "toyrun", "--seeds", "1", "--workers", "1")
    assert code == 0
    runs = (
        reproduce.Run("toyrun", "The toy", ("run", "toycal", "--seeds", "1")),
        reproduce.Run("gone", "Gone", ("run", "x")),
    )
    block = reproduce.results_block(tmp_path, runs)
    assert block.startswith(reproduce.BEGIN) and block.endswith(reproduce.END)
    assert "#### The toy\n\n`regrasp run toycal --seeds 1`" in block and "| seed 5000 |" in block
    assert "No stored run yet: `regrasp reproduce --only gone` makes it." in block


def test_every_experiment_declares_each_parameter_once() -> None:
    for e in registry.experiments():
        names = [p.name for p in e.calibration]
        assert len(names) == len(set(names)), (e.name, sorted(n for n in names if names.count(n) > 1))


def test_the_spin_and_four_finger_headlines_carry_their_tables() -> None:
    spin = registry.get("spin").headline(
        None,
        {
            "spin": [{"target_deg": 90.0, "trials": 10, "successes": 9, "mean_final_deg": 90.5, "std_deg": 1.0}],
            "gaiting": [],
        },
    )
    assert spin.successes == {"spin/90deg": (9, 10)}
    assert spin.values["spin/90deg/mean_final_deg"] == 90.5 and spin.values["spin/90deg/mean_time_s"] is None
    row = {"from": "124", "to": "123", "trials": 10, "grasp_force_vibration_rms_n": 0.2}
    four = registry.get("fourfinger").headline(
        None,
        {
            "lift": {"max_friction_angle_rad": 0.5, "lift_error_mm": 0.2},
            "transitions": [
                {**row, "mode": "instantaneous", "successes": 10, "vibration_ratio": 8.0, "vibration_ratio_min": 4.5},
                {**row, "mode": "smooth", "successes": 7, "min_friction_margin_rad": -0.01},
            ],
        },
    )
    assert four.successes == {"124->123/instantaneous": (10, 10), "124->123/smooth": (7, 10)}
    assert four.values["124->123/vibration_ratio"] == 8.0 and four.values["lift/lift_error_mm"] == 0.2
    assert four.values["124->123/vibration_ratio_min"] == 4.5
    assert four.values["124->123/smooth/min_friction_margin_rad"] == -0.01
