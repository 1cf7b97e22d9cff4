"""The robustness sweep: a toy plant whose success rule is known counts every point as
the rule says, resumes to the same files and finds each factor's reach; every one of the
five strategies declares factors whose points are valid configs that move a field only
the plant reads; and the CLI runs it."""

from __future__ import annotations

import csv
import json
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, ClassVar

import pytest
from pydantic import Field

from regrasp.campaign import RunStore, TrialSpec
from regrasp.campaign.executors import ExecutorChoice, open_executor
from regrasp.cli import main
from regrasp.core.config_errors import ConfigError, StrictModel
from regrasp.core.seeds import trial_seed
from regrasp.core.trial import TrialResult
from regrasp.experiments import registry
from regrasp.experiments import robustness as sweep
from regrasp.experiments.protocol import Experiment, RobustnessFactor


class ToyPlant(StrictModel):
    mass_scale: float = Field(default=1.0, gt=0.0)
    friction: float = Field(default=0.8, gt=0.0)


class ToyConfig(StrictModel):
    seed: int = Field(default=0, ge=0)
    trials: int = Field(default=10, ge=1)
    plant: ToyPlant = ToyPlant()


def toy_succeeds(plant: ToyPlant, seed: int) -> bool:
    """The toy's rule: every trial holds up to 1.5 x its mass and down to friction 0.4;
    beyond, a fraction of the seeds fail."""
    slack = min(1.5 - plant.mass_scale, plant.friction - 0.4)
    return slack >= 0 or (seed % 1000) / 1000.0 < 0.5


def toy_trial(params: ToyPlant, seed: int) -> TrialResult:
    ok = toy_succeeds(params, seed)
    return TrialResult(key={}, success=ok, metrics={"digits": seed % 1000}, failure=None if ok else "dropped")


class ToyPlantPlugin(Experiment):
    name = "toyplant"
    paper = "A toy plant (the tests')"
    description = "holds while its mass and friction allow"
    config_model = ToyConfig
    key_columns = ("repetition",)
    metric_columns = ("digits",)
    trial_fn = toy_trial
    quick: ClassVar[dict[str, Any]] = {"trials": 20}
    robustness = (
        RobustnessFactor("mass", "plant.mass_scale", (0.5, 1.5, 2.0, 3.0)),
        RobustnessFactor("friction", "plant.friction", (1.5, 0.75, 0.5, 0.25)),
    )
    robustness_combined = (("mass", "friction"),)

    def specs(self, config: ToyConfig) -> Sequence[TrialSpec]:
        return [TrialSpec(i, {"repetition": i}, config.plant, trial_seed(config.seed, i)) for i in range(config.trials)]

    def summarize(self, config: ToyConfig, store: RunStore) -> dict[str, Any]:
        return {"trials": len(store.stored())}


@pytest.fixture
def toyplant() -> Iterator[ToyPlantPlugin]:
    plugin = registry.register(ToyPlantPlugin())
    try:
        yield plugin
    finally:
        registry.unregister(plugin.name)


