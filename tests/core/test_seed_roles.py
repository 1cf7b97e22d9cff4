"""Seeds by what has been seen of them: calibration seeds (a parameter fitted on them),
development seeds (their results read while parameters were still chosen: the first
block 100-104, seed 150, and every declared ``exposed``) and the evaluation block, which
``regrasp run NAME --seeds N`` runs and which no declaration may have touched. A run on a
development seed says so in ``summary.json`` and in ``regrasp report``."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import ClassVar

import pytest

import _toy_strategy as toy
from regrasp.cli import main
from regrasp.core.calibration import (
    DEVELOPMENT_SEEDS,
    EVALUATION_BLOCK,
    FIRST_BLOCK,
    Calibrated,
    calibration_block,
    development_seeds,
    evaluation_seeds,
    seed_role,
)
from regrasp.experiments import registry

CONFIG = "repetitions = 1\ntargets_deg = [30.0]\nduration = 0.5\n[judge]\nsettle_time = 0.05\n"


class ExposedToy(toy.ToyPlugin):
    name: ClassVar[str] = "toyexposed"
    calibration: ClassVar[tuple[Calibrated, ...]] = (
        Calibrated("controller.kp", 400.0, "1/s^2", "fitted", "tuned on seed 0 after seeing 120", (0,), exposed=(120,)),
    )


@pytest.fixture(autouse=True)
def registered() -> Iterator[None]:
    registry.register(ExposedToy())
    yield
    registry.unregister("toyexposed")


def test_the_three_roles() -> None:
    params = ExposedToy.calibration
    assert FIRST_BLOCK == (100, 101, 102, 103, 104) and {*FIRST_BLOCK, 150} == DEVELOPMENT_SEEDS
    assert [seed_role(s, params) for s in (0, 100, 104, 120, 150, 5000, 7)] == [
        "calibration",
        "development",
        "development",
        "development",
        "development",
        "evaluation",
        "evaluation",
    ]
    assert development_seeds(params) == DEVELOPMENT_SEEDS | {120}
    block = calibration_block(params)
    assert block["exposed_seeds"] == [120] and block["evaluation_block"] == list(EVALUATION_BLOCK)
    assert block["parameters"][0]["exposed"] == [120]  # type: ignore[index]


def test_the_evaluation_block_is_refused_once_exposed() -> None:
    assert evaluation_seeds(5) == EVALUATION_BLOCK == (5000, 5001, 5002, 5003, 5004)
    seen = [Calibrated("x", 1.0, "", "fitted", "chosen after seeing 5001", (0,), exposed=(5001,))]
    with pytest.raises(ValueError, match=r"evaluation seeds \[5001\] are development seeds"):
        evaluation_seeds(3, seen)
    with pytest.raises(ValueError, match="both fitted on and exposed"):
        Calibrated("x", 1.0, "", "fitted", "", (3,), exposed=(3,))
    with pytest.raises(ValueError, match="a paper value needs its source"):
        Calibrated("x", 1.0, "", "fitted", "", (3,), paper_value=2.0)


def test_no_builtin_declaration_touches_the_evaluation_block() -> None:
    for name in ("inhand", "throwcatch", "scoop", "fourfinger", "spin"):
        params = registry.get(name).calibration
        assert evaluation_seeds(len(EVALUATION_BLOCK), params) == EVALUATION_BLOCK, name
        assert all(seed_role(s, params) == "development" for s in FIRST_BLOCK), name


def _run(tmp_path: Path, out: str, *args: str) -> Path:
    cfg = tmp_path / "toy.toml"
    cfg.write_text(CONFIG)
    code = main(["run", "toyexposed", "--config", str(cfg), "--out", str(tmp_path / out), "--quiet", *args])
    assert code == 0
    return tmp_path / out


def test_a_run_on_a_development_seed_says_so(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dev = _run(tmp_path, "dev", "--seed", "101", "--workers", "1")
    summary = json.loads((dev / "summary.json").read_text())
    assert summary["seed_role"] == "development" and summary["calibration"]["development_seeds"][:5] == [
        100,
        101,
        102,
        103,
        104,
    ]
    evaluation = _run(tmp_path, "eval", "--seed", "5000", "--workers", "1")
    assert json.loads((evaluation / "summary.json").read_text())["seed_role"] == "evaluation"
    capsys.readouterr()
    assert main(["report", str(dev)]) == 0
    text = capsys.readouterr().out
    assert "seed 101 (development seed)" in text and "DEVELOPMENT SEED 101:" in text
    assert "not an evaluation" in text and "seeds 5000-5004" in text
    assert main(["report", str(evaluation)]) == 0
    assert "DEVELOPMENT" not in capsys.readouterr().out
    # A run stored as an evaluation before its seed was found exposed: the report goes by
    # the declarations as they are now, and says what the stored file said.
    summary["seed_role"] = "evaluation"
    (dev / "summary.json").write_text(json.dumps(summary))
    assert main(["report", str(dev)]) == 0
    text = capsys.readouterr().out
    assert "stored as evaluation when it ran, declared development since" in text and "DEVELOPMENT SEED" in text


def test_the_development_block_reruns_the_earlier_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = _run(tmp_path, "dev", "--seeds", "2", "--development-seeds", "--workers", "1")
    assert sorted(p.name for p in out.iterdir()) == ["seed-100", "seed-101", "summary.json"]
    combined = json.loads((out / "summary.json").read_text())
    assert combined["seeds"] == [100, 101] and combined["seed_role"] == "development"
    capsys.readouterr()
    assert main(["report", str(out)]) == 0
    assert "DEVELOPMENT SEEDS 100, 101:" in capsys.readouterr().out
    cfg = tmp_path / "toy.toml"
    for bad in (["--development-seeds"], ["--seeds", "6", "--development-seeds"]):
        assert main(["run", "toyexposed", "--config", str(cfg), "--out", str(tmp_path / "x"), "--quiet", *bad]) == 2
    from regrasp import reproduce

    run = reproduce.RUNS[0]
    assert run.command() == "regrasp run inhand --seeds 5"
    assert run.command(development=True) == "regrasp run inhand --seeds 5 --development-seeds"


def test_the_quick_start_keeps_off_the_evaluation_block() -> None:
    """CI runs the README's first Quick start command on every change: it must run the
    development seeds, not spend the evaluation block."""
    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    quick = readme[readme.index("## Quick start") :].split("```")[1]
    runs = [line[line.index("regrasp run") :] for line in quick.splitlines() if "regrasp run" in line]
    assert runs and all("--development-seeds" in r for r in runs), runs
