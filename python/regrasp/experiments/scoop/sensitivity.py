"""How Table II's trends depend on the frozen plant: the same campaign with one plant
parameter moved (the card-tip friction range shifted by +-0.1, the finger's press depth),
each sweep's success rates and their Spearman rank correlation with the paper's counts
(:func:`scipy.stats.spearmanr`), side by side.

Run each variant with ``regrasp run scoop --config VARIANT.toml`` (``[trial]`` fields) and
give the run directories to :func:`table` (or ``python -m
regrasp.experiments.scoop.sensitivity LABEL=DIR ...``).

:func:`margin_table` says what decides the trends: success against the strike's energy
margin over the cage's, E_strike - E_cage (eq. 2 with E_loss left out), E_cage either
the paper's eq. 3 or with the finger's press on the flat card counted
(``cage_energy_preloaded``); ``docs/scoop-trends.md`` reads it.
"""

from __future__ import annotations

import csv
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

from scipy.stats import spearmanr

from regrasp.experiments.scoop.settings import TABLE_II

__all__ = ["MARGIN_EDGES_MJ", "SWEEPS", "margin_table", "run_rows", "sweep_rates", "spearman_with_paper", "table"]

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


def run_rows(root: Path) -> list[dict[str, str]]:
    """The ``trials.csv`` rows of a run directory, or of all its ``seed-N`` runs pooled
    (a ``--seeds`` run)."""
    files = [root / "trials.csv"] if (root / "trials.csv").is_file() else sorted(root.glob("seed-*/trials.csv"))
    if not files:
        raise FileNotFoundError(f"no trials.csv in {root} nor in its seed-N directories")
    rows: list[dict[str, str]] = []
    for path in files:
        with open(path, newline="") as f:
            rows += list(csv.DictReader(f))
    return rows


def table(runs: Mapping[str, Path]) -> list[list[str]]:
    """Rows ``[variant, sweep, rates (%), rho]`` for each run directory (seeds pooled)."""
    out = []
    for label, root in runs.items():
        rates = sweep_rates(run_rows(Path(root)))
        for sweep in SWEEPS:
            rho = spearman_with_paper(sweep, rates[sweep])
            out.append([label, sweep, " ".join(f"{100 * r:.0f}" for r in rates[sweep]), f"{rho:+.2f}"])
    return out


MARGIN_EDGES_MJ = (-math.inf, -20.0, -10.0, 0.0, 5.0, 10.0, 20.0, 30.0, 40.0, math.inf)
"""Bins of the energy margin E_strike - E_cage (mJ) of :func:`margin_table`."""


def margin_table(
    rows: Sequence[Mapping[str, str]], cage: str = "cage_energy_preloaded", edges: Sequence[float] = MARGIN_EDGES_MJ
) -> list[tuple[float, float, int, int]]:
    """Table II's trend trials (alpha, d, v sweeps) binned by the margin
    ``strike_energy - cage`` (mJ): ``(low, high, trials, successes)`` per non-empty bin
    [low, high). Trials without a strike (NaN energy) are left out."""
    margins, ok = [], []
    for r in rows:
        if r["table"] != "II" or r["sweep"] not in SWEEPS:
            continue
        margin = 1e3 * (float(r["strike_energy"]) - float(r[cage]))
        if math.isfinite(margin):
            margins.append(margin)
            ok.append(r["success"] == "True")
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        inside = [k for m, k in zip(margins, ok) if lo <= m < hi]
        if inside:
            out.append((lo, hi, len(inside), sum(inside)))
    return out


def main(argv: Sequence[str]) -> None:
    runs = {a.split("=", 1)[0]: Path(a.split("=", 1)[1]) for a in argv}
    print("| variant | sweep | success per setting [%] | Spearman vs paper |")
    print("|---|---|---|---|")
    for row in table(runs):
        print("| " + " | ".join(row) + " |")
    for label, root in runs.items():
        rows = run_rows(Path(root))
        print(f"\n{label}: success against E_strike - E_cage [mJ], eq. 3 / with the finger's press counted")
        print("| margin [mJ] | trials (eq. 3) | success (eq. 3) | trials (press) | success (press) |")
        print("|---|---|---|---|---|")
        plain = {(lo, hi): (n, k) for lo, hi, n, k in margin_table(rows, "cage_energy")}
        pressed = {(lo, hi): (n, k) for lo, hi, n, k in margin_table(rows)}
        for lo, hi in zip(MARGIN_EDGES_MJ[:-1], MARGIN_EDGES_MJ[1:]):
            cells = []
            for got in (plain.get((lo, hi)), pressed.get((lo, hi))):
                cells += [str(got[0]), f"{100 * got[1] / got[0]:.0f} %"] if got else ["0", "-"]
            print(f"| {lo:g} .. {hi:g} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
