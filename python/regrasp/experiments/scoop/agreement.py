"""Table II's absolute agreement with the paper, beside the rank correlations.

Spearman's rho over five points says whether a sweep rises where the paper's rises; it
does not say whether the success rates are the paper's. Here each row's difference, our
success rate minus the paper's (percentage points), and the mean of its absolute value
over each sweep and over the whole table; pooled over the seeds of a multi-seed run. Two
gain sets side by side (:func:`gain_sets_table`): which rows each gets closer to the paper.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from regrasp.experiments.protocol import Table

__all__ = ["agreement", "agreement_table", "gain_sets_table", "pooled_sweeps", "row_label"]


def row_label(sweep: str, e: Mapping[str, Any]) -> str:
    """A Table II row's name: ``alpha=45``, ``beta=20/fixed``..."""
    return f"beta={e['beta']:g}/{e['tip']}" if sweep == "swivel" else f"{sweep}={e['value']:g}"


def pooled_sweeps(summaries: Sequence[Mapping[str, Any]]) -> dict[str, list[dict[str, Any]]]:
    """Table II's rows with successes and trials summed over ``summaries`` (one per seed)."""
    first = summaries[0]["sweeps"]
    pooled: dict[str, list[dict[str, Any]]] = {}
    for sweep, entries in first.items():
        pooled[sweep] = []
        for i, e in enumerate(entries):
            rows = [s["sweeps"][sweep][i] for s in summaries]
            pooled[sweep].append(
                {
                    **{k: e[k] for k in ("beta", "tip", "value") if k in e},
                    "successes": sum(int(r["successes"]) for r in rows),
                    "trials": sum(int(r["trials"]) for r in rows),
                    "paper_successes": e["paper_successes"],
                    "paper_trials": e["paper_trials"],
                }
            )
    return pooled


def agreement(sweeps: Mapping[str, Sequence[Mapping[str, Any]]]) -> dict[str, Any]:
    """Per row our rate, the paper's and their difference (percentage points, ours minus
    the paper's); the mean absolute difference per sweep and over the table."""
    rows = []
    for sweep, entries in sweeps.items():
        for e in entries:
            ours = 100.0 * e["successes"] / e["trials"] if e["trials"] else None
            paper = 100.0 * e["paper_successes"] / e["paper_trials"]
            rows.append(
                {
                    "sweep": sweep,
                    "row": row_label(sweep, e),
                    "rate_pct": ours,
                    "paper_rate_pct": paper,
                    "difference_pp": None if ours is None else ours - paper,
                }
            )

    def mean_abs(items: Sequence[Mapping[str, Any]]) -> float | None:
        diffs = [abs(r["difference_pp"]) for r in items if r["difference_pp"] is not None]
        return sum(diffs) / len(diffs) if diffs else None

    return {
        "rows": rows,
        "mean_abs_difference_pp": mean_abs(rows),
        "mean_abs_difference_pp_by_sweep": {s: mean_abs([r for r in rows if r["sweep"] == s]) for s in sweeps},
    }


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{v:.0f}%"


def _pp(v: float | None) -> str:
    return "-" if v is None else f"{v:+.0f}"


def agreement_table(a: Mapping[str, Any], title: str) -> list[Table | str]:
    """The rows of :func:`agreement` as a table, and the means as a line."""
    rows = [[r["row"], _pct(r["rate_pct"]), _pct(r["paper_rate_pct"]), _pp(r["difference_pp"])] for r in a["rows"]]
    by_sweep = ", ".join(f"{s} {_pp(v).lstrip('+')}" for s, v in a["mean_abs_difference_pp_by_sweep"].items())
    mean = a["mean_abs_difference_pp"]
    return [
        Table(title, ["row", "ours", "paper", "ours - paper (pp)"], rows),
        f"Mean absolute difference from the paper's success rates: {_pp(mean).lstrip('+')} pp over the table "
        f"(per sweep: {by_sweep}).",
    ]


def gain_sets_table(named: Mapping[str, Mapping[str, Any]]) -> list[Table | str]:
    """Two (or more) gain sets' :func:`agreement` side by side: per row each set's rate and
    difference, and which is closer to the paper; a line per set with its mean absolute
    difference and the rows it gets within 10 pp and those it misses by more than 30 pp."""
    names = list(named)
    first = named[names[0]]["rows"]
    header = ["row", "paper", *[f"{n} (pp)" for n in names], "closer"]
    rows = []
    for i, r in enumerate(first):
        diffs = {n: named[n]["rows"][i]["difference_pp"] for n in names}
        cells = [f"{_pct(named[n]['rows'][i]['rate_pct'])} ({_pp(diffs[n])})" for n in names]
        known = {n: abs(d) for n, d in diffs.items() if d is not None}
        best = min(known.values()) if known else None
        closer = "-" if best is None else " = ".join(n for n, d in known.items() if d == best)
        rows.append([r["row"], _pct(r["paper_rate_pct"]), *cells, closer])
    out: list[Table | str] = [Table("Table II: the gain sets against the paper (our rate, ours - paper)", header, rows)]
    for n in names:
        a = named[n]
        good = [r["row"] for r in a["rows"] if r["difference_pp"] is not None and abs(r["difference_pp"]) <= 10]
        bad = [r["row"] for r in a["rows"] if r["difference_pp"] is not None and abs(r["difference_pp"]) > 30]
        out.append(
            f"{n}: mean |ours - paper| {_pp(a['mean_abs_difference_pp']).lstrip('+')} pp; within 10 pp: "
            f"{', '.join(good) or 'none'}; off by more than 30 pp: {', '.join(bad) or 'none'}."
        )
    return out
