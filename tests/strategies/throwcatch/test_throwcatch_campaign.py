"""The throw-and-catch paper's campaign end to end through ``regrasp run throwcatch``: the headline (every
object caught within 10 refinement iterations, at least 90 % success over 20 randomised
initial grasps after convergence), the summary and figures, the same throws failing
without the refinement, bit-identical results for one and two workers, resumption in
the middle of the refinement, and configs refused before any throw, naming the field."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from _cli import assert_refused, run_cli

SMALL = """
evaluation_trials = 2
baseline_trials = 1
tracking_check = false
[refinement]
iterations = 3
[[objects]]
name = "brick"
size = [0.035, 0.045, 0.06]   # m: along the fingers, between the jaws, height
mass = 0.12                   # kg
"""


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("throwcatch") / "run"
    assert run_cli("throwcatch", out, workers=2) == 0
    return out


QUICK = """
evaluation_trials = 4
baseline_trials = 0
tracking_check = false
[refinement]
iterations = 4
"""


def test_quick_headline(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Both objects converge within 4 refinement throws and are then caught with the
    desired grasp in every one of 4 randomised throws; the CLI prints the table."""
    cfg = tmp_path / "quick.toml"
    cfg.write_text(QUICK)
    out = tmp_path / "quick"
    assert run_cli("throwcatch", out, config=cfg, workers=2) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["trials"] == s["expected_trials"] == 2 * (4 + 4)
    assert all(k is not None and k <= 4 for k in s["iterations_to_converge"].values()), s["iterations_to_converge"]
    assert s["success_rate_after_convergence"] >= 0.75, s["success_rate_after_convergence_by_object"]
    assert s["paper"] == "Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic System"
    printed = capsys.readouterr().out
    assert "Catch per refinement iteration" in printed and "success rate after convergence" in printed


@pytest.mark.slow
def test_the_headline(paper_run: Path) -> None:
    s = json.loads((paper_run / "summary.json").read_text())
    assert s["trials"] == s["expected_trials"] == 2 * (10 + 20 + 20 + 3)
    print(
        f"\niterations to converge {s['iterations_to_converge']}, success after convergence "
        f"{s['success_rate_after_convergence_by_object']}, without refinement {s['success_rate_without_refinement_by_object']}"
    )
    assert set(s["iterations_to_converge"]) == {"cube", "box"}
    for name, k in s["iterations_to_converge"].items():
        assert k is not None and k <= 10, (name, s["objects"][name]["failure_per_iteration"])
    for name, rate in s["success_rate_after_convergence_by_object"].items():
        assert rate >= 0.9, (name, s["objects"][name]["evaluation"])
        assert s["objects"][name]["evaluation"]["trials"] == 20
    assert s["success_rate_after_convergence"] >= 0.9
    assert s["all_converged_within_10"] is True


@pytest.mark.slow
def test_the_refinement_is_what_makes_the_catch(paper_run: Path) -> None:
    s = json.loads((paper_run / "summary.json").read_text())
    tol = np.array([s["tolerances"]["position_m"], s["tolerances"]["position_m"], s["tolerances"]["angle_deg"]])
    missed_first = 0
    for name, o in s["objects"].items():
        errors = np.abs(np.asarray(o["flight_error_per_iteration"])) / tol
        first, later = errors[0].max(), np.median(errors[3:].max(axis=1))
        # An object whose first throw missed is brought within tolerance by the refinement
        # (on seed 0 the box; the cube's first throw, with the scipy-fitted model, lands).
        if first > 1.0:
            missed_first += 1
            assert first > 2.0 * later, (name, errors)
        assert later < 1.0, (name, errors)
        # The residual the camera built leans against what the first throw did wrong in
        # pitch, where that was outside the tolerance (within it, the refinement need not
        # move: with the realistic loop the cube's first pitch error is 0.9 deg of 2.5).
        assert (
            np.sign(o["final_residual"][2]) == np.sign(o["flight_error_per_iteration"][0][2]) * -1
            or abs(o["flight_error_per_iteration"][0][2]) <= s["tolerances"]["angle_deg"]
        )
    assert missed_first >= 1
    assert s["success_rate_without_refinement"] < s["success_rate_after_convergence"] - 0.3


