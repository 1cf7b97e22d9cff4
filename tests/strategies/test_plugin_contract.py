"""The plug-in contract, checked alike for every registered experiment (the project's
five and the toy of ``tests/_toy_strategy.py``, written against the public API only):

* the config round-trips through TOML;
* a bad config file (an unknown field, a wrong type, a value out of range) exits 2
  naming the field, and writes no trial;
* ``--faults`` with a one-fault file runs and reports the fault;
* a campaign cut after some of its trials resumes to the same files as one run whole;
* one and two workers give the same files;
* the judge's verdict does not change when the series the controller wrote are
  scrambled (a judge that watches the plant during the trial says so instead);
* a shared option a plug-in declares unsupported is refused with its reason.

The campaigns are each experiment's ``quick`` one, on development seed 150.
"""

from __future__ import annotations

import csv
import json
import math
import shutil
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import pytest
import tomli_w

import _toy_strategy as toy
from _cli import run_cli
from regrasp.experiments import registry
from regrasp.experiments.fault_campaign import NOMINAL
from regrasp.experiments.protocol import Experiment

SEED = 150
NAMES = [*registry.names(), toy.ToyPlugin.name]
# Files a run writes that say how and when it ran, not what it found.
RUN_METADATA = {"meta.json"}


@pytest.fixture(autouse=True)
def toy_registered() -> Iterator[None]:
    registry.register(toy.ToyPlugin(), replace=True)
    yield
    registry.unregister(toy.ToyPlugin.name)


def _quick_file(experiment: Experiment, tmp: Path, **extra: Any) -> Path:
    path = tmp / f"{experiment.name}.toml"
    path.write_text(tomli_w.dumps({**experiment.quick, **extra}))
    return path


def _files(root: Path) -> dict[str, bytes]:
    """Every file of a run directory but its run metadata and pictures, by relative path."""
    return {
        str(p.relative_to(root)): p.read_bytes()
        for p in sorted(root.rglob("*"))
        if p.is_file() and p.name not in RUN_METADATA and p.suffix not in (".png", ".mp4")
    }


def _without_none(data: Any) -> Any:
    """A config dump TOML can hold (it has no null: a None is the field's default)."""
    if isinstance(data, Mapping):
        return {k: _without_none(v) for k, v in data.items() if v is not None}
    if isinstance(data, list):
        return [_without_none(v) for v in data]
    return data


@pytest.mark.parametrize("name", NAMES)
def test_the_config_round_trips_through_toml(name: str, tmp_path: Path) -> None:
    experiment = registry.get(name)
    config, _ = experiment.load_config(None, {**experiment.quick, "seed": SEED})
    path = tmp_path / "config.toml"
    path.write_text(tomli_w.dumps(_without_none(config.model_dump(mode="json"))))
    again, text = experiment.load_config(path)
    assert again == config
    assert text == path.read_text()


