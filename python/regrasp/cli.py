"""The `regrasp` command line."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence


def _singularity(args: argparse.Namespace) -> int:
    from regrasp import singularity
    from regrasp.kinematics import PlanarFinger

    finger = PlanarFinger.paper(args.side)
    print(f"Singular theta2 of seed 000's {args.side} finger (eq. 12, principal root):")
    print(f"  {'theta_F [deg]':>14}  {'theta2 [deg]':>12}")
    for tf, t2 in singularity.singular_table(finger, [0, 30, 45, 60, 65, 70, 80, 90]):
        print(f"  {tf:14.1f}  {t2:12.3f}")
    d = singularity.paper_discrepancy(finger)
    print(
        f"At theta_F = 90 deg the paper prints theta2 = {d.paper_deg:.2f} deg; eq. 12 gives "
        f"{d.eq12_deg:.2f} deg. The printed value is atan(r/L1) = {d.paper_matches_l1_deg:.2f} deg, "
        f"and det A there is {d.det_at_paper_value:.4f} m, not 0: this package follows eq. 12."
    )
    path = singularity.plot_det_map(finger, Path(args.out) / "singularity.png")
    print(f"Map of det A over (theta2, theta_F): {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="regrasp", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("singularity", help="singular theta2 of seed 000's finger and a map of det A (Fig. 13)")
    p.add_argument("--side", choices=["left", "right"], default="left")
    p.add_argument("--out", default="runs/singularity", help="output directory (default: %(default)s)")
    p.set_defaults(func=_singularity)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
