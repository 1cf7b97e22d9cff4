"""The robustness sweep (``regrasp sweep robustness NAME``): how far the plant may move
away from what the controller assumes before the strategy fails.

Each registered experiment declares its factors
(:attr:`~regrasp.experiments.protocol.Experiment.robustness`,
:class:`~regrasp.experiments.protocol.RobustnessFactor`): config fields that only the
plant or a sensor reads (the object's mass, size and friction, the actuators' strength,
a sensor's latency and noise), so that the controller's model and gains stay at their
defaults while the world changes under them. The sweep moves each factor alone over its
grid (the others at their nominal values), then the declared combinations
(:attr:`~regrasp.experiments.protocol.Experiment.robustness_combined`) together, level
by level. At each point the experiment runs the campaign of its config (by default its
quick campaign; ``full=True`` its full one) on the same trial seeds (common random
numbers: two points differ by the plant alone). The measure is the success rate of the
trials the experiment counts for it
(:meth:`~regrasp.experiments.protocol.Experiment.robustness_counts`: by default its
headline's; the scoop's, the settings the paper itself succeeds in) with 95 % Wilson
intervals; :func:`reach` says, per factor, how far it moves from nominal (in each
direction, over consecutive grid points) with the success rate still at or above 90 %.

Layout of the run directory::

    config.json                 the grid, the experiment and its base config
    summary.json                every point's counts and interval, and each factor's reach
    robustness.csv              one row per point
    robustness.md               the reach table (markdown, for the README and docs)
    robustness.png              success against each factor, one panel per factor
    trials.csv ...              a flat experiment's trials, every point in one run store
    points/NNN/                 a staged experiment's campaign at point NNN

Rerunning the command resumes the sweep; the files are the same whatever the executor
and worker count. :func:`comparison` draws every experiment's reach side by side from
the summaries of several sweeps and writes their reach table (markdown, for the README).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from regrasp.core.config_errors import ConfigError
from regrasp.core.trial import Scalar
from regrasp.experiments.protocol import Experiment, RobustnessFactor, Table
from regrasp.experiments.sweep_points import check_sweep_dir, run_flat, run_staged
from regrasp.statistics import wilson_interval

__all__ = [
    "POINT_KEYS",
    "THRESHOLD",
    "Point",
    "plan_points",
    "plot_comparison",
    "reach",
    "reach_summary_table",
    "reach_table",
    "run_robustness_sweep",
]

POINT_KEYS = ("factor", "level", "multiple")
#: The success rate a factor's reach keeps.
THRESHOLD = 0.9


@dataclass(frozen=True)
class Point:
    """One plant of the sweep: ``factor`` (a factor's name, or names joined by ``+``),
    the grid ``level`` and the values of the moved fields (``fields``: dotted field,
    value set, nominal value)."""

    factor: str
    level: int
    multiple: float
    fields: tuple[tuple[str, float, float], ...]

    def key(self) -> dict[str, Scalar]:
        return {"factor": self.factor, "level": self.level, "multiple": self.multiple}

    def label(self) -> str:
        return f"{self.factor} x{self.multiple:g}" if self.fields else "nominal"

    def overrides(self) -> dict[str, float]:
        return {f: v for f, v, _ in self.fields}


def _get(config: Any, dotted: str) -> Any:
    value = config
    for name in dotted.split("."):
        value = getattr(value, name)
    return value


def _moved(factor: RobustnessFactor, level: int, nominal: Any) -> tuple[str, float, float]:
    base = float(_get(nominal, factor.field))
    value = factor.values[level]
    return factor.field, base * value if factor.relative else value, base


def _multiple(factor: RobustnessFactor, level: int, nominal: Any) -> float:
    """The point's value as a multiple of nominal: a relative factor's grid value; an
    absolute one's value over nominal (a ConfigError where nominal is 0)."""
    if factor.relative:
        return factor.values[level]
    _, value, base = _moved(factor, level, nominal)
    if base == 0:
        raise ConfigError(f"robustness factor {factor.name!r}: {factor.field} is 0 at nominal, so it has no multiples")
    return value / base


def plan_points(experiment: Experiment, nominal: Any, only: Sequence[str] | None = None) -> list[Point]:
    """The sweep's points: the nominal plant, each factor alone at each grid value, then
    each declared combination at each level; ``only``: those factors alone (by name) and
    the combinations of them."""
    factors = {f.name: f for f in experiment.robustness}
    if not factors:
        raise ConfigError(f"robustness sweep: experiment {experiment.name!r} declares no robustness factors")
    unknown = sorted(set(only or ()) - set(factors))
    if unknown:
        raise ConfigError(f"robustness sweep, {experiment.name}: no factor {unknown} (its factors: {list(factors)})")
    chosen = list(factors) if only is None else list(only)
    out = [Point("nominal", 0, 1.0, ())]
    for f in experiment.robustness:
        if f.name not in chosen:
            continue
        for level in range(len(f.values)):
            out.append(Point(f.name, level, _multiple(f, level, nominal), (_moved(f, level, nominal),)))
    for names in experiment.robustness_combined:
        if not set(names) <= set(chosen):
            continue
        group = [factors[n] for n in names]
        for level in range(len(group[0].values)):
            fields = tuple(_moved(f, level, nominal) for f in group)
            out.append(Point(" + ".join(names), level, _multiple(group[0], level, nominal), fields))
    return out


def _check_factors(experiment: Experiment) -> None:
    names = [f.name for f in experiment.robustness]
    for group in experiment.robustness_combined:
        unknown = [n for n in group if n not in names]
        if unknown:
            raise ConfigError(f"robustness sweep, {experiment.name}: unknown combined factors {unknown}")
        sizes = {len(next(f for f in experiment.robustness if f.name == n).values) for n in group}
        if len(sizes) != 1:
            raise ConfigError(f"robustness sweep, {experiment.name}: combined factors {list(group)} differ in length")


def point_config(experiment: Experiment, base: Mapping[str, Any], point: Point) -> Any:
    """The validated config at ``point`` (a value the config refuses is a
    :class:`ConfigError` naming the experiment, the point and the field)."""
    try:
        return experiment.load_config(None, {**base, **point.overrides()})[0]
    except ConfigError as e:
        raise ConfigError(f"robustness sweep, {experiment.name} at {point.label()}: {e}") from None


@dataclass(frozen=True)
class PointResult:
    point: Point
    successes: int
    trials: int

    @property
    def rate(self) -> float | None:
        return self.successes / self.trials if self.trials else None

    def row(self) -> dict[str, Any]:
        lo, hi = wilson_interval(self.successes, self.trials)
        return {
            **self.point.key(),
            "fields": {f: v for f, v, _ in self.point.fields},
            "successes": self.successes,
            "trials": self.trials,
            "success_rate": self.rate,
            "ci95": [lo, hi],
        }


def reach(results: Sequence[PointResult], factor: str) -> dict[str, Any]:
    """How far ``factor`` moves from nominal with success at or above :data:`THRESHOLD`:
    the smallest and largest multiples reached over consecutive grid points on each side
    of nominal (the nominal plant counts as multiple 1), ``None`` on a side where the
    first point already falls short; and the points that fell short."""
    nominal = next((r for r in results if r.point.factor == "nominal"), None)
    mine = sorted((r for r in results if r.point.factor == factor), key=lambda r: r.point.multiple)
    ok = nominal is None or (nominal.rate or 0.0) >= THRESHOLD

    def walk(side: Sequence[PointResult]) -> float | None:
        reached = None
        for r in side:
            if r.rate is None or r.rate < THRESHOLD:
                break
            reached = r.point.multiple
        return reached

    below = [r for r in mine if r.point.multiple < 1.0][::-1]
    above = [r for r in mine if r.point.multiple >= 1.0]
    low = walk(below) if ok else None
    high = walk(above) if ok else None
    return {
        "factor": factor,
        "nominal_ok": ok,
        "low": low if low is not None else (1.0 if ok else None),
        "high": high if high is not None else (1.0 if ok else None),
        "grid": [r.point.multiple for r in mine],
        "short": [r.point.multiple for r in mine if r.rate is None or r.rate < THRESHOLD],
    }


def _factors(results: Sequence[PointResult]) -> list[str]:
    out: list[str] = []
    for r in results:
        if r.point.factor != "nominal" and r.point.factor not in out:
            out.append(r.point.factor)
    return out


def reach_table(name: str, results: Sequence[PointResult]) -> Table:
    """Per factor: the range of multiples of nominal with success >= 90 %, the grid, and
    the success rate at each grid point."""
    nominal = next((r for r in results if r.point.factor == "nominal"), None)
    rows = [["nominal", "-", f"x1: {nominal.successes}/{nominal.trials}"]] if nominal else []
    for factor in _factors(results):
        r = reach(results, factor)
        span = "-" if r["low"] is None else f"x{r['low']:g} .. x{r['high']:g}"
        cells = [
            f"x{p.point.multiple:g}: {p.successes}/{p.trials}"
            for p in sorted((p for p in results if p.point.factor == factor), key=lambda p: p.point.multiple)
        ]
        rows.append([factor, span, ", ".join(cells)])
    return Table(
        f"{name}: how far each factor moves from nominal with success >= {100 * THRESHOLD:.0f} %",
        ["factor", "range kept >= 90 %", "successes by multiple of nominal"],
        rows,
    )


def markdown(table: Table) -> str:
    lines = [f"| {' | '.join(table.header)} |", f"|{'---|' * len(table.header)}"]
    lines += [f"| {' | '.join(row)} |" for row in table.rows]
    return f"{table.title}\n\n" + "\n".join(lines) + "\n"


def base_overrides(experiment: Experiment, *, full: bool, seed: int | None) -> dict[str, Any]:
    out: dict[str, Any] = {} if full else dict(experiment.quick)
    if seed is not None:
        out["seed"] = seed
    return out


def run_robustness_sweep(
    experiment: Experiment,
    out: Path,
    *,
    full: bool = False,
    seed: int | None = None,
    base: Mapping[str, Any] | None = None,
    factors: Sequence[str] | None = None,
    progress: bool = True,
    say: Callable[[str], None] = print,
) -> tuple[list[PointResult], dict[str, Any]]:
    """Runs (or resumes) the sweep of ``experiment`` in ``out`` on the ambient executor
    and writes its files (module docs); ``base`` adds config overrides to every point
    (e.g. a smaller campaign), ``factors`` keeps those factors only (by name). Every
    point's config is validated before any trial runs."""
    _check_factors(experiment)
    overrides = {**base_overrides(experiment, full=full, seed=seed), **(base or {})}
    nominal, _ = experiment.load_config(None, overrides)
    points = plan_points(experiment, nominal, factors)
    configs = [(p, point_config(experiment, overrides, p)) for p in points]
    identity: dict[str, Any] = {
        "sweep": "robustness",
        "experiment": experiment.name,
        "full": full,
        "points": [{**p.key(), "fields": p.overrides()} for p in points],
        "config": experiment.store_config(nominal),
    }
    out = Path(out)
    check_sweep_dir(out, identity, "robustness")
    if progress:
        n = sum(experiment.expected_trials(c) for _, c in configs)
        say(f"{experiment.paper} ({experiment.name}): {len(points)} plants, {n} trials, in {out}")
    measure = experiment.robustness_counts
    if experiment.is_staged():
        counts = run_staged(experiment, configs, out, progress, say, sweep="robustness", measure=measure)
    else:
        counts = run_flat(
            experiment, configs, out, identity, progress, sweep="robustness", point_keys=POINT_KEYS, measure=measure
        )
    results = [PointResult(p, k, n) for p, (k, n) in zip(points, counts)]
    summary = {
        "sweep": "robustness",
        "experiment": experiment.name,
        "paper": experiment.paper,
        "full": full,
        "threshold": THRESHOLD,
        "trials": sum(r.trials for r in results),
        "points": [r.row() for r in results],
        "reach": [reach(results, f) for f in _factors(results)],
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    write_csv(results, out / "robustness.csv")
    (out / "robustness.md").write_text(markdown(reach_table(experiment.name, results)))
    plot_strategy(experiment.name, results, out / "robustness.png")
    return results, summary


def write_csv(results: Sequence[PointResult], path: Path) -> Path:
    with path.open("w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow([*POINT_KEYS, "fields", "successes", "trials", "success_rate", "ci95_low", "ci95_high"])
        for r in results:
            lo, hi = wilson_interval(r.successes, r.trials)
            fields = ";".join(f"{k}={v:.6g}" for k, v, _ in r.point.fields)
            rate = "" if r.rate is None else f"{r.rate:.6g}"
            writer.writerow(
                [r.point.factor, r.point.level, f"{r.point.multiple:.6g}", fields, r.successes, r.trials, rate]
                + [f"{lo:.6g}", f"{hi:.6g}"]
            )
    return path


def plot_strategy(name: str, results: Sequence[PointResult], path: Path) -> Path:
    """Success rate (95 % Wilson intervals) against each factor's multiple of nominal
    (the nominal plant at 1), one panel per factor, the 90 % line dashed."""
    from regrasp.plotting import pyplot, save

    plt = pyplot()
    factors = _factors(results)
    cols = min(4, max(1, len(factors)))
    rows = math.ceil(len(factors) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(max(6.0, 3.6 * cols), 3.0 * rows), squeeze=False, sharey=True)
    nominal = next((r for r in results if r.point.factor == "nominal"), None)
    for k, ax in enumerate(axes.flat):
        if k >= len(factors):
            ax.set_visible(False)
            continue
        # The nominal plant is every factor's multiple 1.
        mine = sorted(
            [r for r in results if r.point.factor == factors[k]] + ([nominal] if nominal is not None else []),
            key=lambda r: 1.0 if r.point.factor == "nominal" else r.point.multiple,
        )
        xs = [1.0 if r.point.factor == "nominal" else r.point.multiple for r in mine]
        ys = [r.rate if r.rate is not None else math.nan for r in mine]
        ci = [wilson_interval(r.successes, r.trials) for r in mine]
        err = [[max(0.0, y - lo) for y, (lo, _) in zip(ys, ci)], [max(0.0, hi - y) for y, (_, hi) in zip(ys, ci)]]
        ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3)
        ax.axhline(THRESHOLD, color="r", ls="--", lw=0.8)
        ax.set_title(factors[k], fontsize=8)
        ax.set_xlabel("multiple of nominal")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, alpha=0.3)
    for ax in axes[:, 0]:
        ax.set_ylabel("success (95 % Wilson)")
    fig.suptitle(f"{name}: success against the plant's departure from the model", fontsize=9)
    fig.tight_layout()
    return save(fig, path)


def plot_comparison(summaries: Sequence[Mapping[str, Any]], path: Path) -> Path:
    """Every experiment's reach side by side: per factor a bar from the smallest to the
    largest multiple of nominal kept at >= 90 % success (log scale); a factor whose
    nominal plant already falls short has none."""
    from regrasp.plotting import pyplot, save

    plt = pyplot()
    labels, spans = [], []
    for s in summaries:
        for r in s["reach"]:
            labels.append(f"{s['experiment']}: {r['factor']}")
            spans.append((r["low"], r["high"]))
    fig, ax = plt.subplots(figsize=(7.5, 0.3 * len(labels) + 1.2))
    for k, (lo, hi) in enumerate(spans):
        if lo is not None and hi is not None and lo > 0:
            ax.plot([lo, hi], [k, k], lw=6, solid_capstyle="butt", color=f"C{k % 10}")
        ax.plot([1.0], [k], marker="|", color="k")
    ax.set_yticks(range(len(labels)))
    ax.set_yticklabels(labels, fontsize=7)
    ax.set_xscale("log")
    ax.set_xlabel("multiple of nominal kept at >= 90 % success")
    ax.invert_yaxis()
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    return save(fig, path)


def comparison(roots: Sequence[Path], out: Path) -> tuple[Path, Path]:
    """The comparison plot (``out``) and the reach table of every strategy (``out`` with
    the suffix ``.md``, for the README and docs) of the sweeps in ``roots`` (their
    ``summary.json``)."""
    summaries = [json.loads((Path(r) / "summary.json").read_text()) for r in roots]
    table = out.with_suffix(".md")
    table.write_text(markdown(reach_summary_table(summaries)))
    return plot_comparison(summaries, out), table


def _span(entry: Mapping[str, Any]) -> str:
    return "-" if entry["low"] is None else f"x{entry['low']:g} .. x{entry['high']:g}"


def reach_summary_table(summaries: Sequence[Mapping[str, Any]]) -> Table:
    """One row per strategy and factor: the nominal plant's success and the range of
    multiples of nominal kept at >= 90 % (``-``: the nominal plant already falls short)."""
    rows = []
    for s in summaries:
        nominal = next((p for p in s["points"] if p["factor"] == "nominal"), None)
        base = f"{nominal['successes']}/{nominal['trials']}" if nominal else "-"
        for entry in s["reach"]:
            rows.append([s["experiment"], entry["factor"], base, _span(entry)])
    return Table(
        f"How far each factor moves from nominal with success >= {100 * THRESHOLD:.0f} % (regrasp sweep robustness)",
        ["strategy", "factor", "nominal plant", "range kept >= 90 %"],
        rows,
    )
