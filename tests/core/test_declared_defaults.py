"""Every chosen default is declared: each leaf of a built-in experiment's config model is
either declared (``Calibrated``: physical, paper, fitted or numerical, with its seeds, its
exposure and the paper's value where the paper gives one) or named a run setting (what to
run, not how anything behaves) with its reason; a declared value is the config's default.
A default added without its declaration makes the check fail (shown on a toy model)."""

from __future__ import annotations

import importlib
from typing import Any

import pytest
from pydantic import BaseModel

from regrasp.core.calibration import FIRST_BLOCK, Calibrated
from regrasp.core.declared_defaults import config_leaves, declared_names, default_of, undeclared
from regrasp.experiments import registry

BUILTINS = ("inhand", "throwcatch", "scoop", "fourfinger", "spin")


def _flat(value: object) -> list[object]:
    return list(value) if isinstance(value, tuple | list) else [value]


@pytest.mark.parametrize("name", BUILTINS)
def test_every_default_is_declared_or_a_run_setting(name: str) -> None:
    e = registry.get(name)
    settings = importlib.import_module(f"regrasp.experiments.{name}.calibration").RUN_SETTINGS
    assert undeclared(e.config_model(), e.calibration, settings) == []
    assert all(reason.strip() for reason in settings.values())


@pytest.mark.parametrize("name", BUILTINS)
def test_a_declared_list_of_fields_holds_their_defaults(name: str) -> None:
    """A declaration ``"a, b"`` of config fields holds their defaults, flattened, in order."""
    e = registry.get(name)
    config = e.config_model()
    fields = type(config).model_fields
    for p in e.calibration:
        parts = [part.strip() for part in p.name.split(",")]
        if len(parts) < 2 or not all(part.split(".")[0] in fields for part in parts):
            continue
        expected = [v for part in parts for v in _flat(default_of(config, part))]
        assert _flat(p.value) == expected, (name, p.name)


class _Section(BaseModel):
    gain: float = 2.0
    limit: float = 5.0


class _Toy(BaseModel):
    seed: int = 0
    section: _Section = _Section()
    lag: float = 0.01


def test_an_undeclared_default_fails_the_check() -> None:
    declared = [
        Calibrated("section.gain", 2.0, "1/s", "fitted", "tuned on seed 0", (0,)),
        Calibrated("section.limit, lag", (5.0, 0.01), "N m, s", "physical", "the motor's"),
    ]
    settings = {"seed": "the campaign's seed"}
    assert [p for p, _ in config_leaves(_Toy())] == ["seed", "section.gain", "section.limit", "lag"]
    assert declared_names(declared) == {"section.gain", "section.limit", "lag"}
    assert undeclared(_Toy(), declared, settings) == []
    # A chosen default nobody declared: the check names it.
    assert undeclared(_Toy(), declared[:1], settings) == ["section.limit", "lag"]
    assert undeclared(_Toy(), declared, {}) == ["seed"]
    # A whole section named as a run setting covers its fields, and only those.
    assert undeclared(_Toy(), [], {"section.": "x", "seed": "x"}) == ["lag"]


def test_a_new_default_in_a_builtin_config_is_caught() -> None:
    """The in-hand config with one more chosen default in its judge: the built-in check fails."""
    from regrasp.experiments.inhand import calibration
    from regrasp.experiments.inhand.config import InHandConfig, JudgeSection

    class JudgeWithMore(JudgeSection):
        min_hold_deg: float = 3.0

    class ConfigWithMore(InHandConfig):
        judge: JudgeWithMore = JudgeWithMore()

    base: Any = InHandConfig()
    assert undeclared(base, calibration.CALIBRATION, calibration.RUN_SETTINGS) == []
    grown: Any = ConfigWithMore()
    assert undeclared(grown, calibration.CALIBRATION, calibration.RUN_SETTINGS) == ["judge.min_hold_deg"]


def test_the_refits_after_the_first_block_are_declared_exposed() -> None:
    """The known cases of issue 22, from the history (commit ids in each note)."""
    exposed = {
        name: {p.name: p.exposed for p in registry.get(name).calibration} for name in ("inhand", "scoop", "fourfinger")
    }
    for field in ("controller.squeeze", "controller.catch_lead_time", "controller.max_joint_rate"):
        assert exposed["inhand"][field] == FIRST_BLOCK, field
    assert exposed["scoop"]["settings.TABLE_II_THUMB_GAINS"] == FIRST_BLOCK
    assert exposed["scoop"]["TABLE_II.thumb_gains"] == FIRST_BLOCK
    assert exposed["fourfinger"]["kf"] == (100,)
    assert exposed["fourfinger"]["approach_force, approach_time, approach_damping"] == (100, 101, 102)
    # The realistic servo was refitted on a branch that had run no seed of the first block.
    assert exposed["inhand"]["controller.kp"] == ()


def test_the_native_constants_declared_are_the_controllers_defaults() -> None:
    """Constants of the Rust controllers no config field exposes, declared by name."""
    from regrasp import _native

    values = {p.name: p.value for name in ("inhand", "spin") for p in registry.get(name).calibration}
    assert values["InHandConfig.max_camera_age_ns"] == _native.InHandController.defaults(0.05)["max_camera_age_ns"]
    spin = _native.SpinController.defaults()
    key = "SpinConfig.catch_squeeze, SpinConfig.stall_rate, SpinConfig.max_free_rotation"
    assert values[key] == (spin["catch_squeeze"], spin["stall_rate"], spin["max_free_rotation"])
    gait = _native.GaitingController.defaults()
    assert values["GaitingConfig.max_step"] == pytest.approx(25.0) and values[
        "GaitingConfig.tolerance"
    ] == pytest.approx(0.3)
    step = sum(gait[k] for k in ("reposition_time", "close_time", "turn_time", "open_time", "measure_time"))
    assert values["GaitingConfig step: reposition_time + close_time + turn_time + open_time + measure_time"] == (
        pytest.approx(step)
    )