def test_the_toy_sweep_counts_as_its_rule_says_finds_the_reach_and_resumes(
    toyplant: ToyPlantPlugin, tmp_path: Path
) -> None:
    out = tmp_path / "toy"
    with open_executor(ExecutorChoice(), workers=1):  # in this process: the toy's trials take microseconds
        results, summary = sweep.run_robustness_sweep(toyplant, out, seed=150, progress=False)
    labels = [(r.point.factor, r.point.level) for r in results]
    assert labels[0] == ("nominal", 0) and len(results) == 1 + 4 + 4 + 4
    for r in results:
        plant = ToyPlant(**{k.split(".")[1]: v for k, v in r.point.overrides().items()})
        expected = sum(toy_succeeds(plant, trial_seed(150, i)) for i in range(20))
        assert (r.successes, r.trials) == (expected, 20), r.point
    reach = {e["factor"]: e for e in summary["reach"]}
    # Mass holds up to x1.5 (x2 fails some seeds), friction down to 0.5 of 0.8 = 0.4.
    assert (reach["mass"]["low"], reach["mass"]["high"]) == (0.5, 1.5)
    assert (reach["friction"]["low"], reach["friction"]["high"]) == (0.5, 1.5)
    assert reach["mass"]["short"] == [2.0, 3.0]
    with (out / "robustness.csv").open(newline="") as f:
        assert len(list(csv.DictReader(f))) == len(results)
    for name in ("summary.json", "config.json", "robustness.md", "robustness.png", "trials.csv"):
        assert (out / name).is_file(), name
    assert "x0.5 .. x1.5" in (out / "robustness.md").read_text()
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.suffix in (".csv", ".json", ".md")}
    with open_executor(ExecutorChoice(), workers=1):
        again = sweep.run_robustness_sweep(toyplant, out, seed=150, progress=False)[1]
    assert again == summary
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.suffix in (".csv", ".json", ".md")} == before
    with pytest.raises(Exception, match="holds another robustness sweep"):
        sweep.run_robustness_sweep(toyplant, out, seed=151, progress=False)


@pytest.mark.slow
def test_the_cli_runs_the_sweep_and_draws_the_comparison(toyplant: ToyPlantPlugin, tmp_path: Path) -> None:
    out = tmp_path / "sweeps"
    code = main(["sweep", "robustness", "toyplant", "--out", str(out), "--seed", "150", "--quiet", "--workers", "1"])
    assert code == 0
    assert json.loads((out / "toyplant" / "summary.json").read_text())["experiment"] == "toyplant"
    assert (out / "comparison.png").is_file()
    table = (out / "comparison.md").read_text()
    assert "| toyplant | mass | 20/20 | x0.5 .. x1.5 |" in table and "| toyplant | friction |" in table


@pytest.mark.parametrize("name", ["inhand", "throwcatch", "scoop", "fourfinger", "spin"])
def test_every_strategy_declares_factors_whose_points_are_valid_plants(name: str) -> None:
    experiment = registry.get(name)
    assert experiment.robustness, f"{name} declares no robustness factors"
    base = dict(experiment.quick)
    nominal, _ = experiment.load_config(None, base)
    points = sweep.plan_points(experiment, nominal)
    assert {p.factor for p in points} >= {f.name for f in experiment.robustness}
    for p in points:
        config = sweep.point_config(experiment, base, p)
        for field, value, _ in p.fields:
            got = config
            for part in field.split("."):
                got = getattr(got, part)
            assert float(got) == pytest.approx(value), (p.label(), field)
            # A factor moves the plant (or a sensor), never what the controller is told.
            assert not field.startswith("controller."), field


def test_a_factor_the_config_refuses_is_an_error_naming_the_point(toyplant: ToyPlantPlugin) -> None:
    bad = sweep.Point("mass", 0, -1.0, (("plant.mass_scale", -1.0, 1.0),))
    with pytest.raises(ConfigError, match=r"(?s)toyplant at mass x-1.*plant\.mass_scale"):
        sweep.point_config(toyplant, {}, bad)


@pytest.mark.slow
def test_the_sweep_on_dask_writes_the_pools_files(toyplant: ToyPlantPlugin, tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    pool = sweep.run_robustness_sweep(toyplant, tmp_path / "pool", seed=150, factors=["mass"], progress=False)[1]
    with open_executor(ExecutorChoice("dask"), workers=2):
        dask = sweep.run_robustness_sweep(toyplant, tmp_path / "dask", seed=150, factors=["mass"], progress=False)[1]
    assert dask == pool and [p["factor"] for p in pool["points"]] == ["nominal"] + ["mass"] * 4
    for name in ("trials.csv", "robustness.csv", "robustness.md", "summary.json"):
        assert (tmp_path / "dask" / name).read_bytes() == (tmp_path / "pool" / name).read_bytes(), name
