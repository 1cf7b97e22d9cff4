"""The fault campaign of each experiment on a small subset, and what each controller does
on a faulty sensor in a whole trial:

* in-hand: a NaN camera frame is refused on the tick it arrives and the controller is in
  its fault phase (a safe stop: the references frozen) from that tick on, commanding
  within the torque limit; a stale camera makes no wild command either;
* throw and catch: the same for a NaN frame while it observes the object's start;
* scoop: a 0.2 rad encoder spike and a stuck encoder give commands within the limit;
* every experiment: 20 overrunning ticks in a row make the loop's safe stop;
* no trial crashes; the no-fault row is the nominal campaign's verdicts (the oracle: the
  same trials run by the experiment itself); one and two workers give the same files.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from regrasp.cli import main
from regrasp.experiments.fault_campaign import load_fault_file, run_fault_campaign
from regrasp.experiments.registry import get
from regrasp.faults.spec import CameraFault, Faults

NAN_FRAME = """
[[fault]]
name = "camera NaN"
[[fault.camera]]
kind = "nan"
start = {start}
duration = {duration}
"""
OVERRUNS = """
[[fault]]
name = "30 overruns"
[fault.timing]
compute = 0.0009
budget = 0.0008
policy = "fault"
start = {start}
duration = 0.030
"""
SPIKE = """
[[fault]]
name = "spike"
[[fault.encoders]]
kind = "spike"
channel = 0
offset = 0.2
start = {start}
duration = 0.001

