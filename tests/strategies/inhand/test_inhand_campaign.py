"""The in-hand paper's campaign end to end: Table 3, determinism across runs and worker counts,
resumption after a kill, and configs that are refused before any trial runs."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from _cli import assert_refused, run_args, run_cli
from regrasp.cli import main

ISSUE_CONFIG = """
repetitions = 2
[[objects]]
name = "D"
size = 0.045      # cube side, m
mass = 0.05       # kg
[[settings]]
name = "E5"
cog_x = 0.100     # initial centre of gravity, m
grasp_offset = -0.005   # initial grasp position minus cog_x, m
[camera]
fps = 700
latency = 0.001   # s
"""


# The loop of the paper's hardware as the earlier reproduction modelled it: ideal encoders,
# commands acting at the instant of their measurement, a camera that sees through the
# fingertips, and the servo tuned for that loop. The paper's headline (60/60, all under
# 0.2 s) is checked there; the realistic defaults' figures are reported on evaluation seeds.
IDEAL_LOOP = """
command_delay_steps = 0
[encoders]
noise_counts = 0.0
delay_steps = 0
[camera]
occlusion = false
[controller]
kp = 8.0
kd = 0.08
velocity_filter_hz = 300.0
catch_lead_time = 0.01
squeeze = 0.004
compensate_delay = false
"""


def ideal_loop(tmp: Path) -> str:
    path = tmp / "ideal_loop.toml"
    path.write_text(IDEAL_LOOP)
    return str(path)


def rows(path: Path) -> list[dict[str, str]]:
    with (path / "trials.csv").open(newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("inhand")
    out = root / "run"
    assert run_cli("inhand", out, config=ideal_loop(root), workers=2) == 0
    return out


def test_quick_headline_one_repetition_of_each_cell(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """One regrasp per object and setting with the ideal loop: all succeed in under 0.2 s
    (the paper's headline), and the CLI prints Table 3 and where the files went."""
    out = tmp_path / "quick"
    assert run_cli("inhand", out, "--repetitions", "1", config=ideal_loop(tmp_path), workers=2) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["trials"] == summary["successes"] == 12, summary["failures"]
    assert summary["max_completion_s"] < 0.2 and summary["all_under_0_2_s"] is True
    assert summary["paper"] == "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision"
    printed = capsys.readouterr().out
    assert "Table 3" in printed and "100 (1/1)" in printed and f"{out}/summary.json" in printed


@pytest.mark.slow
def test_reproduces_table_3(paper_run: Path) -> None:
    summary = json.loads((paper_run / "summary.json").read_text())
    assert summary["trials"] == 60
    assert summary["successes"] == 60, summary["failures"]
    assert summary["max_completion_s"] < 0.2
    for setting in ("E1", "E2", "E3", "E4"):
        for obj in ("A", "B", "C"):
            assert summary["table3"][setting][obj]["successes"] == 5
    table = rows(paper_run)
    assert [int(r["index"]) for r in table] == list(range(60))
    assert {(r["object"], r["setting"]) for r in table} == {(o, s) for o in "ABC" for s in ("E1", "E2", "E3", "E4")}
    for name in ("fig6_angle.png", "fig7_x.png", "fig8_y.png", "fig14_theta2.png", "config.json", "meta.json"):
        assert (paper_run / name).is_file(), name
    assert len(list((paper_run / "series").glob("*.npz"))) == 60


@pytest.mark.slow
def test_the_cube_turns_about_90_deg_and_is_caught_around_0_1_s(paper_run: Path) -> None:
    """Figs. 6-8: in E1 the cubes turn ~90 deg; the catch starts around 0.1 s."""
    for r in rows(paper_run):
        if r["setting"] == "E1":
            assert 80.0 < float(r["final_angle_deg"]) < 100.0
            assert 0.05 < float(r["catch_s"]) < 0.15
            assert float(r["completion_s"]) < 0.2


@pytest.mark.slow
def test_one_and_two_workers_and_reruns_are_bit_identical(paper_run: Path, tmp_path: Path) -> None:
    one = tmp_path / "one"
    assert run_cli("inhand", one, config=ideal_loop(tmp_path), workers=1) == 0
    assert (one / "trials.csv").read_bytes() == (paper_run / "trials.csv").read_bytes()
    for index in (0, 17, 59):
        a = np.load(one / "series" / f"{index:05d}.npz")
        b = np.load(paper_run / "series" / f"{index:05d}.npz")
        assert a.files == b.files
        for k in a.files:
            assert np.array_equal(a[k], b[k], equal_nan=True), k


def test_another_seed_gives_other_trials(tmp_path: Path) -> None:
    from regrasp.experiments.inhand import InHandConfig, run_trial

    e = InHandConfig()
    trial = e.trial(e.objects[0], e.settings[0])
    a, b = run_trial(trial, 1), run_trial(trial, 2)
    assert not np.array_equal(a.series["x"], b.series["x"])
    assert np.array_equal(a.series["x"], run_trial(trial, 1).series["x"])


@pytest.mark.slow
def test_a_killed_campaign_resumes_with_every_trial_once(paper_run: Path, tmp_path: Path) -> None:
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "regrasp.cli", *run_args("inhand", out, config=ideal_loop(tmp_path), workers=1)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 120
    csv_path = out / "trials.csv"
    while time.monotonic() < deadline:
        if csv_path.exists() and csv_path.read_text().count("\n") >= 12:
            break
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    partial = csv_path.read_text().count("\n") - 1
    assert 10 <= partial < 60, partial
    # The rerun completes the campaign and ends with every trial exactly once.
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    table = rows(out)
    assert sorted(int(r["index"]) for r in table) == list(range(60))
    assert csv_path.read_bytes() == (paper_run / "trials.csv").read_bytes()


def test_config_file_in_the_issues_shape(tmp_path: Path) -> None:
    cfg = tmp_path / "d.toml"
    cfg.write_text(ISSUE_CONFIG)
    out = tmp_path / "run"
    assert run_cli("inhand", out, config=cfg, workers=1) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["trials"] == 2 and set(summary["table3"]) == {"E5"}
    assert (out / "config.toml").read_text() == ISSUE_CONFIG
    assert {r["object"] for r in rows(out)} == {"D"}


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("[camera]", "[camera]\nshutter = 2"), "camera.shutter: unknown field"),
        (("size = 0.045", "size = -0.045"), "objects[0].size = -0.045: Input should be greater than 0"),
        (("mass = 0.05", "mass = -1.0"), "objects[0].mass = -1.0: Input should be greater than 0"),
        (("fps = 700", "fps = 0"), "camera.fps = 0: Input should be greater than 0"),
        (("repetitions = 2", "repetitions = 2\nspeed = 3"), "speed: unknown field"),
        (("grasp_offset = -0.005", "grasp_offset = -0.03"), "grasp_offset -0.03 m lies off the face"),
        (("repetitions = 2", 'repetitions = "two"'), "repetitions = 'two': Input should be a valid integer"),
        (("latency = 0.001", "latency = [0.001]"), "camera.latency = [0.001]: Input should be a valid number"),
    ],
)
def test_bad_config_is_refused_before_any_trial_naming_the_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], edit: tuple[str, str], message: str
) -> None:
    cfg = tmp_path / "bad.toml"
    cfg.write_text(ISSUE_CONFIG.replace(*edit))
    out = tmp_path / "run"
    assert_refused(capsys, "inhand", out, message, config=cfg)


def test_a_bad_command_line_value_is_refused_like_a_config_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    assert_refused(
        capsys, "inhand", out, "repetitions = 0: Input should be greater than or equal to 1", "--repetitions", "0"
    )


@pytest.mark.slow
def test_resuming_with_another_config_is_refused(
    paper_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = tmp_path / "d.toml"
    cfg.write_text(ISSUE_CONFIG)
    assert run_cli("inhand", paper_run, config=cfg) == 2
    assert "holds another campaign" in capsys.readouterr().err


def test_camera_sweep_writes_its_table_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "sweep"
    argv = [
        "sweep",
        "camera",
        "--out",
        str(out),
        "--fps",
        "700",
        "60",
        "--latency",
        "0.001",
        "--repetitions",
        "1",
        "--quiet",
    ]
    assert main(argv) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert [(g["fps"], g["latency"], g["trials"]) for g in summary["grid"]] == [(700.0, 0.001, 12), (60.0, 0.001, 12)]
    assert (out / "camera_sweep.png").is_file()
    assert "60" in capsys.readouterr().out
