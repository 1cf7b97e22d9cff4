"""The sensing sweep across strategies: Wilson intervals against their defining equation,
the grid and its configs, every camera strategy found in the registry (a later one too),
and the sweep's point at a strategy's own camera reproducing that strategy's campaign."""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any, ClassVar

import pytest
from pydantic import Field

from _cli import run_cli
from regrasp.campaign import RunStore, StoredTrial, TrialSpec, run_campaign
from regrasp.campaign.executors import DaskExecutor, ExecutorChoice, open_executor
from regrasp.cli import main
from regrasp.core.config_errors import ConfigError, StrictModel
from regrasp.core.seeds import trial_seed
from regrasp.core.trial import TrialResult
from regrasp.experiments import registry
from regrasp.experiments import sensing_sweep as sweep
from regrasp.experiments.protocol import CameraFields, CampaignOptions, Experiment


# ----- a later camera strategy: registered by a test -----------------------------------
class ToyCamera(StrictModel):
    fps: float = Field(default=100.0, gt=0.0, le=10_000.0)
    latency: float = Field(default=0.01, ge=0.0, le=1.0)
    noise: float = Field(default=0.5, ge=0.0, le=10.0)


class ToyConfig(StrictModel):
    seed: int = Field(default=0, ge=0)
    trials: int = Field(default=10, ge=1)
    camera: ToyCamera = ToyCamera()


def toy_succeeds(camera: ToyCamera, seed: int) -> bool:
    """The toy's rule: the seed's last digits against a budget the camera spends."""
    budget = 1.0 - 5.0 * camera.latency - 1.0 / camera.fps - 0.2 * camera.noise
    return (seed % 1000) / 1000.0 < budget


def toy_trial(params: ToyCamera, seed: int) -> TrialResult:
    ok = toy_succeeds(params, seed)
    return TrialResult(key={}, success=ok, metrics={"digits": seed % 1000}, failure=None if ok else "late")


class ToyCameraPlugin(Experiment):
    name = "toycam"
    paper = "A toy camera strategy (the tests')"
    description = "succeeds when the camera leaves enough budget"
    config_model = ToyConfig
    key_columns = ("repetition",)
    metric_columns = ("digits",)
    trial_fn = toy_trial
    quick: ClassVar[dict[str, Any]] = {"trials": 6}
    camera = CameraFields(rate="camera.fps", latency="camera.latency", noise=("camera.noise",))

    def specs(self, config: ToyConfig) -> Sequence[TrialSpec]:
        return [
            TrialSpec(i, {"repetition": i}, config.camera, trial_seed(config.seed, i)) for i in range(config.trials)
        ]

    def summarize(self, config: ToyConfig, store: RunStore) -> dict[str, Any]:
        return {"trials": len(store.stored())}

    def headline_counts(self, config: ToyConfig, trials: Sequence[StoredTrial]) -> tuple[int, int]:
        counted = [t for t in trials if int(t.row["repetition"]) % 2 == 0]  # the even repetitions only
        return sum(t.success for t in counted), len(counted)


@pytest.fixture
def toycam() -> Iterator[ToyCameraPlugin]:
    plugin = registry.register(ToyCameraPlugin())
    try:
        yield plugin
    finally:
        registry.unregister(plugin.name)


GRID = sweep.SensingGrid(rates_hz=(10.0, 1000.0), latencies_s=(0.0, 0.05, 0.1), noise_scales=(0.0, 2.0))


def expected_counts(point: sweep.GridPoint, trials: int, seed: int) -> tuple[int, int]:
    camera = ToyCamera(fps=point.rate_hz, latency=point.latency_s, noise=0.5 * point.noise_scale)
    even = [i for i in range(trials) if i % 2 == 0]
    return sum(toy_succeeds(camera, trial_seed(seed, i)) for i in even), len(even)


def test_every_camera_strategy_is_found_a_later_one_too(toycam: ToyCameraPlugin) -> None:
    names = [e.name for e in sweep.camera_experiments()]
    assert {"inhand", "throwcatch", "toycam"} <= set(names) and "scoop" not in names
    with pytest.raises(ConfigError, match="'scoop' is not a registered experiment with a camera"):
        sweep.camera_experiments(["scoop"])


def test_point_configs_set_the_camera_and_scale_the_noise() -> None:
    inhand, throwcatch = registry.get("inhand"), registry.get("throwcatch")
    point = sweep.GridPoint(120.0, 0.03, 4.0)
    c = sweep.point_config(inhand, {"repetitions": 1}, point)
    assert (c.camera.fps, c.camera.latency, c.repetitions) == (120.0, 0.03, 1)
    assert (c.camera.centroid_noise_px, c.camera.edge_noise_px) == pytest.approx((4 * 0.3, 4 * 0.5))
    c = sweep.point_config(throwcatch, dict(throwcatch.quick), point)
    assert (c.camera.position_noise, c.camera.rotation_noise_deg) == pytest.approx((0.004, 2.0))
    with pytest.raises(ConfigError, match=r"(?s)throwcatch at 2000 Hz.*camera\.fps = 2000.0"):
        sweep.point_config(throwcatch, {}, sweep.GridPoint(2000.0, 0.03, 1.0))
    with pytest.raises(ConfigError, match=r"latencies_s = \[-0\.1\]: every value must be >= 0"):
        sweep.SensingGrid(latencies_s=(-0.1,))


