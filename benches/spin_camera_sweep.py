"""How the spin's catch depends on the camera's frame period T_v (eq. 10 of
"Nonprehensile Manipulation for Rapid Object Spinning via Multisensory Learning from
Demonstration"): the learned spin (no gaiting) at several frame rates, with both catch
rules, on evaluation seeds. Eq. 10 as written fires at the first frame past
``phi_d - omega (T_v + T_a)``, so its stop lands uniformly up to ``omega T_v`` short: a
mean of ``-omega T_v / 2`` and a spread of ``omega T_v / sqrt(12)``; extrapolating the
newest frame to each 1 kHz tick leaves the rate estimate's error over ``T_v + T_a``.

    python benches/spin_camera_sweep.py [--seed 100] [--trials 10] [--out DIR]
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile
from pathlib import Path

import numpy as np

from regrasp.experiments.protocol import CampaignOptions, stored_trials
from regrasp.experiments.registry import get

RATES = (5.0, 12.5, 30.0, 100.0)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=100)
    parser.add_argument("--trials", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()
    root = args.out or Path(tempfile.mkdtemp(prefix="spin-sweep-"))
    spin = get("spin")
    rows = []
    for timing in ("frame", "extrapolated"):
        for fps in RATES:
            overrides = {
                "seed": args.seed,
                "trials": args.trials,
                "gaiting": False,
                "camera": {"fps": fps},
                "controller": {"timing": timing},
            }
            config, _ = spin.load_config(None, overrides)
            out = root / f"{timing}-{fps:g}fps"
            outcome = spin.execute(config, out, CampaignOptions(workers=args.workers, progress=False))
            trials = stored_trials(outcome.store)
            errors = np.array([float(t.row["error_deg"]) for t in trials])
            rates = np.array([float(t.row["peak_rate"]) for t in trials])
            omega = float(np.median(rates))
            rows.append(
                {
                    "timing": timing,
                    "fps": fps,
                    "mean_error_deg": float(errors.mean()),
                    "std_error_deg": float(errors.std(ddof=1)),
                    "successes": sum(t.success for t in trials),
                    "trials": len(trials),
                    "frame_rule_mean_deg": -math.degrees(omega / fps) / 2,
                    "frame_rule_std_deg": math.degrees(omega / fps) / math.sqrt(12),
                }
            )
            print(json.dumps(rows[-1]))
    (root / "sweep.json").write_text(json.dumps(rows, indent=2))
    print(f"{'rule':>13} {'fps':>6} {'mean err':>9} {'std':>6} {'ok':>6}   frame-rule prediction (mean, std)")
    for r in rows:
        print(
            f"{r['timing']:>13} {r['fps']:>6g} {r['mean_error_deg']:>9.2f} {r['std_error_deg']:>6.2f} "
            f"{r['successes']:>3}/{r['trials']:<3}  {r['frame_rule_mean_deg']:.2f}, {r['frame_rule_std_deg']:.2f}"
        )


if __name__ == "__main__":
    main()
