"""How Table II's trends depend on the frozen plant: the same campaign with one plant
parameter moved (the card-tip friction range shifted by +-0.1, the finger's press depth),
each sweep's success rates and their Spearman rank correlation with the paper's counts
(:func:`scipy.stats.spearmanr`), side by side.

Run each variant with ``regrasp run scoop --config VARIANT.toml`` (``[trial]`` fields) and
give the run directories to :func:`table` (or ``python -m
regrasp.experiments.scoop.sensitivity LABEL=DIR ...``).
"""

from __future__ import annotations

import csv
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from scipy.stats import spearmanr

from regrasp.experiments.scoop.settings import TABLE_II

__all__ = ["SWEEPS", "sweep_rates", "spearman_with_paper", "table"]

SWEEPS = ("alpha", "d", "v")
"""The sweeps with a trend (the swivel rows compare two tips, not a trend)."""


def sweep_rates(rows: Sequence[Mapping[str, str]]) -> dict[str, list[float]]:
    """Each Table II sweep's success rate per setting, from a run's ``trials.csv`` rows."""
    out: dict[str, list[float]] = {}
    for sweep in SWEEPS:
        rates = []
        for i in range(len(TABLE_II[sweep])):
            mine = [r for r in rows if r["table"] == "II" and r["sweep"] == sweep and int(r["setting"]) == i]
            rates.append(sum(r["success"] == "True" for r in mine) / len(mine) if mine else math.nan)
        out[sweep] = rates
    return out


def spearman_with_paper(sweep: str, rates: Sequence[float]) -> float:
    """Spearman's rho of ``rates`` against the paper's counts of ``sweep`` (NaN when either
    side is constant)."""
    paper = [s["paper_successes"] for s in TABLE_II[sweep]]
    if len(set(rates)) < 2:
        return math.nan
    return float(spearmanr(rates, paper).statistic)


def table(runs: Mapping[str, Path]) -> list[list[str]]:
    """Rows ``[variant, sweep, rates (%), rho]`` for each run directory."""
    out = []
    for label, root in runs.items():
        with open(Path(root) / "trials.csv", newline="") as f:
            rates = sweep_rates(list(csv.DictReader(f)))
        for sweep in SWEEPS:
            rho = spearman_with_paper(sweep, rates[sweep])
            out.append([label, sweep, " ".join(f"{100 * r:.0f}" for r in rates[sweep]), f"{rho:+.2f}"])
    return out


def main(argv: Sequence[str]) -> None:
    runs = {a.split("=", 1)[0]: Path(a.split("=", 1)[1]) for a in argv}
    print("| variant | sweep | success per setting [%] | Spearman vs paper |")
    print("|---|---|---|---|")
    for row in table(runs):
        print("| " + " | ".join(row) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