def test_the_toy_sweep_counts_every_point_as_its_rule_says_and_resumes(toycam: ToyCameraPlugin, tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    results, summary = sweep.run_sensing_sweep(out, grid=GRID, experiments=[toycam], seed=3, progress=False)
    (result,) = results
    assert [p.point for p in result.points] == GRID.points()
    for p in result.points:
        assert (p.successes, p.trials) == expected_counts(p.point, 6, 3), p.point
    # the run store holds every point's 6 trials, keyed by the camera, with common seeds
    with (out / "toycam" / "trials.csv").open(newline="") as f:
        table = list(csv.DictReader(f))
    assert len(table) == 6 * len(GRID.points())
    assert {int(r["seed"]) for r in table} == {trial_seed(3, i) for i in range(6)}
    by_latency = summary["experiments"]["toycam"]["by_latency"]
    assert [e["latency_s"] for e in by_latency] == [0.0, 0.05, 0.1]
    for e in by_latency:
        mine = [p for p in result.points if p.point.latency_s == e["latency_s"]]
        assert e["successes"] == sum(p.successes for p in mine) and e["trials"] == 3 * 4
        assert e["ci95"] == pytest.approx(list(sweep.wilson_interval(e["successes"], e["trials"])))
    with (out / "toycam" / "sensing.csv").open(newline="") as f:
        assert len(list(csv.DictReader(f))) == len(GRID.points())
    for name in ("comparison.png", "toycam/sensing.png", "summary.json", "config.json"):
        assert (out / name).is_file(), name
    before = (out / "toycam" / "trials.csv").read_bytes()
    again = sweep.run_sensing_sweep(out, grid=GRID, experiments=[toycam], seed=3, progress=False)[1]
    assert again == summary and (out / "toycam" / "trials.csv").read_bytes() == before
    with pytest.raises(Exception, match="holds another sensing sweep"):
        sweep.run_sensing_sweep(out, grid=GRID, experiments=[toycam], seed=4, progress=False)


def test_the_toy_sweep_on_dask_a_module_outside_the_package_matches_the_pool(
    toycam: ToyCameraPlugin, tmp_path: Path
) -> None:
    pytest.importorskip("distributed")
    pool = sweep.run_sensing_sweep(tmp_path / "pool", grid=GRID, experiments=[toycam], progress=False)[1]
    with open_executor(ExecutorChoice("dask"), workers=2):
        dask = sweep.run_sensing_sweep(tmp_path / "dask", grid=GRID, experiments=[toycam], progress=False)[1]
    assert dask == pool
    for name in ("trials.csv", "sensing.csv"):
        assert (tmp_path / "dask" / "toycam" / name).read_bytes() == (tmp_path / "pool" / "toycam" / name).read_bytes()


class ToyStagedPlugin(ToyCameraPlugin):
    """The toy in two stages: a probe, then final trials whose rule depends on how many
    probe trials succeeded (so they cannot be listed up front), and a shared file the
    run makes once per run directory (as the throw-and-catch identification)."""

    name = "toystaged"
    key_columns = ("stage", "repetition")
    sweep_shared_files = ("shared.json",)

    def expected_trials(self, config: ToyConfig) -> int:
        return 2 * config.trials

    def run(self, config: ToyConfig, store: RunStore, options: CampaignOptions) -> None:
        shared = store.root / "shared.json"
        if not shared.exists():
            shared.write_text(json.dumps({"made_at_fps": config.camera.fps}))
        n = config.trials
        probe = [
            TrialSpec(i, {"stage": "probe", "repetition": i}, config.camera, trial_seed(config.seed, i))
            for i in range(n)
        ]
        run_campaign(probe, toy_trial, store, progress=False)
        passed = sum(t.success for t in store.stored().values() if t.index < n)
        final = config.camera.model_copy(update={"latency": config.camera.latency * (1 + passed) / (1 + n)})
        specs = [
            TrialSpec(n + i, {"stage": "final", "repetition": i}, final, trial_seed(config.seed, n + i))
            for i in range(n)
        ]
        run_campaign(specs, toy_trial, store, progress=False)

    def headline_counts(self, config: ToyConfig, trials: Sequence[StoredTrial]) -> tuple[int, int]:
        counted = [t for t in trials if t.row["stage"] == "final"]
        return sum(t.success for t in counted), len(counted)


def expected_staged(point: sweep.GridPoint, n: int, seed: int) -> tuple[int, int]:
    camera = ToyCamera(fps=point.rate_hz, latency=point.latency_s, noise=0.5 * point.noise_scale)
    passed = sum(toy_succeeds(camera, trial_seed(seed, i)) for i in range(n))
    final = camera.model_copy(update={"latency": camera.latency * (1 + passed) / (1 + n)})
    return sum(toy_succeeds(final, trial_seed(seed, n + i)) for i in range(n)), n


def test_a_staged_sweep_runs_points_apart_on_the_pool_and_at_once_on_dask(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    staged = registry.register(ToyStagedPlugin())
    grid = sweep.SensingGrid(rates_hz=(10.0, 1000.0), latencies_s=(0.0, 0.1), noise_scales=(0.0, 2.0))
    try:
        with open_executor(ExecutorChoice("pool"), workers=1):
            pool = sweep.run_sensing_sweep(tmp_path / "pool", grid=grid, experiments=[staged], progress=False)
        with open_executor(ExecutorChoice("dask"), workers=2) as executor:
            assert sweep.staged_concurrency(executor, 11) == 1  # 2 threads: one point at a time
            assert isinstance(executor, DaskExecutor)
            executor._threads = (float("inf"), 8)  # as a cluster of 8 threads would say
            assert sweep.staged_concurrency(executor, 11) == 4
            dask = sweep.run_sensing_sweep(tmp_path / "dask", grid=grid, experiments=[staged], progress=False)
    finally:
        registry.unregister(staged.name)
    assert dask[1] == pool[1]
    for p in pool[0][0].points:
        assert (p.successes, p.trials) == expected_staged(p.point, 6, 0), p.point
    points = sorted((tmp_path / "dask" / "toystaged" / "points").iterdir())
    assert len(points) == len(grid.points())
    for where in points:
        other = tmp_path / "pool" / "toystaged" / "points" / where.name
        assert (where / "trials.csv").read_bytes() == (other / "trials.csv").read_bytes()
        assert json.loads((where / "shared.json").read_text()) == {"made_at_fps": grid.rates_hz[0]}


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def test_the_in_hand_point_at_its_own_camera_is_its_quick_campaign(tmp_path: Path) -> None:
    """Common seeds: the sweep's point at the in-hand paper's camera (700 fps, 1 ms,
    nominal noise) reproduces `regrasp run inhand --repetitions 1` row for row."""
    plain = tmp_path / "plain"
    assert run_cli("inhand", plain, "--repetitions", "1", workers=2) == 0
    out = tmp_path / "sweep"
    args = ["--rates", "700", "60", "--latencies", "0.001", "--noise-scales", "1", "--experiments", "inhand"]
    assert main(["sweep", "sensing", "--out", str(out), "--quiet", "--workers", "2", *args]) == 0
    summary = json.loads((out / "summary.json").read_text())
    points = summary["experiments"]["inhand"]["points"]
    assert [(p["rate_hz"], p["trials"]) for p in points] == [(700.0, 12), (60.0, 12)]
    swept = [r for r in _rows(out / "inhand" / "trials.csv") if float(r["rate_hz"]) == 700.0]
    reference = _rows(plain / "trials.csv")
    assert len(swept) == len(reference) == 12
    for a, b in zip(swept, reference):
        assert {k: v for k, v in a.items() if k in b and k != "index"} == {k: v for k, v in b.items() if k != "index"}
    plain_summary = json.loads((plain / "summary.json").read_text())
    assert points[0]["successes"] == plain_summary["successes"]
    assert (out / "comparison.png").is_file() and (out / "inhand" / "sensing.png").is_file()


@pytest.mark.slow
def test_the_throw_and_catch_point_at_its_own_camera_is_its_quick_campaign(tmp_path: Path) -> None:
    """A staged experiment: the point at the throw-and-catch paper's camera (30 fps,
    50 ms) runs its quick campaign in its own store, trials.csv byte for byte."""
    tc = registry.get("throwcatch")
    config, _ = tc.load_config(None, tc.quick)
    plain = tc.execute(config, tmp_path / "plain").summary
    grid = sweep.SensingGrid(rates_hz=(30.0,), latencies_s=(0.05,), noise_scales=(1.0,))
    results, summary = sweep.run_sensing_sweep(tmp_path / "sweep", grid=grid, experiments=[tc], progress=False)
    point = tmp_path / "sweep" / "throwcatch" / "points" / "000"
    assert (point / "trials.csv").read_bytes() == (tmp_path / "plain" / "trials.csv").read_bytes()
    (p,) = results[0].points
    k = round(plain["success_rate_after_convergence"] * p.trials)
    assert (p.successes, p.trials) == (k, config.evaluation_trials * len(config.objects))
    assert math.isclose(summary["experiments"]["throwcatch"]["by_rate"][0]["success_rate"], k / p.trials)