[[fault]]
name = "stuck"
[[fault.encoders]]
kind = "stuck"
channel = 2
start = {start}
duration = 0.020
"""


def _rows(path: Path) -> list[dict[str, str]]:
    with (path / "trials.csv").open() as f:
        return list(csv.DictReader(f))


def _check_summary(summary: dict[str, object], trials: int) -> dict[str, dict[str, object]]:
    faults = summary["faults"]
    assert isinstance(faults, dict)
    assert summary["crashes"] == 0
    for name, row in faults.items():
        assert row["trials"] == trials, name
        assert row["crashes"] == 0, name
        assert row["max_command_ratio"] is not None and row["max_command_ratio"] <= 1.0 + 1e-12, name
    return faults


def test_inhand_fault_campaign(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "faults.toml"
    path.write_text("trials = 3\n" + NAN_FRAME.format(start=0.025, duration=0.03) + OVERRUNS.format(start=0.025))
    out = tmp_path / "one"
    assert main(["run", "inhand", "--faults", str(path), "--out", str(out), "--workers", "1", "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "camera NaN" in printed and "crashes: 0" in printed
    summary = json.loads((out / "summary.json").read_text())
    faults = _check_summary(summary, 3)
    # The no-fault row: the verdicts of the same trials run by the experiment itself.
    inhand = get("inhand")
    config, _ = inhand.load_config(None)
    nominal = [type(inhand).trial_fn(s.params, s.seed).success for s in inhand.fault_specs(config, 3, tmp_path)]
    assert faults["none"]["successes"] == sum(nominal) and faults["none"]["safe_stops"] == 0
    # Every NaN frame is refused once and ends in the safe stop; the overruns fault the loop.
    assert faults["camera NaN"]["safe_stops"] == 3 and faults["camera NaN"]["refused_ticks"] == 3
    assert faults["30 overruns"]["safe_stops"] == 3 and faults["30 overruns"]["overruns"] == 3 * 20
    rows = _rows(out)
    assert {r["safe_stop_cause"] for r in rows if r["fault"] == "30 overruns"} == {"overruns"}
    # Two workers: the same files.
    two = tmp_path / "two"
    assert main(["run", "inhand", "--faults", str(path), "--out", str(two), "--workers", "2", "--quiet"]) == 0
    assert (two / "trials.csv").read_bytes() == (out / "trials.csv").read_bytes()
    # Another fault file is another campaign: refused in the same directory.
    path.write_text("trials = 2\n" + NAN_FRAME.format(start=0.025, duration=0.03))
    assert main(["run", "inhand", "--faults", str(path), "--out", str(out), "--quiet"]) == 2


def test_an_inhand_nan_frame_is_a_safe_stop_within_the_tick_it_arrives() -> None:
    from regrasp.experiments.inhand.trial import run_trial

    inhand = get("inhand")
    config, _ = inhand.load_config(None)
    spec = inhand.sample_specs(config, 1)[0]
    trial = spec.params.model_copy(
        update={"faults": Faults(camera=(CameraFault(kind="nan", start=0.03, duration=0.02),))}
    )
    result = run_trial(trial, spec.seed)
    s = result.series
    seen_nan = np.flatnonzero(np.isnan(s["camera_theta"]) & (s["t"] > 0))
    first = int(seen_nan[0])
    fault = 5  # the in-hand Phase::Fault
    assert (s["phase"][:first] != fault).all()
    assert (s["phase"][first:] == fault).all(), "the safe stop holds from the tick the NaN frame arrives"
    torque = np.column_stack([s[f"tau_{j}"] for j in ("left1", "left2", "right1", "right2")])
    assert np.isfinite(torque).all() and np.abs(torque).max() <= config.controller.torque_limit
    assert result.metrics["refused_ticks"] == 1 and result.metrics["safe_stop"] is True


def test_a_stale_inhand_camera_commands_within_the_limit() -> None:
    from regrasp.experiments.inhand.trial import run_trial

    inhand = get("inhand")
    config, _ = inhand.load_config(None)
    spec = inhand.sample_specs(config, 1)[0]
    for kind in ("drop", "freeze"):
        faults = Faults(camera=(CameraFault(kind=kind, start=0.022, duration=0.08),))  # type: ignore[arg-type]
        result = run_trial(spec.params.model_copy(update={"faults": faults}), spec.seed)
        assert result.metrics["max_command_ratio"] <= 1.0 and result.metrics["refused_ticks"] == 0
        assert result.metrics["frames_faulted"] > 50


def test_a_throwcatch_nan_frame_is_a_safe_stop_that_holds_the_arm() -> None:
    from regrasp.experiments.throwcatch.config import ThrowCatchConfig
    from regrasp.experiments.throwcatch.trial import run_trial
    from regrasp.experiments.throwcatch.vision import ZERO
    from regrasp.plants import vx300s

    e = ThrowCatchConfig()
    trial = e.trial(e.objects[0], residual=ZERO, randomize_grasp=False, model_parameters=None, model="true")
    faults = Faults(camera=(CameraFault(kind="nan", start=0.10, duration=0.04),))
    result = run_trial(trial.model_copy(update={"faults": faults}), 3)
    s = result.series
    fault = 5  # the throw-and-catch Phase::Fault
    first = int(np.flatnonzero(s["phase"] == fault)[0])
    assert (s["phase"][first:] == fault).all()
    # The tick the first NaN frame becomes visible (exposure + latency) is the safe stop's.
    exposed = s["frame_t"][(s["frame_t"] >= 0.10) & (s["frame_t"] < 0.14)][0]
    visible_tick = np.ceil(round((exposed + trial.camera.latency) * 1e9) / 1e6) * 1e-3
    assert s["t"][first] == pytest.approx(visible_tick, abs=1e-9)
    torque = np.column_stack([s[f"torque_{j}"] for j in vx300s.ARM_JOINTS])
    assert np.isfinite(torque).all() and (np.abs(torque) <= np.asarray(vx300s.TORQUE_LIMITS)).all()
    assert result.metrics["refused_ticks"] == 1 and "camera.x must be finite" in str(result.metrics["first_refusal"])
    assert not result.success


@pytest.mark.slow
def test_throwcatch_fault_campaign(tmp_path: Path) -> None:
    path = tmp_path / "faults.toml"
    path.write_text("trials = 2\n" + NAN_FRAME.format(start=0.10, duration=0.04) + OVERRUNS.format(start=0.30))
    throwcatch = get("throwcatch")
    config, _ = throwcatch.load_config(None, {"refinement": {"iterations": 4}})
    _, summary = run_fault_campaign(throwcatch, config, load_fault_file(path), tmp_path / "run")
    faults = _check_summary(summary, 2)
    assert faults["camera NaN"]["safe_stops"] == 2 and faults["camera NaN"]["successes"] == 0
    assert faults["30 overruns"]["safe_stops"] == 2 and faults["30 overruns"]["overruns"] == 2 * 20


def test_scoop_fault_campaign(tmp_path: Path) -> None:
    path = tmp_path / "faults.toml"
    path.write_text("trials = 2\n" + SPIKE.format(start=0.010) + OVERRUNS.format(start=0.010))
    scoop = get("scoop")
    config, _ = scoop.load_config(None)
    _, summary = run_fault_campaign(scoop, config, load_fault_file(path), tmp_path / "run")
    faults = _check_summary(summary, 2)
    assert faults["30 overruns"]["safe_stops"] == 2 and faults["30 overruns"]["successes"] == 0
    rows = _rows(tmp_path / "run")
    assert all(int(r["readings_faulted"]) == 1 for r in rows if r["fault"] == "spike")
    assert all(int(r["readings_faulted"]) == 20 for r in rows if r["fault"] == "stuck")
