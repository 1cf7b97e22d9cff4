"""The in-hand regrasp on both physics engines, MuJoCo and rapier: the same trials (the
campaign's specs and seeds), the same Rust controller, sensors and judge.

    python benches/compare_engines.py [--repetitions 5] [--seed 0] [--out runs/compare-engines]

Per trial: the outcome on each engine (success, failure phase, completion time) and the
largest difference of the cube's turned angle, x and y between the engines through the
rotation phase (from the start of rotating to the earlier of the two releases). Prints
Table 3 of each engine side by side and the per-object agreement (target: the angles
within 5 deg for objects A and B); writes ``compare_engines.json`` and
``compare_engines.png`` (per object, angle, x and y against time on both engines, one
repetition per setting, the rotation phase shaded) to ``--out``. The last line printed
is the JSON summary.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from regrasp.core.trial import TrialResult
from regrasp.experiments.inhand import InHandConfig, run_trial
from regrasp.experiments.inhand.campaign import paper_specs
from regrasp.plotting import pyplot, save

ENGINES = ("mujoco", "rapier")
ROTATING = 1


def rotation_window(a: TrialResult, b: TrialResult) -> tuple[float, float]:
    """From the start of rotating (t = 0) to the earlier of the two releases (s)."""
    ends = []
    for r in (a, b):
        s = r.series
        rot = np.flatnonzero(s["phase"] == ROTATING)
        ends.append(float(s["t"][rot[-1]]) if rot.size else 0.0)
    return 0.0, min(ends)


def differences(a: TrialResult, b: TrialResult) -> dict[str, float]:
    """Largest |difference| of turned angle (deg), x and y (mm) through the rotation."""
    lo, hi = rotation_window(a, b)
    sa, sb = a.series, b.series
    # Both record the same control ticks (same grasp duration and period).
    n = min(len(sa["t"]), len(sb["t"]))
    t = sa["t"][:n]
    window = (t >= lo) & (t <= hi)
    turned_a = np.degrees(sa["theta"][:n] - sa["theta"][0])
    turned_b = np.degrees(sb["theta"][:n] - sb["theta"][0])
    return {
        "angle_deg": float(np.max(np.abs(turned_a - turned_b)[window])) if window.any() else math.nan,
        "x_mm": float(np.max(np.abs(sa["x"][:n] - sb["x"][:n])[window]) * 1e3) if window.any() else math.nan,
        "y_mm": float(np.max(np.abs(sa["y"][:n] - sb["y"][:n])[window]) * 1e3) if window.any() else math.nan,
        "window_s": hi - lo,
    }


def plot(results: list[dict[str, Any]], series: dict[tuple[str, str, str], TrialResult], out: Path) -> Path:
    plt = pyplot()
    objects = sorted({r["object"] for r in results})
    settings = sorted({r["setting"] for r in results})
    fig, axes = plt.subplots(len(objects), 3, figsize=(13, 3.2 * len(objects)), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, obj in enumerate(objects):
        for k, setting in enumerate(settings):
            for engine, style in zip(ENGINES, ("-", "--")):
                r = series.get((obj, setting, engine))
                if r is None:
                    continue
                s = r.series
                label = f"{setting} {engine}"
                axes[i][0].plot(s["t"], np.degrees(s["theta"] - s["theta"][0]), style, color=colours[k], label=label)
                axes[i][1].plot(s["t"], s["x"] * 1e3, style, color=colours[k])
                axes[i][2].plot(s["t"], s["y"] * 1e3, style, color=colours[k])
            rot = series.get((obj, setting, "mujoco"))
            if rot is not None and k == 0:
                rel = np.flatnonzero(rot.series["phase"] == ROTATING)
                if rel.size:
                    for ax in axes[i]:
                        ax.axvspan(0.0, float(rot.series["t"][rel[-1]]), color="0.9", zorder=0)
        for ax, name in zip(axes[i], ("turned angle [deg]", "x [mm]", "y [mm]")):
            ax.set_title(f"object {obj}: {name}")
            ax.set_xlabel("time from the start of rotating [s]")
        axes[i][0].axhline(90.0, color="0.5", lw=0.8)
    axes[0][0].legend(fontsize=7, ncol=2)
    fig.suptitle(
        "MuJoCo (solid) and rapier (dashed), repetition 0 of each setting; rotation phase shaded (MuJoCo's E1)"
    )
    fig.tight_layout()
    return save(fig, out / "compare_engines.png")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="runs/compare-engines")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    specs = {e: paper_specs(InHandConfig(engine=e, repetitions=args.repetitions, seed=args.seed)) for e in ENGINES}
    results: list[dict[str, Any]] = []
    series: dict[tuple[str, str, str], TrialResult] = {}
    for m_spec, r_spec in zip(specs["mujoco"], specs["rapier"]):
        assert m_spec.seed == r_spec.seed and m_spec.key == r_spec.key
        runs = {"mujoco": run_trial(m_spec.params, m_spec.seed), "rapier": run_trial(r_spec.params, r_spec.seed)}
        key = m_spec.key
        row: dict[str, Any] = {"object": key["object"], "setting": key["setting"], "repetition": key["repetition"]}
        for engine, r in runs.items():
            row[engine] = {
                "success": r.success,
                "failure": r.failure,
                "completion_s": r.metrics["completion_s"],
                "release_s": r.metrics["release_s"],
                "final_angle_deg": r.metrics["final_angle_deg"],
                "max_angle_deg": r.metrics["max_angle_deg"],
            }
            if key["repetition"] == 0:
                series[(str(key["object"]), str(key["setting"]), engine)] = r
        row["rotation"] = differences(runs["mujoco"], runs["rapier"])
        results.append(row)

    objects = sorted({r["object"] for r in results})
    settings = sorted({r["setting"] for r in results})
    print("Table 3, success rate [%] (MuJoCo | rapier)")
    print("Experiment  " + "  ".join(f"{o:>17}" for o in objects))
    for s in settings:
        cells = []
        for o in objects:
            rows = [r for r in results if r["object"] == o and r["setting"] == s]
            m = sum(r["mujoco"]["success"] for r in rows)
            p = sum(r["rapier"]["success"] for r in rows)
            cells.append(f"{100 * m / len(rows):>5.0f} | {100 * p / len(rows):>5.0f} ({len(rows)})")
        print(f"{s:<10}  " + "  ".join(f"{c:>17}" for c in cells))
    agreement: dict[str, Any] = {}
    for o in objects:
        d = [r["rotation"]["angle_deg"] for r in results if r["object"] == o]
        dx = [r["rotation"]["x_mm"] for r in results if r["object"] == o]
        dy = [r["rotation"]["y_mm"] for r in results if r["object"] == o]
        agreement[o] = {
            "angle_max_deg": max(d),
            "angle_median_deg": float(np.median(d)),
            "x_max_mm": max(dx),
            "y_max_mm": max(dy),
            "within_5_deg": sum(v <= 5.0 for v in d),
            "trials": len(d),
        }
        a = agreement[o]
        print(
            f"object {o}: angle difference through rotation max {a['angle_max_deg']:.2f} deg, "
            f"median {a['angle_median_deg']:.2f} deg ({a['within_5_deg']}/{a['trials']} within 5 deg); "
            f"x max {a['x_max_mm']:.2f} mm, y max {a['y_max_mm']:.2f} mm"
        )
    for row in results:
        if row["mujoco"]["success"] != row["rapier"]["success"]:
            m, p = row["mujoco"], row["rapier"]
            print(
                f"differs: {row['object']} {row['setting']} rep {row['repetition']}: mujoco {m['failure'] or 'success'} "
                f"(final {m['final_angle_deg']:.1f} deg), rapier {p['failure'] or 'success'} "
                f"(final {p['final_angle_deg']:.1f}, max {p['max_angle_deg']:.1f} deg, release {p['release_s']:.3f} s)"
            )
    figure = plot(results, series, out)
    summary: dict[str, Any] = {"trials": len(results), "agreement": agreement, "figure": str(figure)}
    summary["successes"] = {e: sum(row[e]["success"] for row in results) for e in ENGINES}
    (out / "compare_engines.json").write_text(json.dumps({"summary": summary, "trials": results}, indent=2))
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