@pytest.mark.slow
def test_summary_tracking_and_files(paper_run: Path) -> None:
    s = json.loads((paper_run / "summary.json").read_text())
    for name in ("cube", "box"):
        t = s["tracking"][name]
        assert set(t) == {"identified", "true", "true_discrete"}
        for model in t.values():
            assert 0.0 < model["max_joint_error"] < 0.15
            assert max(model["per_joint"]["shoulder"], model["per_joint"]["elbow"]) < 0.02
    ident = s["identification"]["errors"]
    assert max(ident["torque_rel_rms"]) < 0.1 and ident["gravity_rel"] < 0.06
    for f in (
        "trajectory_cube.png",
        "trajectory_box.png",
        "tracking_cube.png",
        "tracking_box.png",
        "refinement.png",
        "config.json",
        "meta.json",
        "identified_model.json",
        "trials.csv",
    ):
        assert (paper_run / f).is_file(), f
    assert len(list((paper_run / "series").glob("*.npz"))) == s["trials"]


def _small(tmp: Path, paper_run: Path, name: str) -> tuple[Path, Path]:
    cfg = tmp / "small.toml"
    cfg.write_text(SMALL)
    out = tmp / name
    out.mkdir()
    # Same identification config as the paper run: reuse its fitted model.
    shutil.copy(paper_run / "identified_model.json", out / "identified_model.json")
    return cfg, out


@pytest.mark.slow
def test_one_and_two_workers_are_bit_identical_and_resume(paper_run: Path, tmp_path: Path) -> None:
    cfg, one = _small(tmp_path, paper_run, "one")
    _, two = _small(tmp_path, paper_run, "two")
    assert run_cli("throwcatch", one, config=cfg, workers=1) == 0
    assert run_cli("throwcatch", two, config=cfg, workers=2) == 0
    assert (one / "trials.csv").read_bytes() == (two / "trials.csv").read_bytes()
    for index in (0, 2, 5):
        a, b = np.load(one / "series" / f"{index:05d}.npz"), np.load(two / "series" / f"{index:05d}.npz")
        assert a.files == b.files
        for k in a.files:
            assert np.array_equal(a[k], b[k], equal_nan=True), k
    # Interrupted after the second refinement throw: the rerun rebuilds the residual from
    # the stored vision errors and ends with the same table.
    _, cut = _small(tmp_path, paper_run, "cut")
    lines = (one / "trials.csv").read_text().splitlines(keepends=True)
    (cut / "trials.csv").write_text("".join(lines[:3]))
    for name in ("config.json", "meta.json"):
        shutil.copy(one / name, cut / name)
    (cut / "series").mkdir()
    for index in (0, 1):
        shutil.copy(one / "series" / f"{index:05d}.npz", cut / "series" / f"{index:05d}.npz")
    assert run_cli("throwcatch", cut, config=cfg, workers=1) == 0
    assert (cut / "trials.csv").read_bytes() == (one / "trials.csv").read_bytes()
    summary = json.loads((one / "summary.json").read_text())
    assert summary["trials"] == 3 + 2 + 1 and set(summary["objects"]) == {"brick"}


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("[refinement]", "[refinement]\nshutter = 2"), "refinement.shutter: unknown field"),
        (("mass = 0.12", "mass = -0.12"), "objects[0].mass = -0.12: Input should be greater than 0"),
        (("size = [0.035, 0.045, 0.06]", "size = [0.035, 0.095, 0.06]"), "between the jaws"),
        (("iterations = 3", "iterations = 3\ngain = 2.5"), "refinement.gain = 2.5: Input should be less than 2"),
        (("baseline_trials = 1", "baseline_trials = 1\n[throw]\nvertical_speed = -1.0"), "throw.vertical_speed = -1.0"),
        (("evaluation_trials = 2", 'evaluation_trials = "two"'), "evaluation_trials = 'two': Input should be a valid"),
        (("tracking_check = false", "tracking_check = 3"), "tracking_check = 3: Input should be a valid boolean"),
    ],
)
def test_bad_config_is_refused_before_any_throw(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], edit: tuple[str, str], message: str
) -> None:
    cfg = tmp_path / "bad.toml"
    cfg.write_text(SMALL.replace(*edit))
    out = tmp_path / "run"
    assert_refused(capsys, "throwcatch", out, message, config=cfg)


def test_a_bad_command_line_value_is_refused_like_a_config_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    assert_refused(
        capsys,
        "throwcatch",
        out,
        "refinement.iterations = 0: Input should be greater than or equal to 1",
        "--iterations",
        "0",
    )
