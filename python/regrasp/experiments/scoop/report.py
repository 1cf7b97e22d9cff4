"""Figures of the reproduction of the scooping paper: Table II's sweeps against the paper's, and the
success-rate map over (alpha, d)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from regrasp.plotting import pyplot, save


def plot_sweeps(root: Path, summary: Mapping[str, Any]) -> Path:
    plt = pyplot()
    fig, axes = plt.subplots(1, 4, figsize=(14.0, 3.4), dpi=120)
    for ax, sweep, xlabel in zip(axes, ("alpha", "d", "v", "swivel"), ("alpha [deg]", "d [mm]", "v (paper) [m/s]", "")):
        entries = summary["sweeps"][sweep]
        ours = [100 * e["successes"] / max(e["trials"], 1) for e in entries]
        paper = [100 * e["paper_successes"] / e["paper_trials"] for e in entries]
        if sweep == "swivel":
            labels = [f"{e['beta']:.0f}° {e['tip']}" for e in entries]
            x = np.arange(len(entries))
            ax.bar(x - 0.2, ours, 0.4, label="regrasp")
            ax.bar(x + 0.2, paper, 0.4, label="paper")
            ax.set_xticks(x, labels, rotation=20, fontsize=7)
        else:
            values = [e["value"] * (1e3 if sweep == "d" else 1) for e in entries]
            ax.plot(values, ours, "o-", label="regrasp")
            ax.plot(values, paper, "s--", label="paper")
            ax.set_xlabel(xlabel)
        rho = summary["spearman_with_paper"].get(sweep)
        ax.set_title(f"{sweep}" + (f" (Spearman {rho:+.2f})" if rho is not None else ""), fontsize=9)
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("success rate [%]")
    axes[0].legend(fontsize=8)
    fig.suptitle("Two-digit scooping (the scooping paper's Table II)")
    return save(fig, root / "table2_sweeps.png")


def plot_map(root: Path, summary: Mapping[str, Any]) -> Path:
    plt = pyplot()
    m = summary["map"]
    rate = 100 * np.array([[np.nan if v is None else v for v in row] for row in m["success_rate"]], dtype=float)
    fig, ax = plt.subplots(figsize=(5.6, 4.2), dpi=120)
    d_mm = [1e3 * d for d in m["d"]]
    mesh = ax.imshow(rate, origin="lower", cmap="viridis", vmin=0, vmax=100, aspect="auto")
    ax.set_xticks(range(len(d_mm)), [f"{d:.0f}" for d in d_mm])
    ax.set_yticks(range(len(m["alpha_deg"])), [f"{a:.0f}" for a in m["alpha_deg"]])
    for i in range(rate.shape[0]):
        for j in range(rate.shape[1]):
            if np.isfinite(rate[i, j]):
                ax.text(
                    j,
                    i,
                    f"{rate[i, j]:.0f}",
                    ha="center",
                    va="center",
                    color="w" if rate[i, j] < 60 else "k",
                    fontsize=8,
                )
            else:
                ax.text(j, i, "out of\nreach", ha="center", va="center", color="0.4", fontsize=6)
    fig.colorbar(mesh, ax=ax, label="success rate [%]")
    ax.set_xlabel("d [mm]")
    ax.set_ylabel("attack angle alpha [deg]")
    ax.set_title(f"Scooping success over (alpha, d), {m['trials_per_cell']} trials a cell")
    return save(fig, root / "map_alpha_d.png")
