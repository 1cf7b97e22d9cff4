"""The sensing sweep across strategies (``regrasp sweep sensing``): every registered
experiment that sees through a camera (it declares
:attr:`~regrasp.experiments.protocol.Experiment.camera`), over a grid of camera frame
rate, latency and noise, on whichever executor is ambient (the local pool or Dask).

The default grid (:data:`DEFAULT_RATES_HZ` x :data:`DEFAULT_LATENCIES_S` x
:data:`DEFAULT_NOISE_SCALES`, 4 x 4 x 2 = 32 points) spans both cameras the strategies
here were published with (the in-hand paper's 700 fps high-speed camera with about 1 ms
latency, the throw-and-catch paper's 30 fps RGB camera with a pose tracker's 50 ms) and
the space between them. Noise is a scale of each experiment's own nominal noise (1 = its
config's values, 4 = four times them), since strategies measure it in different units
(pixels, metres, degrees).

At each grid point an experiment runs the campaign of its config with the camera fields
set (by default its quick campaign, :attr:`~regrasp.experiments.protocol.Experiment.quick`;
``full=True``: its full one). Every point uses the same trial seeds (common random
numbers): two points differ by their camera only, which makes the differences between
them sharper than independent draws would. The measure is the experiment's headline
success rate (:meth:`~regrasp.experiments.protocol.Experiment.headline_counts`), with
95 % Wilson intervals.

Layout of the run directory::

    config.json                 the grid, the experiments and their base configs
    summary.json                per experiment: every point's counts and interval, and
                                the marginals over latency, rate and noise
    comparison.png              success rate against latency and against rate, every
                                experiment, with intervals
    <name>/sensing.csv          the experiment's table: one row per grid point
    <name>/sensing.png          its plot: success rate against latency, one line per rate
    <name>/trials.csv ...       a flat experiment's trials, every point in one run store
    <name>/points/NNN/          a staged experiment's campaign at point NNN (its own store)

A flat experiment's points run as one campaign (so that the executor sees every trial
at once); a staged one's (it overrides ``run``) each as a resumable campaign of its own,
several at once on Dask. Rerunning the command resumes the sweep.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from regrasp.core.config_errors import ConfigError
from regrasp.core.trial import Scalar
from regrasp.experiments.protocol import CameraFields, Experiment, Table
from regrasp.experiments.sweep_points import check_sweep_dir, run_flat, run_staged, staged_concurrency
from regrasp.statistics import wilson_interval

__all__ = [
    "DEFAULT_LATENCIES_S",
    "DEFAULT_NOISE_SCALES",
    "DEFAULT_RATES_HZ",
    "GridPoint",
    "SensingGrid",
    "StrategyResult",
    "camera_experiments",
    "parse_field_settings",
    "point_config",
    "run_sensing_sweep",
    "staged_concurrency",
    "tables",
]

#: Camera frame rates (Hz): the throw-and-catch paper's RGB camera (30), a fast
#: industrial camera (120), and two high-speed vision rates around the in-hand paper's 700.
DEFAULT_RATES_HZ = (30.0, 120.0, 500.0, 1000.0)
#: Latencies from exposure to estimate (s): the in-hand paper's high-speed vision (1 ms),
#: 10 ms, 30 ms, and a slow pose tracker's 100 ms (the throw-and-catch paper's is ~50 ms).
DEFAULT_LATENCIES_S = (0.001, 0.01, 0.03, 0.1)
#: Noise as a multiple of each experiment's nominal camera noise.
DEFAULT_NOISE_SCALES = (1.0, 4.0)
POINT_KEYS = ("rate_hz", "latency_s", "noise_scale")


@dataclass(frozen=True)
class GridPoint:
    """One camera of the sweep."""

    rate_hz: float
    latency_s: float
    noise_scale: float

    def key(self) -> dict[str, Scalar]:
        return {"rate_hz": self.rate_hz, "latency_s": self.latency_s, "noise_scale": self.noise_scale}

    def label(self) -> str:
        return f"{self.rate_hz:g} Hz, {1e3 * self.latency_s:g} ms, noise x{self.noise_scale:g}"


@dataclass(frozen=True)
class SensingGrid:
    """The sweep's grid: every rate x latency x noise scale (rates outermost)."""

    rates_hz: tuple[float, ...] = DEFAULT_RATES_HZ
    latencies_s: tuple[float, ...] = DEFAULT_LATENCIES_S
    noise_scales: tuple[float, ...] = DEFAULT_NOISE_SCALES

    def __post_init__(self) -> None:
        checks: tuple[tuple[str, tuple[float, ...], float, str], ...] = (
            ("rates_hz", self.rates_hz, math.ulp(0.0), "> 0"),
            ("latencies_s", self.latencies_s, 0.0, ">= 0"),
            ("noise_scales", self.noise_scales, 0.0, ">= 0"),
        )
        for name, values, least, rule in checks:
            if not values:
                raise ConfigError(f"invalid sensing grid:\n  {name}: needs at least one value")
            bad = [v for v in values if not (math.isfinite(v) and v >= least)]
            if bad:
                raise ConfigError(f"invalid sensing grid:\n  {name} = {list(values)}: every value must be {rule}")
            if len(set(values)) != len(values):
                raise ConfigError(f"invalid sensing grid:\n  {name} = {list(values)}: values must be distinct")

    def points(self) -> list[GridPoint]:
        return [GridPoint(r, lat, s) for r in self.rates_hz for lat in self.latencies_s for s in self.noise_scales]


