"""The in-hand state estimator's rule (catch_rule = "estimator") from the Python side: the
config reaching the native controller, the estimator's belief against ground truth in a
trial at a slow, late camera, determinism, and a tiny sensing sweep of the rule. The
estimator's own oracles (the paper's eq. 4, the friction closed form, the alpha-beta
filter's steady state) are in crates/control/tests/inhand_estimator.rs."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pytest

from regrasp._native import InHandController
from regrasp.core.config_errors import ConfigError
from regrasp.experiments import registry
from regrasp.experiments import sensing_sweep as sweep
from regrasp.experiments.inhand import campaign
from regrasp.experiments.inhand.config import EstimatorSection, InHandConfig
from regrasp.experiments.inhand.trial import run_trial

SLOW_CAMERA = {"fps": 120.0, "latency": 0.02}
ONE_CELL = {
    "objects": [{"name": "A", "size": 0.0502, "mass": 0.06}],
    "settings": [{"name": "E3", "cog_x": 0.086, "grasp_offset": 0.0}],
    "repetitions": 1,
}


def test_the_estimator_rule_reaches_the_native_controller_and_the_others_do_not() -> None:
    native = InHandConfig(catch_rule="estimator").native_controller_config(0.05)
    assert native["belief"] == "estimator" and native["catch_trigger"] == "predicted"
    assert native["estimator"] == EstimatorSection().native_kwargs()
    InHandController(native)  # type: ignore[arg-type]  # a config the native side accepts
    for rule in ("vision_timed", "paper"):
        assert "belief" not in InHandConfig(catch_rule=rule).native_controller_config(0.05)


def test_the_estimator_sections_defaults_are_the_native_ones() -> None:
    ours = EstimatorSection().native_kwargs()
    theirs = InHandController.defaults(0.05)["estimator"]
    assert ours.keys() == theirs.keys()
    # Degrees in the config are rounded to 9 decimals (the native 0.03 rad is 1.718873385 deg).
    for k, v in theirs.items():
        assert ours[k] == pytest.approx(v, rel=1e-9), k


def test_a_bad_estimator_value_is_refused_naming_it() -> None:
    with pytest.raises(Exception, match="camera_angle_std"):
        InHandController({"object_size": 0.05, "estimator": {"camera_angle_std": -1.0}})


def _trial(seed: int) -> Mapping[str, np.ndarray]:
    config = InHandConfig(seed=seed, catch_rule="estimator", camera=SLOW_CAMERA, **ONE_CELL)
    spec = campaign.paper_specs(config)[0]
    return run_trial(spec.params, spec.seed).series


def test_at_120_fps_and_20_ms_the_belief_tracks_the_truth_where_the_newest_frame_lags() -> None:
    # Calibration seed 20 (the estimator's seeds are 20-39).
    s = _trial(20)
    phase = s["phase"].astype(int)
    release = int(np.flatnonzero(phase == 2)[0])
    rotating = phase == 1
    belief_error = np.degrees(np.abs(s["belief_theta"] - s["theta"]))
    quarter = math.pi / 2
    frame = s["camera_theta"] + np.round((s["theta"] - s["camera_theta"]) / quarter) * quarter
    frame_error = np.degrees(np.abs(frame - s["theta"]))
    # The frame is 20-28 ms old at ~900 deg/s: over 10 deg behind at the release.
    assert frame_error[release] > 8.0
    assert belief_error[release] < 4.0
    assert np.median(belief_error[rotating]) < 2.0


def test_the_friction_aware_catch_waits_longer_than_the_held_rate() -> None:
    # Cube A at 120 fps / 20 ms, calibration seed 20: holding the rate over the tips'
    # travel predicts more turn, so the catch starts earlier and at a smaller angle.
    def catch_start(with_friction: bool) -> tuple[float, float]:
        estimator = EstimatorSection(catch_with_friction=with_friction)
        config = InHandConfig(seed=20, catch_rule="estimator", camera=SLOW_CAMERA, estimator=estimator, **ONE_CELL)
        series = run_trial(campaign.paper_specs(config)[0].params, 20).series
        k = int(np.flatnonzero(series["phase"].astype(int) == 3)[0])
        return float(series["t"][k]), float(np.degrees(series["theta"][k]))

    (t_held, theta_held), (t_friction, theta_friction) = catch_start(False), catch_start(True)
    # (Measured: 93 ms at 64.2 deg against 101 ms at 68.6 deg.)
    assert t_held <= t_friction - 0.005
    assert theta_held < theta_friction - 2.0


def test_a_trial_with_the_estimator_is_deterministic() -> None:
    a, b = _trial(21), _trial(21)
    assert a.keys() == b.keys()
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])


def test_field_settings_parse_and_bad_ones_are_refused() -> None:
    got = sweep.parse_field_settings(["inhand.catch_rule=estimator", "inhand.camera.occlusion=false", "a.b=2.5"])
    assert got == {"inhand": {"catch_rule": "estimator", "camera.occlusion": False}, "a": {"b": 2.5}}
    for bad in ("inhand=3", "catch_rule=estimator", "inhand.x"):
        with pytest.raises(ConfigError, match="EXPERIMENT.FIELD=VALUE"):
            sweep.parse_field_settings([bad])


def test_a_tiny_sensing_sweep_of_the_three_rules(tmp_path: Path) -> None:
    grid = sweep.SensingGrid((120.0,), (0.02,), (1.0,))
    inhand = registry.get("inhand")
    counts = {}
    for rule in ("estimator", "vision_timed"):
        results, summary = sweep.run_sensing_sweep(
            tmp_path / rule,
            grid=grid,
            experiments=[inhand],
            seed=20,
            fields={"inhand": {"catch_rule": rule, **ONE_CELL}},
            progress=False,
        )
        point = results[0].points[0]
        assert point.trials == 1 and summary["trials"] == 1
        assert (tmp_path / rule / "inhand" / "sensing.csv").exists()
        counts[rule] = point.successes
    # Seed 20's trial at this camera: the estimator catches it, today's rule does not
    # (its rotation holds on frames older than 25 ms; docs/strategies/inhand-estimator.md).
    assert counts == {"estimator": 1, "vision_timed": 0}
