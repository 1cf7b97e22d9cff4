"""A few trials per setting of seed 004's Tables I and II, side by side with the paper's.

    python benches/scoop_trends.py --trials 10 --workers 2

Not the campaign (that is the shared campaign runner's job, with 30 trials per setting
and a result store): a plain loop that shows the trends. It prints Table I (single
digit: v'_x and omega_y against v_x and against alpha) and Table II (success against
alpha, d, v and tip at beta) with the paper's figures, the Spearman rank correlation of
each sweep with the paper's row, the cage energy of eq. 3 beside the card's kinetic
energy at the strike (eq. 2 says success needs the latter to exceed the former plus
losses), and, as its last line, one JSON object in the shape of the campaign's
summary.json.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

from regrasp.experiments.scoop import TABLE_I, TABLE_II, config_for, paper_figures, run_trial


def _trial(args: tuple[dict[str, Any], int]) -> dict[str, Any]:
    setting, seed = args
    r = run_trial(config_for(setting), seed)
    keys = ("vx", "vx_after", "omega_y_deg_s", "cage_energy", "strike_energy")
    return {"success": r.success, "failure": r.failure, **{k: r.metrics[k] for k in keys}}


def ranks(x: list[float]) -> np.ndarray:
    """Ranks 1..n, ties sharing their mean rank."""
    a = np.asarray(x, dtype=float)
    order = np.argsort(a, kind="stable")
    r = np.empty(len(a))
    i = 0
    while i < len(a):
        j = i
        while j + 1 < len(a) and a[order[j + 1]] == a[order[i]]:
            j += 1
        r[order[i : j + 1]] = 0.5 * (i + j) + 1
        i = j + 1
    return r


def spearman(x: list[float], y: list[float]) -> float:
    rx, ry = ranks(x), ranks(y)
    if rx.std() == 0 or ry.std() == 0:
        return math.nan
    return float(np.corrcoef(rx, ry)[0, 1])


def _label(sweep: str, setting: dict[str, Any]) -> str:
    if sweep == "alpha":
        return f"alpha {setting['alpha_deg']:.0f}"
    if sweep == "d":
        return f"d {setting['d'] * 1e3:.0f} mm"
    if sweep == "v":
        return f"gain {setting['strike_gains'][1]:.0f} (v_x {setting['paper_vx']:.2f})"
    return f"beta {setting['beta_deg']:.0f} {setting['tip']}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--seed-offset", type=int, default=0)
    args = parser.parse_args()
    start = time.perf_counter()
    seeds = range(args.seed_offset, args.seed_offset + args.trials)
    summary: dict[str, Any] = {"sweeps": {}, "single_digit": {}}
    with ProcessPoolExecutor(args.workers) as pool:

        def run(setting: dict[str, Any]) -> list[dict[str, Any]]:
            return list(pool.map(_trial, [(setting, s) for s in seeds]))

        print("Table I, single digit (means over trials; paper's figures in brackets)")
        for sweep, key in (("v", "paper_vx"), ("alpha", "alpha_deg")):
            rows = []
            for setting in TABLE_I[sweep]:
                res = run(setting)
                row = {k: float(np.nanmean([r[k] for r in res])) for k in ("vx", "vx_after", "omega_y_deg_s")}
                paper = paper_figures(setting)
                label = f"v_x {paper['vx']:.2f}" if sweep == "v" else f"alpha {setting['alpha_deg']:.0f}"
                print(
                    f"  {label:12s}  v_x {row['vx']:.2f} m/s   v'_x {row['vx_after']:+.3f} [{paper['vx_after']:+.3f}] m/s   "
                    f"omega_y {row['omega_y_deg_s']:+6.0f} [{paper['omega_y_deg_s']:+5.0f}] deg/s"
                )
                entry = {"vx": round(row["vx"], 3), "vx_after": round(row["vx_after"], 3), "omega_y_deg_s": round(row["omega_y_deg_s"], 1)}
                if sweep == "alpha":
                    entry = {"alpha": setting["alpha_deg"], **entry}
                rows.append(entry)
            summary["single_digit"][sweep] = rows
            x = [r["vx"] for r in rows] if sweep == "v" else [r["alpha"] for r in rows]
            sign = 1 if sweep == "v" else -1
            rho_v = spearman(x, [r["vx_after"] for r in rows])
            rho_w = spearman(x, [-r["omega_y_deg_s"] for r in rows])
            print(f"  rank correlation with {sweep}: v'_x {rho_v:+.2f}, |omega_y| {rho_w:+.2f} (paper: {sign:+d}, {sign:+d})")

        print(f"Table II, two digits: successes / {args.trials} [paper / 30]")
        for sweep, settings in TABLE_II.items():
            rows, sim, paper = [], [], []
            for setting in settings:
                res = run(setting)
                n_ok = sum(r["success"] for r in res)
                failures: dict[str, int] = {}
                for r in res:
                    if r["failure"]:
                        failures[r["failure"]] = failures.get(r["failure"], 0) + 1
                vx = float(np.nanmean([r["vx"] for r in res]))
                # Eqs. 2-3: the cage energy against the card's kinetic energy at the strike.
                e_cage = float(np.nanmean([r["cage_energy"] for r in res]))
                e_kin = float(np.nanmean([r["strike_energy"] for r in res]))
                label = _label(sweep, setting)
                energy = f"E_cage {e_cage * 1e3:5.1f} mJ / E_kin {e_kin * 1e3:5.1f} mJ" if math.isfinite(e_cage) else ""
                print(f"  {sweep:6s} {label:26s} {n_ok:3d}/{args.trials} [{setting['paper_successes']:2d}/30]  v_x {vx:.2f} m/s  {energy}  {failures}")
                entry: dict[str, Any] = {"successes": n_ok, "trials": args.trials}
                if sweep == "swivel":
                    entry = {"beta": setting["beta_deg"], "tip": setting["tip"], **entry}
                else:
                    value = {"alpha": setting.get("alpha_deg"), "d": setting.get("d"), "v": round(vx, 3)}[sweep]
                    if sweep == "v":
                        entry["paper_vx"] = setting["paper_vx"]
                    entry = {"value": value, **entry}
                rows.append(entry)
                sim.append(n_ok)
                paper.append(setting["paper_successes"])
            summary["sweeps"][sweep] = rows
            if sweep != "swivel":
                print(f"  Spearman rank correlation with the paper's row: {spearman(sim, paper):+.2f}")
    print(f"{time.perf_counter() - start:.0f} s for {args.trials} trials per setting on {args.workers} workers")
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