@dataclass(frozen=True)
class PointResult:
    point: GridPoint
    successes: int
    trials: int

    @property
    def rate(self) -> float | None:
        return self.successes / self.trials if self.trials else None

    def row(self) -> dict[str, Any]:
        return {**self.point.key(), "successes": self.successes, "trials": self.trials, "success_rate": self.rate}


@dataclass(frozen=True)
class StrategyResult:
    """One experiment's sweep: its counts at every grid point."""

    name: str
    paper: str
    points: tuple[PointResult, ...]

    def marginal(self, axis: str) -> list[dict[str, Any]]:
        """Counts summed over the other two axes, one entry per value of ``axis`` (a
        :data:`POINT_KEYS` name), in the grid's order, with Wilson intervals."""
        values: list[float] = []
        for p in self.points:
            v = float(p.point.key()[axis])
            if v not in values:
                values.append(v)
        out = []
        for v in values:
            mine = [p for p in self.points if p.point.key()[axis] == v]
            k, n = sum(p.successes for p in mine), sum(p.trials for p in mine)
            lo, hi = wilson_interval(k, n)
            out.append({axis: v, "successes": k, "trials": n, "success_rate": k / n if n else None, "ci95": [lo, hi]})
        return out

    def summary(self) -> dict[str, Any]:
        rows = []
        for p in self.points:
            lo, hi = wilson_interval(p.successes, p.trials)
            rows.append({**p.row(), "ci95": [lo, hi]})
        return {
            "paper": self.paper,
            "points": rows,
            "by_latency": self.marginal("latency_s"),
            "by_rate": self.marginal("rate_hz"),
            "by_noise": self.marginal("noise_scale"),
        }


def camera_experiments(names: Sequence[str] | None = None) -> list[Experiment]:
    """The registered experiments that declare a camera (all of them, or those named)."""
    from regrasp.experiments import registry

    found = [e for e in registry.experiments() if e.camera is not None]
    if names is None:
        return found
    by_name = {e.name: e for e in found}
    out = []
    for name in names:
        if name not in by_name:
            known = ", ".join(sorted(by_name)) or "none"
            raise ConfigError(
                f"sensing sweep: {name!r} is not a registered experiment with a camera (those are: {known})"
            )
        out.append(by_name[name])
    return out


def _get(config: Any, dotted: str) -> Any:
    value = config
    for name in dotted.split("."):
        value = getattr(value, name)
    return value


