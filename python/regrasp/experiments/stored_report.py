"""Reports of stored runs: the tables ``regrasp run`` prints, rebuilt from a run
directory's files (``summary.json``, ``config.json``), for a single-seed run or a
multi-seed one (:mod:`regrasp.experiments.multiseed`), as rich tables or Markdown."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from regrasp.core.calibration import EVALUATION_BLOCK, seed_role
from regrasp.experiments.headline import headline_block
from regrasp.experiments.multiseed import is_multiseed
from regrasp.experiments.protocol import Experiment, Table

__all__ = ["headline_tables", "markdown", "role_lines", "run_report", "seeds_report", "seeds_tables"]


def run_report(root: Path) -> list[Table | str]:
    """Every table of the run in ``root`` from its stored files: the experiment's own
    (its paper's tables) and the headline figures with their Wilson intervals; for a
    multi-seed run, the pooled and per-seed figures. Raises ``FileNotFoundError`` when
    ``root`` holds no ``summary.json`` and ``KeyError`` for an experiment not registered."""
    from regrasp.experiments import registry

    summary = json.loads((root / "summary.json").read_text())
    experiment = registry.get(str(summary.get("experiment")))
    if is_multiseed(summary):
        return [*seeds_tables(summary, experiment), *seeds_report(experiment, root, summary)]
    config = experiment.config_from_store(json.loads((root / "config.json").read_text()))
    block = summary.get("headline") or headline_block(experiment.headline(config, summary))
    seed = int(summary.get("seed", config.seed))
    return [
        *role_lines(experiment, [seed], summary.get("seed_role")),
        *experiment.report(config, summary),
        *headline_tables(block),
    ]


def seeds_report(experiment: Experiment, root: Path, summary: Mapping[str, Any]) -> Sequence[Table | str]:
    """The experiment's own multi-seed tables (:meth:`~regrasp.experiments.protocol.Experiment.seeds_report`)
    from the seeds' stored summaries under ``root``; a line saying which seeds lack
    theirs instead, when some do (a seed rerun and interrupted since)."""
    dirs = {int(s): root / summary["runs"][str(s)] for s in summary["seeds"]}
    missing = [s for s, d in dirs.items() if not (d / "summary.json").exists() or not (d / "config.json").exists()]
    if missing:
        return [f"(the experiment's own tables need every seed's run: seeds {missing} have none; rerun to resume)"]
    config = experiment.config_from_store(json.loads(dirs[min(dirs)].joinpath("config.json").read_text()))
    summaries = {s: json.loads((d / "summary.json").read_text()) for s, d in dirs.items()}
    return experiment.seeds_report(config, summaries)


def headline_tables(h: Mapping[str, Any]) -> list[Table | str]:
    """One run's headline: success figures with their 95 % Wilson interval, correlations, values."""
    out: list[Table | str] = []
    if h["success"]:
        rows = []
        for name, e in h["success"].items():
            lo, hi = e["ci95"]
            out_rate = "-" if e["rate"] is None else f"{100 * e['rate']:.1f}%"
            rows.append([name, f"{e['successes']}/{e['trials']}", out_rate, f"{100 * lo:.1f}-{100 * hi:.1f}%"])
        out.append(Table("Success (95 % Wilson interval)", ["figure", "successes", "rate", "95 % CI"], rows))
    extra = [[name, _fmt(v)] for key in ("spearman_with_paper", "values") for name, v in h[key].items()]
    if extra:
        out.append(Table("Correlations with the paper and values", ["figure", "value"], extra))
    return out


def markdown(items: Sequence[Table | str]) -> str:
    """The report as Markdown: each table a pipe table under its title in bold, each line
    of text a paragraph."""
    parts = []
    for item in items:
        if isinstance(item, Table):
            lines = [f"**{item.title}**", "", "| " + " | ".join(item.header) + " |"]
            lines.append("|" + "|".join("---" for _ in item.header) + "|")
            lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |" for row in item.rows]
            parts.append("\n".join(lines))
        else:
            parts.append(item)
    return "\n\n".join(parts) + "\n"


def _fmt(v: float | None, digits: int = 3) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def role_lines(experiment: Experiment, seeds: Sequence[int], stored_role: object = None) -> list[str]:
    """The run's seeds and their role under the experiment's declarations as they are now
    (a run stored as an evaluation before its seeds were found exposed says so), and, when
    any seed is a development seed, what its figures are worth."""
    roles = {s: seed_role(s, experiment.calibration) for s in seeds}
    kinds = sorted(set(roles.values()))
    role = kinds[0] if len(kinds) == 1 else "mixed"
    plural = "s" if len(seeds) > 1 else ""
    head = f"{experiment.paper}: seed{plural} {', '.join(map(str, seeds))} ({role} seed{plural})"
    if stored_role not in (None, role):
        head += f"; stored as {stored_role} when it ran, declared {role} since"
    lines = [head]
    development = [s for s, r in roles.items() if r == "development"]
    if development:
        block = f"{EVALUATION_BLOCK[0]}-{EVALUATION_BLOCK[-1]}"
        lines.append(
            f"DEVELOPMENT SEED{'S' if len(development) > 1 else ''} {', '.join(map(str, development))}: "
            "their results were seen while parameters were being chosen (summary.json's "
            "calibration.parameters[].exposed names which), so these figures show the tuned task, not "
            f"an evaluation; the evaluation block is seeds {block} (regrasp run {experiment.name} --seeds N)."
        )
    return lines


def seeds_tables(summary: Mapping[str, Any], experiment: Experiment) -> list[Table | str]:
    """The combined summary's tables: every success figure pooled with its 95 % Wilson
    interval and per seed; every Spearman correlation and value per seed with its mean
    and spread."""
    seeds = [str(s) for s in summary["seeds"]]
    h = summary["headline"]
    lines = role_lines(experiment, [int(s) for s in seeds], summary.get("seed_role"))
    if not summary["complete"]:
        lines[0] += "; INCOMPLETE: rerun the command to resume"
    out: list[Table | str] = list(lines)
    if h["success"]:
        rows = []
        for name, e in h["success"].items():
            lo, hi = e["ci95"]
            rate = "-" if e["rate"] is None else f"{100 * e['rate']:.1f}%"
            per_seed = ["-" if p.get("successes") is None else f"{p['successes']}/{p['trials']}" for p in e["per_seed"]]
            rows.append([name, f"{e['successes']}/{e['trials']}", rate, f"{100 * lo:.1f}-{100 * hi:.1f}%", *per_seed])
        out.append(
            Table(
                "Success over the seeds, pooled (95 % Wilson interval) and per seed",
                ["figure", "pooled", "rate", "95 % CI", *[f"seed {s}" for s in seeds]],
                rows,
            )
        )
    for key, title in (("spearman_with_paper", "Spearman with the paper's rows"), ("values", "Values")):
        if h[key]:
            rows = [
                [
                    name,
                    *[_fmt(p["value"]) for p in e["per_seed"]],
                    f"{_fmt(e['mean'])} ± {_fmt(e['std'])}",
                    f"{_fmt(e['min'])} .. {_fmt(e['max'])}",
                ]
                for name, e in h[key].items()
            ]
            out.append(
                Table(
                    f"{title}, per seed, mean ± standard deviation, range",
                    ["figure", *[f"seed {s}" for s in seeds], "mean ± sd", "range"],
                    rows,
                )
            )
    return out
