"""A new strategy added from outside the package (tests/_toy_strategy.py: one file,
registered here) runs through the shared machinery only: `regrasp run toy` with a TOML
config, refused configs naming the field, resume, and bit-identical results for one and
two workers. Its judge is checked against the closed-form response of the control law,
and against a deliberately wrong gain."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

import _toy_strategy as toy
from regrasp.cli import main
from regrasp.core.trial import TrialResult
from regrasp.experiments import registry

CONFIG = """
repetitions = 2
targets_deg = [30.0, -45.0]
[controller]
kp = 400.0
kd = 40.0
[judge]
tolerance_deg = 1.0
"""


@pytest.fixture(autouse=True)
def registered() -> Iterator[None]:
    assert "toy" not in registry.names()  # nothing in the package knows of it
    registry.register(toy.ToyPlugin())
    yield
    registry.unregister("toy")


def run(tmp_path: Path, name: str, *args: str, config: str = CONFIG) -> tuple[int, Path]:
    cfg = tmp_path / f"{name}.toml"
    cfg.write_text(config)
    out = tmp_path / name
    return main(["run", "toy", "--config", str(cfg), "--out", str(out), "--quiet", "--seed", "0", *args]), out


def rows(out: Path) -> list[dict[str, str]]:
    with (out / "trials.csv").open(newline="") as f:
        return list(csv.DictReader(f))


def test_listed_and_run_with_a_config(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["list"]) == 0
    assert "toy" in capsys.readouterr().out
    code, out = run(tmp_path, "run", "--workers", "1")
    assert code == 0
    printed = capsys.readouterr().out
    assert "4/4 reached and settled" in printed and str(out / "summary.json") in printed
    summary = json.loads((out / "summary.json").read_text())
    assert summary["trials"] == summary["successes"] == 4 and summary["failures"] == {}
    table = rows(out)
    assert [(float(r["target_deg"]), int(r["repetition"])) for r in table] == [(30, 0), (30, 1), (-45, 0), (-45, 1)]
    assert (out / "config.toml").read_text() == CONFIG
    assert json.loads((out / "config.json").read_text())["controller"]["kp"] == 400.0
    # Ground truth at the end, read from the stored series, not from the judge.
    for r in table:
        s = np.load(out / "series" / f"{int(r['index']):05d}.npz")
        assert abs(math.degrees(s["q"][-1]) - float(r["target_deg"])) < 1.0


def test_the_move_follows_the_closed_form_of_the_law() -> None:
    """Computed torque with an exact model makes the error a critically damped second
    order system, e(t) = e0 (1 + w t) exp(-w t) with w = sqrt(kp) = kd / 2, as long as
    the torque stays below its limit (a 10 deg move); the encoder's quantisation and
    one tick of delay keep it within a few percent of the move."""
    config = toy.ToyConfig(start_spread_deg=0.0)
    result = toy.run_trial(config.trial(10.0), seed=3)
    s = result.series
    assert np.max(np.abs(s["torque"])) < config.controller.torque_limit
    w = math.sqrt(config.controller.kp)
    e0 = -math.radians(10.0)
    expected = math.radians(10.0) + e0 * (1 + w * s["t"]) * np.exp(-w * s["t"])
    assert np.max(np.abs(np.degrees(s["q"] - expected))) < 0.5
    assert result.success and result.failure is None


def test_a_wrong_gain_is_judged_a_failure(tmp_path: Path) -> None:
    code, out = run(tmp_path, "weak", "--workers", "1", "--kp", "1.0")
    assert code == 0  # the campaign is complete; its trials failed
    summary = json.loads((out / "summary.json").read_text())
    assert summary["successes"] == 0 and summary["failures"] == {"not_reached": 4}
    assert summary["max_abs_final_error_deg"] > 5.0
    assert {r["failure"] for r in rows(out)} == {"not_reached"}


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("kd = 40.0", "kd = 40.0\nki = 3.0"), "controller.ki: unknown field"),
        (("repetitions = 2", "repetitions = 2\nspeed = 1"), "speed: unknown field"),
        (("kp = 400.0", 'kp = "stiff"'), "controller.kp = 'stiff': Input should be a valid number"),
        (("repetitions = 2", "repetitions = 2.5"), "repetitions = 2.5: Input should be a valid integer"),
        (("tolerance_deg = 1.0", "tolerance_deg = 90.0"), "judge.tolerance_deg = 90.0: Input should be less than"),
        (("kp = 400.0", "kp = -400.0"), "controller.kp = -400.0: Input should be greater than 0"),
    ],
)
def test_a_bad_config_is_refused_naming_the_field_before_any_trial(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], edit: tuple[str, str], message: str
) -> None:
    code, out = run(tmp_path, "bad", config=CONFIG.replace(*edit))
    assert code == 2
    assert message in capsys.readouterr().err
    assert not (out / "trials.csv").exists()


def test_a_bad_command_line_value_is_refused_like_a_config_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out = run(tmp_path, "bad", "--repetitions", "0")
    assert code == 2
    assert "repetitions = 0: Input should be greater than or equal to 1" in capsys.readouterr().err
    assert not (out / "trials.csv").exists()


def test_one_and_two_workers_are_bit_identical_and_a_cut_run_resumes(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    _, one = run(tmp_path, "one", "--workers", "1")
    _, two = run(tmp_path, "two", "--workers", "2")
    assert (one / "trials.csv").read_bytes() == (two / "trials.csv").read_bytes()
    for index in range(4):
        a, b = np.load(one / "series" / f"{index:05d}.npz"), np.load(two / "series" / f"{index:05d}.npz")
        assert a.files == b.files and all(np.array_equal(a[k], b[k]) for k in a.files)

    # Interrupted after two trials: the rerun runs the two missing ones, once each.
    _, cut = run(tmp_path, "cut", "--workers", "1")
    lines = (cut / "trials.csv").read_text().splitlines(keepends=True)
    (cut / "trials.csv").write_text("".join(lines[:3]))
    ran: list[int] = []
    plain = toy.ToyPlugin.trial_fn

    def counting(params: toy.ToyTrial, seed: int) -> TrialResult:
        ran.append(seed)
        return plain(params, seed)

    monkeypatch.setattr(toy.ToyPlugin, "trial_fn", counting)
    code, _ = run(tmp_path, "cut", "--workers", "1")
    assert code == 0
    assert sorted(ran) == sorted(int(r["seed"]) for r in rows(one)[2:])
    assert (cut / "trials.csv").read_bytes() == (one / "trials.csv").read_bytes()
    assert (cut / "summary.json").read_bytes() == (one / "summary.json").read_bytes()