@pytest.mark.parametrize(
    ("line", "named"),
    [("no_such_field = 1", "no_such_field"), ('seed = "soon"', "seed"), ("seed = -1", "seed")],
    ids=["unknown field", "wrong type", "out of range"],
)
@pytest.mark.parametrize("name", NAMES)
def test_a_bad_config_exits_2_naming_the_field(
    name: str, line: str, named: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(line + "\n")
    out = tmp_path / "run"
    assert run_cli(name, out, seed=None, config=path) == 2
    err = capsys.readouterr().err
    assert named in err and "invalid config" in err
    assert not (out / "trials.csv").exists()


ONE_FAULT = """
trials = 1

[[fault]]
name = "overrun"
[fault.timing]
compute = 0.003
budget = 0.0005
policy = "record"
start = 0.0
duration = 0.006
"""


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_a_one_fault_file_runs_and_reports(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    experiment = registry.get(name)
    faults = tmp_path / "faults.toml"
    faults.write_text(ONE_FAULT)
    out = tmp_path / "faults"
    code = run_cli(name, out, "--faults", str(faults), seed=SEED, config=_quick_file(experiment, tmp_path))
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    per_fault = summary["faults"]
    assert per_fault[NOMINAL]["trials"] == per_fault["overrun"]["trials"] == 1
    # Every tick of the span overran its budget and was counted (policy "record").
    assert per_fault["overrun"]["overruns"] >= 1 and per_fault[NOMINAL]["overruns"] == 0
    assert summary["crashes"] == 0
    assert "overrun" in capsys.readouterr().out


_WHOLE: dict[str, Path] = {}


def _whole_run(name: str, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The quick campaign of ``name`` run whole on one worker (once per session)."""
    if name not in _WHOLE:
        root = tmp_path_factory.mktemp(f"whole-{name}")
        config = _quick_file(registry.get(name), root)
        assert run_cli(name, root / "run", seed=SEED, config=config, workers=1) == 0
        _WHOLE[name] = root
    return _WHOLE[name]


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_a_cut_campaign_resumes_to_the_same_files(name: str, tmp_path_factory: pytest.TempPathFactory) -> None:
    whole = _whole_run(name, tmp_path_factory)
    cut = tmp_path_factory.mktemp(f"cut-{name}") / "run"
    shutil.copytree(whole / "run", cut)
    # Cut after the first half of the trials: their rows and series stay, the rest goes.
    with (cut / "trials.csv").open() as f:
        rows = list(csv.reader(f))
    header, kept, dropped = rows[0], rows[1 : 1 + (len(rows) - 1) // 2], rows[1 + (len(rows) - 1) // 2 :]
    assert dropped, "the quick campaign has more than one trial"
    with (cut / "trials.csv").open("w", newline="") as f:
        csv.writer(f).writerows([header, *kept])
    for row in dropped:
        (cut / "series" / f"{int(row[0]):05d}.npz").unlink(missing_ok=True)
    (cut / "summary.json").unlink()
    config = whole / f"{name}.toml"
    assert run_cli(name, cut, seed=SEED, config=config, workers=1) == 0
    assert _files(cut) == _files(whole / "run")


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_one_and_two_workers_give_the_same_files(name: str, tmp_path_factory: pytest.TempPathFactory) -> None:
    whole = _whole_run(name, tmp_path_factory)
    two = tmp_path_factory.mktemp(f"two-{name}") / "run"
    assert run_cli(name, two, seed=SEED, config=whole / f"{name}.toml", workers=2) == 0
    assert _files(two) == _files(whole / "run")


def _same(a: Mapping[str, Any], b: Mapping[str, Any]) -> bool:
    def eq(x: Any, y: Any) -> bool:
        return bool(x == y) or (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y))

    return a.keys() == b.keys() and all(eq(a[k], b[k]) for k in a)


@pytest.mark.parametrize("name", NAMES)
def test_the_verdict_ignores_what_the_controller_recorded(name: str) -> None:
    experiment = registry.get(name)
    config, _ = experiment.load_config(None, {**experiment.quick, "seed": SEED})
    spec = experiment.sample_specs(config, 1)[0]
    result = type(experiment).trial_fn(spec.params, spec.seed)
    truth = experiment.judge_series(spec.params, result.series)
    if truth is None:
        # A judge that watches the plant during the trial never sees the series: it says so.
        assert experiment.online_judge, f"{name}: judge_series gives None but online_judge gives no reason"
        return
    assert (truth.success, truth.failure) == (result.success, result.failure)
    written = [k for k in result.series if k != "t" and k.startswith(experiment.controller_columns)]
    assert written, f"{name}: controller_columns {experiment.controller_columns} name no recorded series"
    for seed in range(3):
        rng = np.random.default_rng(seed)
        doctored = {**result.series, **{k: rng.uniform(-1e3, 1e3, result.series[k].shape) for k in written}}
        verdict = experiment.judge_series(spec.params, doctored)
        assert verdict is not None
        assert (verdict.success, verdict.failure) == (truth.success, truth.failure)
        assert _same(verdict.measured, truth.measured)


class ToyWithoutFaults(toy.ToyPlugin):
    name: ClassVar[str] = "toynofaults"
    unsupported: ClassVar[Mapping[str, str]] = {"faults": "its hinge has no fault model yet"}


def test_an_unsupported_shared_option_is_refused_with_its_reason(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    registry.register(ToyWithoutFaults())
    try:
        faults = tmp_path / "faults.toml"
        faults.write_text(ONE_FAULT)
        assert run_cli("toynofaults", tmp_path / "run", "--faults", str(faults), seed=SEED) == 2
    finally:
        registry.unregister("toynofaults")
    assert "toynofaults does not support --faults: its hinge has no fault model yet" in capsys.readouterr().err
    assert not (tmp_path / "run").exists()


def test_every_registered_experiment_is_checked() -> None:
    assert set(NAMES) >= {"inhand", "throwcatch", "scoop", "fourfinger", "spin", "toy"}


BUILTIN = ("inhand", "throwcatch", "scoop", "fourfinger", "spin")


@pytest.mark.parametrize("name", BUILTIN)
def test_every_strategy_package_has_the_same_modules(name: str) -> None:
    """config, trial, judge, calibration and the plug-in (experiment), named alike: the
    config model ``<Name>Config``, the plug-in's calibration its package's ``CALIBRATION``."""
    import importlib

    package = f"regrasp.experiments.{name}"
    modules = {m: importlib.import_module(f"{package}.{m}") for m in ("config", "trial", "judge", "calibration")}
    plugin = registry.get(name)
    assert type(plugin).__module__ == f"{package}.experiment"
    assert plugin.config_model.__name__.endswith("Config") and plugin.config_model.__module__ == f"{package}.config"
    assert plugin.calibration == modules["calibration"].CALIBRATION
    assert type(plugin).trial_fn.__module__ == f"{package}.trial"
