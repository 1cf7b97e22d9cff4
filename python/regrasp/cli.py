"""The `regrasp` command line.

regrasp singularity                 where seed 000's rolling IK is singular (Fig. 13)
regrasp run inhand [options]        seed 000's 60 regraspings: Table 3, Figs. 6-8, 14
regrasp run scoop [options]         seed 004: Tables I and II and a map over (alpha, d)
regrasp sweep camera [options]      in-hand success against camera rate and latency
regrasp run throwcatch [options]    seed 001: throw, refine from the camera, catch at the apex
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path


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


def _load_inhand(args: argparse.Namespace):
    from regrasp.experiments.config_errors import load_toml, validate
    from regrasp.experiments.inhand.config import InHandExperiment

    text = None
    if args.config:
        experiment, text = load_toml(InHandExperiment, args.config)
    else:
        experiment = InHandExperiment()
    overrides = {}
    if args.seed is not None:
        overrides["seed"] = args.seed
    if getattr(args, "repetitions", None) is not None:
        overrides["repetitions"] = args.repetitions
    if overrides:
        experiment = validate(InHandExperiment, {**experiment.model_dump(), **overrides})
    return experiment, text


def _print_table(title: str, header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
    from rich.console import Console
    from rich.table import Table

    table = Table(title=title)
    for h in header:
        table.add_column(h, justify="right")
    for r in rows:
        table.add_row(*r)
    Console(width=max(Console().width, 120)).print(table)


def _run_inhand(args: argparse.Namespace) -> int:
    from regrasp.experiments.inhand import campaign, report

    experiment, text = _load_inhand(args)
    out = Path(args.out)
    n = len(experiment.objects) * len(experiment.settings) * experiment.repetitions
    print(f"In-hand regrasping (seed 000): {n} trials, seed {experiment.seed}, results in {out}")
    start = time.perf_counter()
    store = campaign.run(experiment, out, workers=args.workers, progress=not args.quiet, config_text=text)
    wall = time.perf_counter() - start
    trials = list(store.stored().values())
    summary = campaign.summarize(experiment, trials)
    header, rows = campaign.table3_rows(experiment, trials)
    _print_table("Table 3: success rate [%] per setting and object", header, rows)
    print(
        f"{summary['successes']}/{summary['trials']} successful; completion time of the successes: "
        f"max {summary['max_completion_s']:.3f} s, mean {summary['mean_completion_s']:.3f} s"
        if summary["max_completion_s"] is not None
        else f"{summary['successes']}/{summary['trials']} successful"
    )
    if summary["failures"]:
        print("failures by phase: " + ", ".join(f"{k} {v}" for k, v in sorted(summary["failures"].items())))
    names = [s.name for s in experiment.settings]
    figures = [
        *report.plot_e1(store, experiment, "E1" if "E1" in names else names[0]),
        report.plot_theta2(store, experiment),
    ]
    if args.video:
        from regrasp.experiments.inhand.campaign import paper_specs

        spec = paper_specs(experiment)[0]
        figures.append(report.render_video(spec.params, spec.seed, out / "trial_00000.mp4"))
    print(
        f"wall time {wall:.1f} s. Files: {out}/summary.json, {out}/trials.csv, {out}/series/, "
        + ", ".join(p.name for p in figures)
    )
    return 0 if summary["trials"] == summary["expected_trials"] else 1


def _sweep_camera(args: argparse.Namespace) -> int:
    from regrasp.experiments.inhand import campaign, report

    experiment, _ = _load_inhand(args)
    out = Path(args.out)
    fps, latency = args.fps, args.latency
    n = len(fps) * len(latency) * len(experiment.objects) * len(experiment.settings) * experiment.repetitions
    print(f"Camera sweep of the in-hand regrasp: {len(fps)} rates x {len(latency)} latencies, {n} trials, in {out}")
    store, summary = campaign.camera_sweep(
        experiment, out, fps=fps, latency=latency, workers=args.workers, progress=not args.quiet
    )
    header = ["fps", *[f"{lat * 1e3:g} ms" for lat in latency]]
    rows = []
    for f in fps:
        row = [f"{f:g}"]
        for lat in latency:
            g = next(g for g in summary["grid"] if g["fps"] == f and g["latency"] == lat)
            t = f"{g['mean_completion_s']:.3f} s" if g["mean_completion_s"] is not None else "-"
            row.append(f"{100 * g['success_rate']:.0f}% ({g['successes']}/{g['trials']}), {t}")
        rows.append(row)
    _print_table("Success rate and mean completion time, by camera rate and latency", header, rows)
    path = report.plot_camera_sweep(out, summary["grid"])
    print(f"Files: {out}/summary.json, {out}/trials.csv, {path.name}")
    return 0


def _run_scoop(args: argparse.Namespace) -> int:
    from regrasp.experiments.scoop import campaign, report

    out = Path(args.out)
    seed = 0 if args.seed is None else args.seed
    n = len(campaign.specs(args.trials, args.map_trials, seed))
    print(
        f"Scooping a thin card (seed 004): {n} trials ({args.trials} per setting, {args.map_trials} per map cell), "
        f"seed {seed}, results in {out}"
    )
    start = time.perf_counter()
    _, summary = campaign.run(
        out, trials=args.trials, map_trials=args.map_trials, seed=seed, workers=args.workers, progress=not args.quiet
    )
    wall = time.perf_counter() - start
    _print_table("Table I: single digit, means over trials (paper in brackets)", *campaign.table1_rows(summary))
    _print_table("Table II: two digits, successes (paper)", *campaign.table2_rows(summary))
    rho = ", ".join(f"{k} {v:+.2f}" for k, v in summary["spearman_with_paper"].items())
    print(f"Spearman rank correlation with the paper's rows: {rho}")
    figures = [report.plot_sweeps(out, summary)]
    if "map" in summary:
        m = summary["map"]
        header = ["alpha \\ d", *[f"{1e3 * d:.0f} mm" for d in m["d"]]]
        rows = [
            [f"{a:.0f} deg", *["out of reach" if r is None else f"{100 * r:.0f}%" for r in row]]
            for a, row in zip(m["alpha_deg"], m["success_rate"])
        ]
        _print_table("Success rate over (alpha, d)", header, rows)
        figures.append(report.plot_map(out, summary))
    print(
        f"wall time {wall:.1f} s ({1e3 * wall / max(n, 1):.0f} ms a trial over the pool). Files: {out}/summary.json, "
        f"{out}/trials.csv, {out}/series/, " + ", ".join(p.name for p in figures)
    )
    return 0


_SHORT = {
    "drift_x": "dx",
    "short_z": "sz",
    "over_z": "oz",
    "rotation": "rot",
    "dropped": "drop",
    "grasp": "gr",
    "plan": "plan",
}


def _load_throwcatch(args: argparse.Namespace):
    from regrasp.experiments.config_errors import load_toml, validate
    from regrasp.experiments.throwcatch.config import ThrowCatchExperiment

    text = None
    if args.config:
        experiment, text = load_toml(ThrowCatchExperiment, args.config)
    else:
        experiment = ThrowCatchExperiment()
    data = experiment.model_dump()
    if args.seed is not None:
        data["seed"] = args.seed
    if args.iterations is not None:
        data["refinement"] = {**data["refinement"], "iterations": args.iterations}
    if args.trials is not None:
        data["evaluation_trials"] = args.trials
    return validate(ThrowCatchExperiment, data), text


def _run_throwcatch(args: argparse.Namespace) -> int:
    from regrasp.experiments.throwcatch import campaign, report

    experiment, text = _load_throwcatch(args)
    out = Path(args.out)
    n = campaign.expected_trials(experiment)
    print(
        f"Throw and catch (seed 001): {len(experiment.objects)} objects, {experiment.refinement.iterations} "
        f"refinement iterations, {experiment.evaluation_trials} evaluation throws each; {n} trials, "
        f"seed {experiment.seed}, results in {out}"
    )
    start = time.perf_counter()
    store = campaign.run(experiment, out, workers=args.workers, progress=not args.quiet, config_text=text)
    wall = time.perf_counter() - start
    summary = json.loads((out / "summary.json").read_text())
    iterations = experiment.refinement.iterations
    rows = []
    for name, o in summary["objects"].items():
        marks = [
            "ok" if ok else _SHORT.get(f, f or "?")
            for ok, f in zip(o["success_per_iteration"], o["failure_per_iteration"])
        ]
        ev = o["evaluation"]
        rate = f"{100 * ev['success_rate']:.0f}% ({ev['successes']}/{ev['trials']})" if ev["trials"] else "-"
        rows.append([name, *marks, str(o["iterations_to_converge"] or "-"), rate])
    for row, o in zip(rows, summary["objects"].values()):
        b = o["baseline"]
        row.append(f"{100 * b['success_rate']:.0f}% ({b['successes']}/{b['trials']})" if b["trials"] else "-")
    header = ["object", *[str(k + 1) for k in range(iterations)], "conv.", "after", "no refinement"]
    _print_table("Catch per refinement iteration; success after convergence (randomised grasps)", header, rows)
    print("failures (Fig. 4): " + ", ".join(f"{v} {k}" for k, v in _SHORT.items()))
    rate = summary["success_rate_after_convergence"]
    print(f"success rate after convergence: {100 * rate:.1f}%" if rate is not None else "no evaluation throws")
    base = summary["success_rate_without_refinement"]
    if base is not None:
        print(f"success rate of the same throws without refinement (no residual): {100 * base:.1f}%")
    if summary["tracking"]:
        header = ["object", "model", "max |q - q_d| [rad]", "worst joint", "caught"]
        rows = []
        for name, models in summary["tracking"].items():
            for model, d in models.items():
                worst = max(d["per_joint"], key=lambda j: d["per_joint"][j])
                rows.append([name, model, f"{d['max_joint_error']:.4f}", worst, "yes" if d["success"] else "no"])
        _print_table(
            "Computed-torque tracking of one throw, object in hand (the residual learned with the identified model)",
            header,
            rows,
        )
    e = summary["identification"]["errors"]
    print(
        "identified model: torque error per joint (relative RMS) "
        + " ".join(f"{x:.3f}" for x in e["torque_rel_rms"])
        + f", H error {e['mass_matrix_rel']:.3f}, g error {e['gravity_rel']:.3f}"
    )
    figures = [
        *report.plot_trajectories(store, experiment),
        *report.plot_tracking(store, experiment),
        report.plot_refinement(store, experiment, summary),
    ]
    print(
        f"wall time {wall:.1f} s. Files: {out}/summary.json, {out}/trials.csv, {out}/series/, "
        + ", ".join(p.name for p in figures)
    )
    return 0 if summary["trials"] == summary["expected_trials"] else 1


def _common(p: argparse.ArgumentParser, out: str) -> None:
    p.add_argument("--out", default=out, help="run directory (default: %(default)s); rerun to resume")
    p.add_argument("--seed", type=int, default=None, help="campaign seed (default: the config's, 0)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: every core)")
    p.add_argument("--config", default=None, help="TOML file replacing the paper's objects, settings, ...")
    p.add_argument("--repetitions", type=int, default=None, help="repetitions per object and setting")
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="regrasp", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("singularity", help="singular theta2 of seed 000's finger and a map of det A (Fig. 13)")
    p.add_argument("--side", choices=["left", "right"], default="left")
    p.add_argument("--out", default="runs/singularity", help="output directory (default: %(default)s)")
    p.set_defaults(func=_singularity)

    run = sub.add_parser("run", help="run an experiment's campaign").add_subparsers(dest="experiment", required=True)
    p = run.add_parser("inhand", help="seed 000: rotate, release and catch a cube (Table 3)")
    _common(p, "runs/inhand")
    p.add_argument("--video", action="store_true", help="also render the first trial to MP4 (headless GL)")
    p.set_defaults(func=_run_inhand)

    p = run.add_parser("scoop", help="seed 004: scoop a card off a table (Tables I and II, a map over alpha and d)")
    p.add_argument("--out", default="runs/scoop", help="run directory (default: %(default)s); rerun to resume")
    p.add_argument("--seed", type=int, default=None, help="campaign seed (default 0)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: every core)")
    p.add_argument(
        "--trials", type=int, default=30, help="trials per setting of Tables I and II (default: %(default)s)"
    )
    p.add_argument(
        "--map-trials",
        type=int,
        default=10,
        help="trials per cell of the (alpha, d) map; 0: no map (default: %(default)s)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_run_scoop)

    p = run.add_parser("throwcatch", help="seed 001: throw up, refine from a slow camera, catch at the apex")
    p.add_argument("--out", default="runs/throwcatch", help="run directory (default: %(default)s); rerun to resume")
    p.add_argument("--seed", type=int, default=None, help="campaign seed (default: the config's, 0)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: every core)")
    p.add_argument("--config", default=None, help="TOML file replacing the objects, throw, camera, ...")
    p.add_argument("--iterations", type=int, default=None, help="refinement iterations per object (default 10)")
    p.add_argument(
        "--trials", type=int, default=None, help="evaluation throws per object after refinement (default 20)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_run_throwcatch)

    sweep = sub.add_parser("sweep", help="parameter sweeps").add_subparsers(dest="sweep", required=True)
    p = sweep.add_parser("camera", help="in-hand success against camera rate and latency")
    _common(p, "runs/inhand-camera-sweep")
    p.add_argument("--fps", type=float, nargs="+", default=[1000, 700, 500, 250, 120, 60, 30])
    p.add_argument("--latency", type=float, nargs="+", default=[0.001, 0.005, 0.02], help="seconds")
    p.set_defaults(func=_sweep_camera)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    from regrasp.campaign import CampaignMismatch
    from regrasp.experiments.config_errors import ConfigError

    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (ConfigError, CampaignMismatch) as e:
        print(f"regrasp: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
