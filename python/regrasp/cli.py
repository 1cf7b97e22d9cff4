"""The `regrasp` command line, built from the experiment registry.

regrasp list                        the registered experiments and the papers they reproduce
regrasp run <experiment> [options]  run (or resume) an experiment's campaign on evaluation seeds
regrasp report RUN_DIR [--markdown] a stored run's tables, from its files
regrasp export RUN_DIR [--format F]  a stored run as a dataset: LeRobot (v3.0 layout) or Parquet
regrasp reproduce [--results FILE]  the runs behind every figure of docs/results.md
regrasp sweep camera [options]      in-hand success against camera rate and latency
regrasp sweep sensing [options]     every camera strategy against camera rate, latency and noise
regrasp sweep robustness NAME...    success as the plant moves away from the controller's model
regrasp singularity                 where the in-hand paper's rolling IK is singular (Fig. 13)

Every `regrasp run` takes --out, --seeds N (the campaign on the first N seeds of the
evaluation block, 5000, 5001, ..., one sub-directory each; default 5) or --seed N (one
seed; a seed a parameter was fitted on needs --calibration-seed; a development seed, one
whose results were seen while parameters were chosen, is marked as such in summary.json
and the report), --workers, --config FILE.toml and --quiet, and the experiment's own
options (`regrasp run <experiment> --help`). Rerunning the same command resumes an
interrupted campaign. --faults FILE.toml runs the fault campaign instead: a subset of the
trials once per named sensor or timing fault, on one seed (--seed, or development seed
100: a fault campaign is no evaluation).

Campaigns and sweeps run on a local process pool, or on Dask with --executor dask:
--scheduler tcp://host:8786 for a running cluster, or a LocalCluster of --workers
processes on this machine (pip install "regrasp[cluster]"); --dashboard serves its
dashboard. The files are the same, byte for byte, on either.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from regrasp.campaign.executors import ExecutorChoice, ExecutorError, ExecutorKind, open_executor
from regrasp.core.calibration import EVALUATION_SEED_BASE
from regrasp.experiments.protocol import CampaignOptions, Experiment, Table

if TYPE_CHECKING:
    from regrasp.experiments.multiseed import Execute


def _print_table(table: Table) -> None:
    from rich.console import Console
    from rich.table import Table as RichTable

    out = RichTable(title=table.title)
    for h in table.header:
        out.add_column(h, justify="right")
    for r in table.rows:
        out.add_row(*r)
    Console(width=max(Console().width, 120)).print(out)


def _shared_overrides(args: argparse.Namespace) -> dict[str, object]:
    return {"seed": args.seed} if args.seed is not None else {}


def _executor_choice(args: argparse.Namespace) -> ExecutorChoice:
    """--executor, --scheduler and --dashboard (a scheduler or a dashboard alone means Dask)."""
    kind: ExecutorKind = args.executor or ("dask" if args.scheduler is not None or args.dashboard else "pool")
    return ExecutorChoice(kind, args.scheduler, args.dashboard)


def _print_items(items: Sequence[Table | str], *, markdown: bool = False) -> None:
    if markdown:
        from regrasp.experiments.stored_report import markdown as to_markdown

        print(to_markdown(items), end="")
        return
    for item in items:
        if isinstance(item, Table):
            _print_table(item)
        else:
            print(item)


def _single_seed(experiment: Experiment, args: argparse.Namespace, text: str | None) -> int | None:
    """The one seed a run is asked for (--seed, else a config file's ``seed``), checked
    against the calibration seeds; None for a run on evaluation seeds."""
    import tomllib

    from regrasp.core.calibration import calibration_seeds
    from regrasp.core.config_errors import ConfigError

    seed = args.seed
    if seed is None and text is not None:
        seed = tomllib.loads(text).get("seed")
    if seed is not None and args.seeds is not None:
        raise ConfigError("--seeds N runs evaluation seeds: it excludes --seed (or a config file's seed)")
    if seed is None and args.development_seeds and args.seeds is None:
        raise ConfigError("--development-seeds takes its number of seeds from --seeds N")
    if seed is None:
        if args.calibration_seed:
            raise ConfigError("--calibration-seed marks a run of one seed: give it with --seed N")
        return None
    fitted = sorted(calibration_seeds(experiment.calibration))
    if seed in fitted and not args.calibration_seed:
        raise ConfigError(
            f"seed {seed} is a calibration seed of {experiment.name} (parameters were fitted on seeds "
            f"{fitted}): evaluate on the evaluation block (--seeds N), or pass --calibration-seed to run it "
            "as a calibration run"
        )
    return int(seed)


def _unsupported(experiment: Experiment, args: argparse.Namespace) -> None:
    """Refuses a shared option the plug-in declares it cannot run, with its reason."""
    from regrasp.core.config_errors import ConfigError

    asked = {"faults": args.faults is not None, "seeds": args.seeds is not None, "executor": args.executor == "dask"}
    for option, reason in experiment.unsupported.items():
        if asked.get(option):
            raise ConfigError(f"{experiment.name} does not support --{option}: {reason}")


def _run(experiment: Experiment, args: argparse.Namespace) -> int:
    _unsupported(experiment, args)
    values = vars(args)
    overrides = {**_shared_overrides(args), **experiment.config_overrides(values)}
    config, text = experiment.load_config(args.config, overrides)
    out = Path(args.out)
    options = CampaignOptions(
        workers=args.workers,
        progress=not args.quiet,
        extras=experiment.run_extras(values),
        executor=_executor_choice(args),
    )
    seed = _single_seed(experiment, args, text)
    if args.realtime:
        return _run_realtime(experiment, args, config, text)
    if args.faults is not None:
        if args.seeds is not None:
            from regrasp.core.config_errors import ConfigError

            raise ConfigError("--faults runs one seed: give it with --seed N, not --seeds")
        if seed is None:
            from regrasp.core.calibration import FIRST_BLOCK

            config = config.model_copy(update={"seed": FIRST_BLOCK[0]})
        return _run_faults(experiment, config, Path(args.faults), out, options)
    if seed is None:
        return _run_seeds(experiment, args, config, text, options)
    print(experiment.announce(config, out))
    start = time.perf_counter()
    outcome = experiment.execute(config, out, options, config_text=text)
    wall = time.perf_counter() - start
    _print_items(experiment.report(config, outcome.summary))
    figures = experiment.figures(config, outcome.store, outcome.summary, options)
    n = experiment.expected_trials(config)
    where = "Dask" if options.executor.kind == "dask" else "the pool"
    print(
        f"wall time {wall:.1f} s ({1e3 * wall / max(n, 1):.0f} ms a trial on {where}). Files: {out}/summary.json, "
        f"{out}/trials.csv, {out}/series/" + "".join(f", {p.name}" for p in figures)
    )
    return 0 if experiment.complete(config, outcome.store) else 1


def _run_realtime(experiment: Experiment, args: argparse.Namespace, config: Any, text: str | None) -> int:
    from regrasp.core.config_errors import ConfigError
    from regrasp.experiments import realtime_campaign as rt

    if args.faults is not None:
        raise ConfigError(
            "--realtime runs the nominal campaign (no --faults): the faults act on the lockstep loop's sensors "
            "and its simulated timing, and on the wall clock the timing is the machine's own"
        )
    if experiment.realtime is None:
        raise ConfigError(f"{experiment.name} has no real-time path yet (--realtime runs: {rt.supported()})")
    host = rt.HostOptions(
        fifo=args.host_fifo,
        cpu=args.host_cpu,
        lock_memory=not args.host_no_mlock,
        stale_ms=args.host_stale_ms,
        plant_fifo=args.plant_fifo,
        plant_cpu=args.plant_cpu,
    )
    out = Path(args.out)
    beside = Path(args.beside) if args.beside else None
    if args.seeds is not None:
        # Each seed's campaign on the wall clock, beside the lockstep run's seed-N directory.
        execute = rt.RealtimeExecute(experiment, host, beside, progress=not args.quiet)
        options = CampaignOptions(workers=1, progress=not args.quiet)
        return _run_seeds(experiment, args, config, text, options, execute=execute)
    print(f"{experiment.announce(config, out)} (real time: controller host {' '.join(host.argv())})")
    start = time.perf_counter()
    summary = rt.execute_realtime(
        experiment, config, out, host=host, beside=beside, progress=not args.quiet, config_text=text
    ).summary
    _print_items(experiment.report(config, summary))
    _print_items(rt.report_lines(summary))
    print(f"wall time {time.perf_counter() - start:.1f} s. Files: {out}/summary.json, {out}/trials.csv")
    return 0


def _plant_serve(args: argparse.Namespace) -> int:
    import json

    from regrasp.experiments import realtime_campaign as rt
    from regrasp.experiments import registry

    experiment = registry.get(args.experiment)
    overrides = {"seed": args.seed} if args.seed is not None else {}
    config, _ = experiment.load_config(args.config, overrides)
    side = rt.serve_trial(
        experiment, config, args.trial, args.port, plant_fifo=args.plant_fifo, plant_cpu=args.plant_cpu
    )
    print(json.dumps(side, indent=2, default=str))
    return 0


def _realtime_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--realtime",
        action="store_true",
        help="each trial's controller in the controller host (Rust, wall clock) against the plant server over "
        "loopback UDP, with timing columns (docs/realtime.md)",
    )
    p.add_argument("--beside", metavar="RUN_DIR", default=None, help="--realtime: the lockstep run to compare with")
    p.add_argument("--host-cpu", type=int, default=None, help="--realtime: pin the host's loop to this CPU")
    p.add_argument("--host-fifo", type=int, default=80, help="--realtime: SCHED_FIFO priority (0: none)")
    p.add_argument("--host-no-mlock", action="store_true", help="--realtime: do not lock the host's memory")
    p.add_argument(
        "--host-stale-ms",
        type=int,
        default=20,
        help="--realtime: the host's stale-data limit, a safe stop when no sample came for longer (ms)",
    )
    p.add_argument("--plant-cpu", type=int, default=None, help="--realtime: pin the plant server to this CPU")
    p.add_argument(
        "--plant-fifo", type=int, default=70, help="--realtime: the plant server's SCHED_FIFO priority (0: none)"
    )


def _run_faults(experiment: Experiment, config: object, path: Path, out: Path, options: CampaignOptions) -> int:
    from regrasp.experiments import fault_campaign as campaign

    cases = campaign.load_fault_file(path)
    print(
        f"Fault campaign of {experiment.name} ({experiment.paper}): {cases.trials} trials x {len(cases.fault) + 1} "
        f"(no fault, then each fault), seed {getattr(config, 'seed', 0)}, results in {out}"
    )
    for line in campaign.describe(cases, config, experiment):
        print(line)
    start = time.perf_counter()
    _, summary = campaign.run_fault_campaign(experiment, config, cases, out, options)
    _print_table(campaign.fault_table(summary))
    ratio = summary["max_command_ratio"]
    print(
        f"crashes: {summary['crashes']}; largest command against its limit: "
        f"{'-' if ratio is None else f'{ratio:.3f}'}; wall time {time.perf_counter() - start:.1f} s. "
        f"Files: {out}/summary.json, {out}/trials.csv"
    )
    return 0 if summary["crashes"] == 0 else 1


def _run_seeds(
    experiment: Experiment,
    args: argparse.Namespace,
    config: Any,
    text: str | None,
    options: CampaignOptions,
    *,
    execute: Execute | None = None,
) -> int:
    from regrasp.core.calibration import development_block, evaluation_seeds
    from regrasp.core.config_errors import ConfigError
    from regrasp.experiments.multiseed import run_seeds, seed_dir
    from regrasp.experiments.stored_report import seeds_report, seeds_tables

    count = args.seeds or experiment.evaluation_seed_count
    try:
        seeds = development_block(count) if args.development_seeds else evaluation_seeds(count, experiment.calibration)
    except ValueError as e:
        raise ConfigError(str(e)) from e
    kind = "development" if args.development_seeds else "evaluation"
    out = Path(args.out)
    print(
        f"{experiment.paper}: the campaign on {kind} seeds {', '.join(map(str, seeds))} "
        f"({experiment.expected_trials(config)} trials each), results in {out}/seed-N/"
    )
    start = time.perf_counter()
    outcome = run_seeds(experiment, config, out, seeds, options, config_text=text, execute=execute)
    wall = time.perf_counter() - start
    for seed, one in outcome.outcomes.items():
        if execute is None:
            experiment.figures(config.model_copy(update={"seed": seed}), one.store, one.summary, options)
        else:  # the real-time path: its timing per seed (its figures are the lockstep run's)
            from regrasp.experiments.realtime_campaign import report_lines

            _print_items([f"seed {seed}:", *report_lines(one.summary)])
    _print_items([*seeds_tables(outcome.summary, experiment), *seeds_report(experiment, out, outcome.summary)])
    print(
        f"wall time {wall:.1f} s. Files: {out}/summary.json (combined), "
        + ", ".join(f"{seed_dir(out, s)}/" for s in seeds)
        + f"; tables again: regrasp report {out}"
    )
    return 0 if outcome.summary["complete"] else 1


def _report(args: argparse.Namespace) -> int:
    from regrasp.core.config_errors import ConfigError
    from regrasp.experiments.stored_report import run_report

    root = Path(args.run_dir)
    try:
        items = run_report(root)
    except FileNotFoundError as e:
        raise ConfigError(f"{root} is no finished run directory: {e.filename} is missing") from None
    except KeyError as e:
        raise ConfigError(f"{root}: {e.args[0]}") from None
    _print_items(items, markdown=args.markdown)
    return 0


def _video_size(text: str) -> tuple[int, int]:
    from regrasp.core.config_errors import ConfigError

    width, _, height = text.lower().partition("x")
    try:
        size = (int(width), int(height))
    except ValueError:
        size = (0, 0)
    if not (16 <= size[0] <= 4096 and 16 <= size[1] <= 4096) or size[0] % 2 or size[1] % 2:
        raise ConfigError(
            f"--video-size {text!r}: give WIDTHxHEIGHT, even numbers of pixels from 16 to 4096 (e.g. 320x240)"
        )
    return size


def _export(args: argparse.Namespace) -> int:
    from regrasp.core.config_errors import ConfigError
    from regrasp.export import ExportError, ExportOptions, export_lerobot, export_parquet, open_run

    size = _video_size(args.video_size)
    try:
        run = open_run(Path(args.run_dir))
        out = Path(args.out) if args.out else run.root / args.format
        if args.video:
            from regrasp.export.render import can_render, rendering_unavailable

            reason = can_render(run) or rendering_unavailable()
            if reason is not None:
                raise ConfigError(f"--video: MuJoCo cannot render {run.experiment.name} here ({reason})")

        def progress(done: int, total: int, trial: Any) -> None:
            if args.video and not args.quiet:
                print(f"  episode {done + 1}/{total}: trial {trial.index}", flush=True)

        export = export_lerobot if args.format == "lerobot" else export_parquet
        start = time.perf_counter()
        options = ExportOptions(args.trials, args.video, size, args.overwrite, progress)
        report = export(run, out, options)
    except ExportError as e:
        raise ConfigError(str(e)) from None
    for note in report.notes:
        print(f"note: {note}")
    videos = f", {report.videos} videos" if report.videos else ""
    print(
        f"{run.experiment.name}: {report.episodes} episodes, {report.frames} frames{videos} as {args.format} in "
        f"{report.out} ({time.perf_counter() - start:.1f} s)"
    )
    return 0


def _reproduce(args: argparse.Namespace) -> int:
    from regrasp import reproduce

    try:
        return reproduce.main(
            Path(args.out),
            main,
            results=Path(args.results) if args.results else None,
            workers=args.workers,
            only=args.only,
            quiet=args.quiet,
            development=args.development,
        )
    except ValueError as e:
        print(f"regrasp reproduce: {e}", file=sys.stderr)
        return 2


def _list(_: argparse.Namespace) -> int:
    from regrasp.experiments import registry

    rows = [[e.name, e.paper, e.description] for e in registry.experiments()]
    _print_table(Table("Registered experiments (regrasp run <name>)", ["name", "paper", "what it does"], rows))
    return 0


def _singularity(args: argparse.Namespace) -> int:
    from regrasp import singularity
    from regrasp.kinematics import PlanarFinger

    finger = PlanarFinger.paper(args.side)
    print(f"Singular theta2 of the in-hand regrasping paper's {args.side} finger (eq. 12, principal root):")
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


def _sweep_camera(args: argparse.Namespace) -> int:
    from regrasp.experiments import registry
    from regrasp.experiments.inhand import campaign, report

    inhand = registry.get("inhand")
    config, _ = inhand.load_config(args.config, {**_shared_overrides(args), **inhand.config_overrides(vars(args))})
    out = Path(args.out)
    fps, latency = args.fps, args.latency
    n = len(fps) * len(latency) * len(config.objects) * len(config.settings) * config.repetitions
    print(f"Camera sweep of the in-hand regrasp: {len(fps)} rates x {len(latency)} latencies, {n} trials, in {out}")
    with open_executor(_executor_choice(args), args.workers):
        store, summary = campaign.camera_sweep(
            config, out, fps=fps, latency=latency, workers=args.workers, progress=not args.quiet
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
    _print_table(Table("Success rate and mean completion time, by camera rate and latency", header, rows))
    path = report.plot_camera_sweep(out, summary["grid"])
    print(f"Files: {out}/summary.json, {out}/trials.csv, {path.name}")
    return 0


def _sweep_sensing(args: argparse.Namespace) -> int:
    from regrasp.experiments import sensing_sweep as sweep

    grid = sweep.SensingGrid(tuple(args.rates), tuple(args.latencies), tuple(args.noise_scales))
    experiments = sweep.camera_experiments(args.experiments)
    out = Path(args.out)
    names = ", ".join(e.name for e in experiments)
    print(
        f"Sensing sweep of {names}: {len(args.rates)} rates x {len(args.latencies)} latencies x "
        f"{len(args.noise_scales)} noise scales, {'full' if args.full else 'quick'} campaigns, in {out}"
    )
    start = time.perf_counter()
    with open_executor(_executor_choice(args), args.workers) as executor:
        print(f"trials run on: {executor.describe()}")
        results, summary = sweep.run_sensing_sweep(
            out,
            grid=grid,
            experiments=experiments,
            full=args.full,
            seed=args.seed,
            fields=sweep.parse_field_settings(args.set),
            progress=not args.quiet,
        )
    wall = time.perf_counter() - start
    for table in sweep.tables(results):
        _print_table(table)
    files = ", ".join([f"{r.name}/sensing.csv, {r.name}/sensing.png" for r in results])
    print(
        f"{summary['trials']} trials counted, wall time {wall:.1f} s. Files: {out}/summary.json, comparison.png, {files}"
    )
    return 0


def _sweep_robustness(args: argparse.Namespace) -> int:
    from regrasp.experiments import registry
    from regrasp.experiments import robustness as sweep

    experiments = [registry.get(name) for name in args.names]
    out = Path(args.out)
    start = time.perf_counter()
    with open_executor(_executor_choice(args), args.workers) as executor:
        print(f"trials run on: {executor.describe()}")
        for e in experiments:
            results, _ = sweep.run_robustness_sweep(
                e, out / e.name, full=args.full, seed=args.seed, factors=args.factors, progress=not args.quiet
            )
            _print_table(sweep.reach_table(e.name, results))
    done = sorted(p.parent for p in out.glob("*/summary.json"))
    path, table = sweep.comparison(done, out / "comparison.png")
    print(
        f"wall time {time.perf_counter() - start:.1f} s. Files: per experiment NAME/summary.json, robustness.csv, "
        f"robustness.md, robustness.png; {path} and {table} (every sweep in {out})"
    )
    return 0


def _executor_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--executor",
        choices=["pool", "dask"],
        default=None,
        help='where the trials run: a local process pool (default) or Dask (pip install "regrasp[cluster]")',
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="a running Dask scheduler (e.g. tcp://host:8786); without it, --executor dask starts a LocalCluster",
    )
    p.add_argument("--dashboard", action="store_true", help="serve the LocalCluster's Dask dashboard (off by default)")


def _shared_options(p: argparse.ArgumentParser, out: str, *, config: bool = True) -> None:
    p.add_argument("--out", default=out, help="run directory (default: %(default)s); rerun the command to resume")
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        help="one campaign seed (regrasp run: instead of the evaluation seeds of --seeds; sweeps: default the config's, 0)",
    )
    p.add_argument(
        "--workers", type=int, default=None, help="worker processes of the pool or LocalCluster (default: every core)"
    )
    if config:
        p.add_argument("--config", default=None, help="TOML file of config fields (default: the paper's values)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    _executor_options(p)


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command, with one ``regrasp run`` subcommand per registered
    experiment (so that one registered after import shows up too)."""
    from regrasp.experiments import registry

    parser = argparse.ArgumentParser(
        prog="regrasp", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("list", help="the registered experiments and the papers they reproduce")
    p.set_defaults(func=_list)

    run = sub.add_parser("run", help="run (or resume) an experiment's campaign").add_subparsers(
        dest="experiment", required=True, metavar="EXPERIMENT"
    )
    for experiment in registry.experiments():
        p = run.add_parser(
            experiment.name,
            help=f"{experiment.paper}: {experiment.description}",
            description=f"{experiment.paper}: {experiment.description}.",
        )
        _shared_options(p, f"runs/{experiment.name}")
        p.add_argument(
            "--faults",
            metavar="FILE",
            default=None,
            help="TOML list of named sensor and timing faults: run the fault campaign instead (docs/faults.md)",
        )
        p.add_argument(
            "--seeds",
            type=int,
            default=None,
            help=(
                f"run the campaign on this many seeds of the evaluation block, {EVALUATION_SEED_BASE}, "
                f"{EVALUATION_SEED_BASE + 1}, ... (default: {experiment.evaluation_seed_count})"
            ),
        )
        p.add_argument(
            "--development-seeds",
            action="store_true",
            help=(
                "with --seeds N: run the first N development seeds (100-104, the first block, whose results were "
                "seen while parameters were chosen) instead of the evaluation block; the runs say so"
            ),
        )
        p.add_argument(
            "--calibration-seed",
            action="store_true",
            help="allow --seed to be a seed a parameter was fitted on (the run's summary says it is a calibration run)",
        )
        _realtime_options(p)
        experiment.add_arguments(p)
        p.set_defaults(func=lambda args, e=experiment: _run(e, args))

    plant = sub.add_parser("plant", help="the plant server of the real-time path").add_subparsers(
        dest="plant", required=True
    )
    p = plant.add_parser("serve", help="serve one trial's plant at wall-clock pace to a controller host")
    p.add_argument("experiment", metavar="NAME", choices=[e.name for e in registry.experiments() if e.realtime])
    p.add_argument("--config", default=None, help="TOML file of config fields (default: the paper's values)")
    p.add_argument("--trial", type=int, default=0, help="the campaign's trial index (default: %(default)s)")
    p.add_argument("--port", type=int, default=0, help="UDP port on 127.0.0.1 (default: any free one, printed)")
    p.add_argument("--seed", type=int, default=None, help="the campaign's seed (default: the config's)")
    p.add_argument("--plant-fifo", type=int, default=70, help="SCHED_FIFO priority (0: none; default: %(default)s)")
    p.add_argument("--plant-cpu", type=int, default=None, help="pin the plant server to this CPU")
    p.set_defaults(func=_plant_serve)

    p = sub.add_parser("report", help="a stored run's tables, from its files (single- or multi-seed)")
    p.add_argument("run_dir", metavar="RUN_DIR", help="a run directory of regrasp run")
    p.add_argument("--markdown", action="store_true", help="print Markdown tables")
    p.set_defaults(func=_report)

    p = sub.add_parser(
        "export",
        help="a stored run as a dataset: LeRobot (v3.0 layout, Parquet and MP4) or plain Parquet",
        description=(
            "Writes a stored run as a dataset (docs/datasets.md): --format lerobot, LeRobot's LeRobotDataset v3.0 "
            "layout (one episode per trial that recorded series, one frame per control tick: observation.state, "
            "action, the controller's state, the ground truth as truth.*, next.reward and next.done); --format "
            "parquet, trials.parquet and each trial's series as Parquet. --video adds an MP4 per episode, "
            "rendered headless by MuJoCo."
        ),
    )
    p.add_argument("run_dir", metavar="RUN_DIR", help="a run directory of regrasp run (one seed's)")
    p.add_argument(
        "--format",
        choices=["lerobot", "parquet"],
        default="lerobot",
        help="the dataset's layout (default: %(default)s)",
    )
    p.add_argument("--out", default=None, help="where the dataset goes (default: RUN_DIR/lerobot or RUN_DIR/parquet)")
    p.add_argument("--video", action="store_true", help="render an MP4 per episode, a frame a control tick")
    p.add_argument("--video-size", default="320x240", metavar="WxH", help="frame size (default: %(default)s)")
    p.add_argument(
        "--trials",
        type=int,
        nargs="+",
        default=None,
        metavar="INDEX",
        help="only these trials (default: every one with series)",
    )
    p.add_argument("--overwrite", action="store_true", help="replace a dataset written to --out before")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=_export)

    p = sub.add_parser(
        "reproduce",
        help="run every campaign the results page quotes (on evaluation seeds) and, with --results, rewrite its block",
    )
    p.add_argument("--out", default="runs/reproduce", help="where the runs go (default: %(default)s); rerun to resume")
    p.add_argument(
        "--results",
        "--readme",
        dest="results",
        metavar="PATH",
        default=None,
        help="a page (docs/results.md) whose block between the reproduce markers is rewritten; --readme is an alias",
    )
    p.add_argument("--only", nargs="+", default=None, help="only these runs (by name: see regrasp.reproduce.RUNS)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: every core)")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.add_argument(
        "--development",
        action="store_true",
        help="the same runs on the development seeds 100-104 (regrasp run --development-seeds): the earlier figures",
    )
    p.set_defaults(func=_reproduce)

    sweep = sub.add_parser("sweep", help="parameter sweeps").add_subparsers(dest="sweep", required=True)
    p = sweep.add_parser("camera", help="in-hand success against camera rate and latency")
    _shared_options(p, "runs/inhand-camera-sweep")
    p.add_argument("--repetitions", type=int, default=None, help="repetitions per object and setting")
    p.add_argument("--fps", type=float, nargs="+", default=[1000, 700, 500, 250, 120, 60, 30])
    p.add_argument("--latency", type=float, nargs="+", default=[0.001, 0.005, 0.02], help="seconds")
    p.set_defaults(func=_sweep_camera)

    from regrasp.experiments import sensing_sweep

    p = sweep.add_parser(
        "sensing",
        help="every registered camera strategy against camera rate, latency and noise",
        description=(
            "Runs every registered experiment that sees through a camera over a grid of camera rate, latency "
            "and noise (a scale of each experiment's nominal noise), each point its quick campaign (--full: "
            "its full one), and writes a table and a plot per experiment and a comparison plot: success rate "
            "against latency and against rate, with 95 % Wilson intervals."
        ),
    )
    _shared_options(p, "runs/sensing-sweep", config=False)
    # The grid's axes, each a list of values.
    for flag, default, unit in (
        ("--rates", sensing_sweep.DEFAULT_RATES_HZ, "Hz"),
        ("--latencies", sensing_sweep.DEFAULT_LATENCIES_S, "seconds"),
        ("--noise-scales", sensing_sweep.DEFAULT_NOISE_SCALES, "multiples of each experiment's nominal camera noise"),
    ):
        p.add_argument(flag, type=float, nargs="+", default=list(default), help=f"{unit} (default: %(default)s)")
    p.add_argument(
        "--experiments", nargs="+", default=None, help="only these camera experiments (default: every one registered)"
    )
    p.add_argument(
        "--full", action="store_true", help="each point runs the experiment's full campaign, not its quick one"
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="EXPERIMENT.FIELD=VALUE",
        help="a config field of one experiment at every point, e.g. inhand.catch_rule=estimator (repeatable)",
    )
    p.set_defaults(func=_sweep_sensing)

    p = sweep.add_parser(
        "robustness",
        help="success as the plant moves away from what the controller assumes, factor by factor",
        description=(
            "Moves each of the experiment's robustness factors (its object's mass, size and friction, actuator "
            "strength, sensor latency and noise: fields only the plant reads, the controller's model and gains "
            "at their defaults) alone over its grid, then the declared combinations, each point the quick "
            "campaign (--full: the full one) on the same trial seeds; writes per experiment a table of how far "
            "each factor moves with success >= 90 %, a plot with 95 % Wilson intervals and summary.json, and "
            "a comparison plot of every sweep in --out."
        ),
    )
    p.add_argument("names", nargs="+", metavar="NAME", help="the experiments (regrasp list)")
    _shared_options(p, "runs/robustness", config=False)
    p.add_argument(
        "--full", action="store_true", help="each point runs the experiment's full campaign, not its quick one"
    )
    p.add_argument("--factors", nargs="+", default=None, help="only these factors (by name, as the tables print them)")
    p.set_defaults(func=_sweep_robustness)

    p = sub.add_parser("singularity", help="singular theta2 of the in-hand paper's finger and a map of det A (Fig. 13)")
    p.add_argument("--side", choices=["left", "right"], default="left")
    p.add_argument("--out", default="runs/singularity", help="output directory (default: %(default)s)")
    p.set_defaults(func=_singularity)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line ``argv`` (default: ``sys.argv[1:]``); returns the exit code:
    0 done, 1 a campaign left incomplete, 2 a bad config, a run directory holding
    another campaign or an executor that cannot run it (an unreachable scheduler, a
    worker of another version, Dask not installed), 3 the Dask scheduler lost
    mid-campaign (the stored trials are kept: rerun to resume)."""
    from regrasp.campaign import CampaignMismatch
    from regrasp.campaign.executors import SchedulerLost
    from regrasp.core.config_errors import ConfigError

    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except SchedulerLost as e:
        print(f"regrasp: {e}", file=sys.stderr)
        return 3
    except (ConfigError, CampaignMismatch, ExecutorError) as e:
        print(f"regrasp: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