def base_overrides(
    experiment: Experiment, *, full: bool, seed: int | None, fields: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """The fields of the campaign run at each point before the camera's: the quick
    campaign's (unless ``full``), the seed, and ``fields`` (dotted config fields, e.g.
    ``{"catch_rule": "estimator"}``)."""
    out: dict[str, Any] = {} if full else dict(experiment.quick)
    if seed is not None:
        out["seed"] = seed
    out.update(fields or {})
    return out


def parse_field_settings(settings: Iterable[str]) -> dict[str, dict[str, Any]]:
    """``EXPERIMENT.FIELD=VALUE`` settings (``inhand.catch_rule=estimator``) as config
    fields per experiment; a VALUE that reads as JSON (a number, true) is that value, any
    other one a string."""
    out: dict[str, dict[str, Any]] = {}
    for setting in settings:
        target, sep, text = setting.partition("=")
        name, dot, dotted = target.partition(".")
        if not (sep and dot and name and dotted):
            raise ConfigError(f"sensing sweep: --set {setting!r} must read EXPERIMENT.FIELD=VALUE")
        try:
            value: Any = json.loads(text)
        except json.JSONDecodeError:
            value = text
        out.setdefault(name, {})[dotted] = value
    return out


def point_config(experiment: Experiment, base: Mapping[str, Any], point: GridPoint) -> Any:
    """The validated config of ``experiment`` at ``point``: ``base`` overrides, the
    camera's rate and latency, and its noise fields scaled. A value the experiment's
    config refuses is a :class:`ConfigError` naming the experiment, the point and the field."""
    camera = camera_fields(experiment)
    nominal, _ = experiment.load_config(None, base)
    overrides: dict[str, Any] = dict(base)
    overrides[camera.rate] = point.rate_hz
    overrides[camera.latency] = point.latency_s
    for field_name in camera.noise:
        overrides[field_name] = float(_get(nominal, field_name)) * point.noise_scale
    try:
        return experiment.load_config(None, overrides)[0]
    except ConfigError as e:
        raise ConfigError(f"sensing sweep, {experiment.name} at {point.label()}: {e}") from None


def run_sensing_sweep(
    out: Path,
    *,
    grid: SensingGrid | None = None,
    experiments: Sequence[Experiment] | None = None,
    full: bool = False,
    seed: int | None = None,
    fields: Mapping[str, Mapping[str, Any]] | None = None,
    progress: bool = True,
    say: Callable[[str], None] = print,
) -> tuple[list[StrategyResult], dict[str, Any]]:
    """Runs (or resumes) the sweep in ``out`` on the ambient executor (open one with
    :func:`~regrasp.campaign.executors.open_executor`; without one, the local pool) and
    writes its tables, plots and ``summary.json``; returns the results and the summary.
    ``fields`` sets config fields per experiment name at every point (see
    :func:`parse_field_settings`). Every point's config is validated before any trial runs."""
    grid = grid or SensingGrid()
    experiments = list(experiments) if experiments is not None else camera_experiments()
    if not experiments:
        raise ConfigError("sensing sweep: no registered experiment declares a camera")
    points = grid.points()
    plans = []
    for e in experiments:
        base = base_overrides(e, full=full, seed=seed, fields=(fields or {}).get(e.name))
        plans.append((e, base, [(p, point_config(e, base, p)) for p in points]))
    identity: dict[str, Any] = {
        "sweep": "sensing",
        "grid": asdict(grid),
        "full": full,
        "experiments": {e.name: e.store_config(e.load_config(None, base)[0]) for e, base, _ in plans},
    }
    out = Path(out)
    check_sweep_dir(out, identity, "sensing")
    results = []
    for e, _, configs in plans:
        n = sum(e.expected_trials(c) for _, c in configs)
        if progress:
            say(f"{e.paper} ({e.name}): {len(configs)} cameras, {n} trials, in {out / e.name}")
        root = out / e.name
        if e.is_staged():
            counts = run_staged(e, configs, root, progress, say, sweep="sensing", measure=e.headline_counts)
        else:
            counts = run_flat(
                e,
                configs,
                root,
                {"grid": asdict(grid), **identity["experiments"][e.name]},
                progress,
                sweep="sensing",
                point_keys=POINT_KEYS,
                measure=e.headline_counts,
            )
        measured = tuple(PointResult(p, k, n) for (p, _), (k, n) in zip(configs, counts))
        result = StrategyResult(e.name, e.paper, measured)
        write_table(result, root / "sensing.csv")
        plot_strategy(result, root / "sensing.png")
        results.append(result)
    summary = {
        "sweep": "sensing",
        "grid": asdict(grid),
        "full": full,
        "trials": sum(p.trials for r in results for p in r.points),
        "experiments": {r.name: r.summary() for r in results},
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    plot_comparison(results, out / "comparison.png")
    return results, summary


# ----- tables and plots --------------------------------------------------------------
def write_table(result: StrategyResult, path: Path) -> Path:
    """One row per grid point: the camera, successes, trials, rate and its interval."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow([*POINT_KEYS, "successes", "trials", "success_rate", "ci95_low", "ci95_high"])
        for p in result.points:
            lo, hi = wilson_interval(p.successes, p.trials)
            rate = "" if p.rate is None else f"{p.rate:.6g}"
            writer.writerow(
                [
                    p.point.rate_hz,
                    p.point.latency_s,
                    p.point.noise_scale,
                    p.successes,
                    p.trials,
                    rate,
                    f"{lo:.6g}",
                    f"{hi:.6g}",
                ]
            )
    return path


def tables(results: Iterable[StrategyResult]) -> list[Table]:
    """The printed tables: per experiment, rows rate x noise, columns latency."""
    out = []
    for r in results:
        latencies = sorted({p.point.latency_s for p in r.points})
        header = ["rate, noise", *[f"{1e3 * lat:g} ms" for lat in latencies]]
        rows = []
        keys: list[tuple[float, float]] = []
        for p in r.points:
            if (p.point.rate_hz, p.point.noise_scale) not in keys:
                keys.append((p.point.rate_hz, p.point.noise_scale))
        for rate, noise in keys:
            row = [f"{rate:g} Hz, x{noise:g}"]
            for lat in latencies:
                p = next(q for q in r.points if q.point == GridPoint(rate, lat, noise))
                row.append("-" if p.rate is None else f"{100 * p.rate:.0f}% ({p.successes}/{p.trials})")
            rows.append(row)
        out.append(Table(f"{r.paper} ({r.name}): headline success rate by camera", header, rows))
    return out


def _grid_ticks(ax: Any, values: Iterable[float]) -> None:
    ticks = sorted(set(values))
    ax.set_xscale("log")
    ax.set_xticks(ticks)
    ax.set_xticklabels([f"{v:g}" for v in ticks])
    ax.minorticks_off()


def _errorbar(
    ax: Any, xs: Sequence[float], entries: Sequence[Mapping[str, Any]], label: str, dodge: float = 1.0
) -> None:
    xs = [x * dodge for x in xs]  # a small offset on the log axis, so that intervals do not hide each other
    ys = [e["success_rate"] if e["success_rate"] is not None else math.nan for e in entries]
    lo = [max(0.0, y - e["ci95"][0]) if not math.isnan(y) else 0.0 for y, e in zip(ys, entries)]
    hi = [max(0.0, e["ci95"][1] - y) if not math.isnan(y) else 0.0 for y, e in zip(ys, entries)]
    ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=3, label=label)


def plot_strategy(result: StrategyResult, path: Path) -> Path:
    """Success rate against latency, one line per rate, one panel per noise scale."""
    from regrasp.plotting import pyplot, save

    plt = pyplot()
    noises = sorted({p.point.noise_scale for p in result.points})
    fig, axes = plt.subplots(1, len(noises), figsize=(5 * len(noises), 4), squeeze=False, sharey=True)
    for ax, noise in zip(axes[0], noises):
        for rate in sorted({p.point.rate_hz for p in result.points}):
            mine = sorted(
                (p for p in result.points if p.point.rate_hz == rate and p.point.noise_scale == noise),
                key=lambda p: p.point.latency_s,
            )
            entries = [{"success_rate": p.rate, "ci95": list(wilson_interval(p.successes, p.trials))} for p in mine]
            _errorbar(ax, [1e3 * p.point.latency_s for p in mine], entries, f"{rate:g} Hz")
        _grid_ticks(ax, [1e3 * p.point.latency_s for p in result.points])
        ax.set_xlabel("camera latency [ms]")
        ax.set_title(f"noise x{noise:g}")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("success rate (95 % Wilson interval)")
    axes[0][-1].legend(title="camera rate")
    fig.suptitle(f"{result.paper} ({result.name})", fontsize=9)
    return save(fig, path)


def plot_comparison(results: Sequence[StrategyResult], path: Path) -> Path:
    """Every experiment's success rate against latency (summed over rates and noise)
    and against rate (summed over latencies and noise), with 95 % Wilson intervals."""
    from regrasp.plotting import pyplot, save

    plt = pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for k, r in enumerate(results):
        dodge = 1.0 + 0.04 * (k - (len(results) - 1) / 2)
        by_latency = r.marginal("latency_s")
        _errorbar(left, [1e3 * e["latency_s"] for e in by_latency], by_latency, r.name, dodge)
        by_rate = r.marginal("rate_hz")
        _errorbar(right, [e["rate_hz"] for e in by_rate], by_rate, r.name, dodge)
    if results:
        _grid_ticks(left, [1e3 * p.point.latency_s for p in results[0].points])
        _grid_ticks(right, [p.point.rate_hz for p in results[0].points])
    left.set_xlabel("camera latency [ms] (all rates and noise levels)")
    right.set_xlabel("camera rate [Hz] (all latencies and noise levels)")
    left.set_ylabel("headline success rate (95 % Wilson interval)")
    for ax in (left, right):
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.suptitle("Sensing sweep: success against camera latency and rate", fontsize=10)
    return save(fig, path)


def camera_fields(experiment: Experiment) -> CameraFields:
    """The experiment's camera fields (an error naming it when it declares none)."""
    if experiment.camera is None:
        raise ConfigError(f"experiment {experiment.name!r} declares no camera")
    return experiment.camera
