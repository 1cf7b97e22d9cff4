"""The in-hand experiment on the rapier engine (``engine = "rapier"``): bad input, and the
cube's motion through the rotation against MuJoCo's on the same trial."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from regrasp._native import RapierInHandPlant
from regrasp.experiments.inhand import InHandConfig, run_trial
from regrasp.experiments.inhand.config import PAPER_OBJECTS, PAPER_SETTINGS

ROTATING = 1


def test_an_unknown_engine_is_refused_with_the_engines_listed() -> None:
    with pytest.raises(ValidationError) as e:
        InHandConfig(engine="bullet")
    message = str(e.value)
    assert "engine" in message and "'mujoco'" in message and "'rapier'" in message


def test_rapier_refuses_the_image_camera() -> None:
    with pytest.raises(ValidationError, match="camera.mode 'image' renders MuJoCo's scene"):
        InHandConfig(engine="rapier", camera={"mode": "image"})
    assert InHandConfig(camera={"mode": "image"}).engine == "mujoco"


def test_the_rapier_plant_names_bad_input() -> None:
    plant = RapierInHandPlant(0.0502, 0.06)
    with pytest.raises(ValueError, match="torque.left1 = NaN is not finite"):
        plant.set_torque([np.nan, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="torque"):
        plant.set_torque([0.0, 0.0])
    with pytest.raises(ValueError, match="cube.mass"):
        RapierInHandPlant(0.05, -1.0)
    plant.advance(1_000_000)
    with pytest.raises(ValueError, match="before the plant's time"):
        plant.advance(0)


@pytest.mark.parametrize("obj", PAPER_OBJECTS[:2], ids=lambda o: o.name)
def test_rotation_agrees_with_mujoco(obj: object) -> None:
    """Through the rotation phase the cube's turned angle on rapier stays within 5 deg of
    MuJoCo's on the same trial and seed, and its centre within 1 mm (the engines share the
    controller, the sensors and the random draws)."""
    series = {}
    for engine in ("mujoco", "rapier"):
        e = InHandConfig(engine=engine, duration=0.03)
        trial = e.trial(obj, PAPER_SETTINGS[0])  # type: ignore[arg-type]
        series[engine] = run_trial(trial, 7).series
    m, r = series["mujoco"], series["rapier"]
    rot = (m["phase"] == ROTATING) & (r["phase"] == ROTATING)
    assert rot.sum() >= 10
    turned_m = np.degrees(m["theta"] - m["theta"][0])
    turned_r = np.degrees(r["theta"] - r["theta"][0])
    assert turned_m[rot][-1] > 8.0, "the cube turned"
    assert np.max(np.abs(turned_m - turned_r)[rot]) < 5.0
    assert np.max(np.hypot(m["x"] - r["x"], m["y"] - r["y"])[rot]) < 1e-3


def test_a_rapier_trial_is_bit_identical_on_rerun() -> None:
    e = InHandConfig(engine="rapier", duration=0.05)
    trial = e.trial(PAPER_OBJECTS[2], PAPER_SETTINGS[1])
    a, b = run_trial(trial, 4), run_trial(trial, 4)
    assert a.metrics == b.metrics or all(
        (x == y) or (np.isnan(x) and np.isnan(y)) for x, y in zip(a.metrics.values(), b.metrics.values())
    )
    for name in a.series:
        assert np.array_equal(a.series[name], b.series[name], equal_nan=True), name
