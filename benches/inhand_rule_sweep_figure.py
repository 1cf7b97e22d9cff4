"""The sensing sweep of the three in-hand rules side by side: ``python
benches/inhand_rule_sweep_figure.py OUT.png RULE=SWEEP_DIR ...`` reads each sweep's
``inhand/sensing.csv`` (``regrasp sweep sensing --experiments inhand --set
inhand.catch_rule=RULE``), draws success against latency per frame rate (95 % Wilson
intervals), one panel per rule, and prints the Markdown table (rows rate x latency,
columns rules)."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

from regrasp.plotting import pyplot, save


def _rows(sweep_dir: Path) -> list[dict[str, float]]:
    with (sweep_dir / "inhand" / "sensing.csv").open() as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def main() -> None:
    out = Path(sys.argv[1])
    rules = dict(arg.split("=", 1) for arg in sys.argv[2:])
    data = {rule: _rows(Path(d)) for rule, d in rules.items()}
    plt = pyplot()
    fig, axes = plt.subplots(1, len(data), figsize=(4.2 * len(data), 3.6), sharey=True, squeeze=False)
    for ax, (rule, rows) in zip(axes[0], data.items()):
        for rate in sorted({r["rate_hz"] for r in rows}):
            mine = sorted((r for r in rows if r["rate_hz"] == rate), key=lambda r: r["latency_s"])
            xs = [1e3 * r["latency_s"] for r in mine]
            ys = [r["success_rate"] for r in mine]
            err = [[y - r["ci95_low"] for y, r in zip(ys, mine)], [r["ci95_high"] - y for y, r in zip(ys, mine)]]
            ax.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=f"{rate:g} fps")
        ax.set_title(rule)
        ax.set_xlabel("camera latency [ms]")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(True, alpha=0.3)
    axes[0][0].set_ylabel("success (95 % Wilson interval)")
    axes[0][-1].legend(fontsize=8)
    save(fig, out)
    first = next(iter(data.values()))
    print("| camera | " + " | ".join(data) + " |")
    print("|---|" + "---|" * len(data))
    for r0 in first:
        cells = []
        for rows in data.values():
            r = next(x for x in rows if x["rate_hz"] == r0["rate_hz"] and x["latency_s"] == r0["latency_s"])
            cells.append(
                f"{int(r['successes'])}/{int(r['trials'])} ({100 * r['ci95_low']:.0f}-{100 * r['ci95_high']:.0f} %)"
            )
        print(f"| {r0['rate_hz']:g} fps, {1e3 * r0['latency_s']:g} ms | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
