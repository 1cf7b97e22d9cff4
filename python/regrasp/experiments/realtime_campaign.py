"""``regrasp run NAME --realtime``: a plug-in's campaign with each trial's controller in
the controller host (``regrasp-host``, Rust, no Python) on the wall clock and its plant
in the plant server (:mod:`.realtime_plant`), over loopback UDP (:mod:`.realtime_wire`).

Per trial: the plant server binds a port, the host is started against it with the
trial's native controller config, the trial runs at wall-clock pace, the host writes its
report (loop timing, link counters, controller diagnostics) and exits; the plug-in's own
judge decides success from the plant's ground truth. The run directory is the usual one
with the timing columns (:data:`TIMING_COLUMNS`) beside the plug-in's metrics; resumable
like any campaign (trials run one at a time: each needs the machine's cores to itself).
``summary.json`` gains a ``realtime`` block (timing over the trials, and the lockstep
run's success beside this one's with Wilson intervals when ``--beside`` names it)."""

from __future__ import annotations

import contextlib
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from regrasp.campaign.store import RunStore
from regrasp.core.trial import TrialResult
from regrasp.experiments import registry
from regrasp.experiments.protocol import CampaignOptions, Experiment, Outcome, stored_trials
from regrasp.experiments.realtime_plant import realtime_process, serve
from regrasp.experiments.realtime_wire import PlantLink
from regrasp.statistics import wilson_interval

__all__ = [
    "TIMING_COLUMNS",
    "HostOptions",
    "RealtimeExecute",
    "RealtimeTrialFn",
    "execute_realtime",
    "finite",
    "host_binary",
    "run_realtime_trial",
    "start_host",
    "wait_for",
]

TIMING_COLUMNS = (
    "ticks",
    "deadline_misses",
    "missed_releases",
    "late_wakeups",
    "overruns",
    "safe_stops",
    "safe_stop_kind",
    "wake_p50_us",
    "wake_p99_us",
    "wake_max_us",
    "compute_p50_us",
    "compute_p99_us",
    "compute_max_us",
    "age_p50_us",
    "age_p99_us",
    "age_max_us",
    "samples_lost",
    "samples_late",
    "commands_lost",
    "commands_late",
    "messages_lost",
    "plant_steps_late",
    "plant_lag_p99_us",
    "plant_worst_lag_us",
    "plant_work_p50_us",
    "plant_work_max_us",
    "sched_fifo",
    "plant_fifo",
)


@dataclass(frozen=True)
class HostOptions:
    """How the host is started: SCHED_FIFO priority (0: not asked), the CPU it is pinned
    to (None: not pinned), memory locking, the stale-data limit (ms); and the plant
    server's own SCHED_FIFO priority (below the host's) and CPU."""

    fifo: int = 80
    cpu: int | None = None
    lock_memory: bool = True
    stale_ms: int = 20
    plant_fifo: int = 70
    plant_cpu: int | None = None

    def argv(self) -> list[str]:
        out = ["--fifo", str(self.fifo), "--stale-ms", str(self.stale_ms)]
        out += ["--cpu", str(self.cpu)] if self.cpu is not None else []
        return out + ([] if self.lock_memory else ["--no-mlock"])


@dataclass(frozen=True)
class RealtimeParams:
    """A trial of plug-in ``experiment`` (its own ``params``) on the wall clock."""

    experiment: str
    params: Any
    host: HostOptions


def host_binary() -> Path:
    """The host: ``$REGRASP_HOST``, else the workspace's release build, else its debug
    build (``cargo test --workspace`` makes one: enough for the tests, too slow to time)."""
    given = os.environ.get("REGRASP_HOST")
    target = Path(__file__).resolve().parents[3] / "target"
    candidates = [Path(given)] if given else [target / "release" / "regrasp-host", target / "debug" / "regrasp-host"]
    for path in candidates:
        if path.is_file():
            return path
    raise FileNotFoundError(
        f"no controller host at {candidates[0]}: build it with `cargo build --release -p regrasp-host` "
        "(or set REGRASP_HOST to its path)"
    )


def _us(distribution: Mapping[str, Any], q: str) -> float:
    return float(distribution[q]) * 1e-3


def timing_columns(host: Mapping[str, Any], commands: Mapping[str, int]) -> dict[str, float | int | str]:
    """The timing columns of one trial from the host's report and the plant's counts of
    the commands (``lost``, ``late``)."""
    control, link = host["control"], host["link"]
    fault = host.get("fault") or {}
    out: dict[str, float | int | str] = {
        "ticks": int(control["runs"]),
        "deadline_misses": int(control["missed_releases"]) + int(control["overruns"]),
        "missed_releases": int(control["missed_releases"]),
        "late_wakeups": int(control["late_wakeups"]),
        "overruns": int(control["overruns"]),
        "safe_stops": int(host["stop"] == "fault"),
        "safe_stop_kind": "stale" if host.get("stale") else str(fault.get("kind", "")),
        "samples_lost": int(link["lost"]),
        "samples_late": int(link["late"]),
        "commands_lost": int(commands["lost"]),
        "commands_late": int(commands["late"]),
        "messages_lost": int(link["lost"]) + int(commands["lost"]),
        "sched_fifo": str(host["realtime"]["SCHED_FIFO"]),
    }
    for name, key in (("wake", "latency_ns"), ("compute", "compute_ns")):
        for q in ("p50", "p99", "max"):
            out[f"{name}_{q}_us"] = _us(control[key], q)
    for q in ("p50", "p99", "max"):
        out[f"age_{q}_us"] = _us(host["measurement_age_ns"], q)
    return out


def finite(value: Any) -> Any:
    """``value`` with every infinite float as the largest finite one of its sign: JSON
    has no infinity, and a threshold of f64::MAX never trips for a finite signal, as
    +inf never does (the scoop's effort threshold)."""
    if isinstance(value, float) and math.isinf(value):
        return math.copysign(sys.float_info.max, value)
    if isinstance(value, Mapping):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [finite(v) for v in value]
    return value


def start_host(
    strategy: str, config: Path, port: int, report: Path, host: HostOptions, period_ns: int
) -> subprocess.Popen[bytes]:
    if period_ns % 1000:
        raise ValueError(f"the control period must be whole microseconds, got {period_ns} ns")
    argv = [str(host_binary()), "--strategy", strategy, "--config", str(config), "--period-us", str(period_ns // 1000)]
    argv += ["--plant", f"udp://127.0.0.1:{port}", "--report", str(report), *host.argv()]
    return subprocess.Popen(argv, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE)


def wait_for(host: subprocess.Popen[bytes], link: PlantLink, timeout_s: float = 30.0) -> None:
    """The host's hello; a host that exits first is an error with its message."""
    give_up = time.monotonic() + timeout_s
    while link.host is None:
        if host.poll() is not None:
            stderr = host.stderr.read().decode().strip() if host.stderr else ""
            raise RuntimeError(f"the controller host exited ({host.returncode}) before its hello: {stderr}")
        if time.monotonic() > give_up:
            raise TimeoutError(f"no hello from the controller host within {timeout_s} s")
        with contextlib.suppress(TimeoutError):
            link.wait_for_host(0.1)


def run_realtime_trial(rt: RealtimeParams, seed: int) -> TrialResult:
    """One trial on the wall clock (module docs)."""
    support = registry.get(rt.experiment).realtime
    if support is None:
        raise ValueError(f"{rt.experiment} has no real-time plant")
    trial = support.trial(rt.params, seed)
    link = PlantLink(0, late_ns=trial.period_ns, payload_len=support.payload_len)
    with tempfile.TemporaryDirectory(prefix="regrasp-rt-") as tmp:
        config, report = Path(tmp) / "controller.json", Path(tmp) / "host.json"
        config.write_text(json.dumps(finite(trial.native_config()), allow_nan=False))
        host = start_host(support.strategy, config, link.port, report, rt.host, trial.period_ns)
        try:
            wait_for(host, link)
            with realtime_process(rt.host.plant_fifo, rt.host.plant_cpu) as plant_status:
                pacing = serve(trial, link)
            _, stderr = host.communicate(timeout=30)
        finally:
            if host.poll() is None:
                host.kill()
            link.close()
        if host.returncode != 0 or not report.exists():
            raise RuntimeError(f"the controller host failed ({host.returncode}): {stderr.decode().strip()}")
        host_report = json.loads(report.read_text())
    result = trial.result(pacing.steps, host_report)
    commands = {"lost": link.counters.lost, "late": link.counters.late}
    plant_fifo = plant_status.get("plant_fifo", "not requested")
    metrics = {**result.metrics, **timing_columns(host_report, commands), **pacing.columns(), "plant_fifo": plant_fifo}
    return replace(result, metrics=metrics)


@dataclass(frozen=True)
class RealtimeTrialFn:
    """A campaign's trial function on the wall clock: ``(params, seed)`` of plug-in
    ``experiment`` run by :func:`run_realtime_trial` with ``host`` (so a staged campaign,
    whose stages build their own specs, runs its trials here unchanged; picklable)."""

    experiment: str
    host: HostOptions

    def __call__(self, params: Any, seed: int) -> TrialResult:
        return run_realtime_trial(RealtimeParams(self.experiment, params, self.host), seed)


def _timing_summary(trials: Sequence[Any]) -> dict[str, Any]:
    """Timing over the trials: deadline misses per 1e5 ticks, the worst p99s, the
    totals of lost messages and safe stops."""
    m = [t.row for t in trials]
    ticks = sum(int(x["ticks"]) for x in m)
    misses = sum(int(x["deadline_misses"]) for x in m)

    def worst(name: str) -> float:
        return float(max((float(x[name]) for x in m), default=float("nan")))

    def median(name: str) -> float:
        return float(np.median([float(x[name]) for x in m])) if m else float("nan")

    return {
        "trials": len(m),
        "ticks": ticks,
        "deadline_misses": misses,
        "deadline_misses_per_1e5_ticks": misses / ticks * 1e5 if ticks else float("nan"),
        "late_wakeups": sum(int(x["late_wakeups"]) for x in m),
        "overruns": sum(int(x["overruns"]) for x in m),
        "safe_stops": sum(int(x["safe_stops"]) for x in m),
        "messages_lost": sum(int(x["messages_lost"]) for x in m),
        **{f"{name}_median_of_trials": median(name) for name in ("wake_p99_us", "age_p99_us", "compute_p99_us")},
        **{f"{name}_worst": worst(name) for name in ("wake_p99_us", "wake_max_us", "age_p99_us", "age_max_us")},
        "plant_steps_late": sum(int(x["plant_steps_late"]) for x in m),
        "plant_worst_lag_us": worst("plant_worst_lag_us"),
    }


def _success(summary: Mapping[str, Any]) -> dict[str, Any]:
    return dict(summary.get("headline", {}).get("success", {}))


def beside_lockstep(realtime: Mapping[str, Any], lockstep: Mapping[str, Any]) -> dict[str, Any]:
    """Each headline success count of both runs with its 95 % Wilson interval."""
    out: dict[str, Any] = {}
    for name, entry in _success(realtime).items():
        rt = (int(entry["successes"]), int(entry["trials"]))
        other = _success(lockstep).get(name)
        ls = (int(other["successes"]), int(other["trials"])) if other else None
        out[name] = {
            "realtime": {"successes": rt[0], "trials": rt[1], "wilson95": wilson_interval(*rt)},
            "lockstep": None if ls is None else {"successes": ls[0], "trials": ls[1], "wilson95": wilson_interval(*ls)},
        }
    return out


def execute_realtime(
    experiment: Experiment,
    config: Any,
    out: Path,
    *,
    host: HostOptions,
    beside: Path | None = None,
    progress: bool = True,
    config_text: str | None = None,
) -> Outcome:
    """Runs (or resumes) the real-time campaign of ``config`` in ``out``; returns its
    store and ``summary.json``."""
    if experiment.realtime is None:
        raise ValueError(f"{experiment.name} has no real-time path yet (no real-time plant)")
    plant = {"plant_fifo": host.plant_fifo, "plant_cpu": host.plant_cpu}
    stored = {**experiment.store_config(config), "realtime": {"host": host.argv(), **plant}}
    store = RunStore(
        out,
        config=stored,
        key_columns=experiment.key_columns,
        metric_columns=(*experiment.metric_columns, *TIMING_COLUMNS),
        config_text=config_text,
        meta={"experiment": experiment.name, "mode": "realtime", "workers": 1},
    )
    # The plug-in's own campaign (its stages too), each trial on the wall clock, one at a time.
    options = CampaignOptions(workers=1, progress=progress, trial_fn=RealtimeTrialFn(experiment.name, host))
    experiment.run(config, store, options)
    summary = experiment.full_summary(config, store)
    block: dict[str, Any] = {"timing": _timing_summary(stored_trials(store)), "host": host.argv(), **plant}
    if beside is not None:
        lockstep = json.loads((beside / "summary.json").read_text())
        block["beside_lockstep"] = beside_lockstep(summary, lockstep)
        block["lockstep_run"] = str(beside)
    summary["realtime"] = block
    store.write_json("summary.json", summary)
    return Outcome(store, summary)


@dataclass(frozen=True)
class RealtimeExecute:
    """:func:`execute_realtime` as a :class:`~regrasp.experiments.multiseed.Execute` (for
    ``--seeds N --realtime``): each seed's campaign on the wall clock, beside the lockstep
    run's directory of the same seed (``seed-N`` under ``beside``) when given."""

    experiment: Experiment
    host: HostOptions
    beside: Path | None = None
    progress: bool = True

    def __call__(
        self, config: Any, out: Path, options: CampaignOptions | None = None, *, config_text: str | None = None
    ) -> Outcome:
        from regrasp.experiments.multiseed import seed_dir

        beside = None if self.beside is None else seed_dir(self.beside, int(config.seed))
        return execute_realtime(
            self.experiment,
            config,
            out,
            host=self.host,
            beside=beside,
            progress=self.progress,
            config_text=config_text,
        )


def _fmt(entry: Mapping[str, Any] | None) -> str:
    if entry is None:
        return "-"
    lo, hi = entry["wilson95"]
    return f"{entry['successes']}/{entry['trials']} [{lo:.2f}, {hi:.2f}]"


def report_lines(summary: Mapping[str, Any]) -> list[str]:
    """What the CLI prints after a real-time campaign."""
    block = summary["realtime"]
    t = block["timing"]
    lines = [
        f"real time: {t['ticks']} ticks, {t['deadline_misses']} deadline misses "
        f"({t['deadline_misses_per_1e5_ticks']:.1f} per 1e5 ticks), {t['late_wakeups']} late wake-ups, "
        f"{t['overruns']} overruns, {t['safe_stops']} safe stops, {t['messages_lost']} messages lost",
        f"  wake-up p99 (median of trials) {t['wake_p99_us_median_of_trials']:.1f} us, worst max "
        f"{t['wake_max_us_worst']:.1f} us; measurement age p99 {t['age_p99_us_median_of_trials']:.1f} us, "
        f"worst max {t['age_max_us_worst']:.1f} us",
        f"  plant: {t['plant_steps_late']} steps late, worst lag {t['plant_worst_lag_us']:.1f} us",
    ]
    for name, entry in block.get("beside_lockstep", {}).items():
        lines.append(f"  success {name}: realtime {_fmt(entry['realtime'])}, lockstep {_fmt(entry['lockstep'])}")
    return lines


def serve_trial(
    experiment: Experiment,
    config: Any,
    index: int,
    port: int,
    *,
    plant_fifo: int = 70,
    plant_cpu: int | None = None,
    wait_s: float = 60.0,
) -> dict[str, Any]:
    """``regrasp plant serve NAME``: serves trial ``index`` of the campaign of ``config``
    on ``port`` to a host started by hand (``regrasp-host --plant udp://127.0.0.1:PORT``)
    and returns the plant's side: pacing, command counts and the judge's verdict on the
    ground truth (without the host's report, the controller's own counters and phase
    times are unknown: -1 and NaN)."""
    support = experiment.realtime
    if support is None:
        raise ValueError(f"{experiment.name} has no real-time plant")
    # A staged campaign builds its trials stage by stage: serve one of its sample trials.
    listed = experiment.sample_specs(config, index + 1) if experiment.is_staged() else experiment.specs(config)
    specs = {s.index: s for s in listed}
    if index not in specs:
        raise ValueError(f"--trial must be one of the campaign's indices 0..{len(specs) - 1}, got {index}")
    spec = specs[index]
    trial = support.trial(spec.params, spec.seed)
    link = PlantLink(port, late_ns=trial.period_ns, payload_len=support.payload_len)
    print(f"plant {experiment.name} trial {index}: serving on udp://127.0.0.1:{link.port}", flush=True)
    try:
        link.wait_for_host(wait_s)
        with realtime_process(plant_fifo, plant_cpu) as status:
            pacing = serve(trial, link)
    finally:
        link.close()
    result = trial.result(pacing.steps, {})
    return {
        "success": result.success,
        "failure": result.failure,
        "metrics": dict(result.metrics),
        "plant_realtime": status,
        "trial": index,
        "key": dict(spec.key),
        "pacing": pacing.columns(),
        "commands": {"received": link.counters.received, "lost": link.counters.lost, "late": link.counters.late},
        "safe_stop_seen": pacing.safe_stop_seen,
        "native_config": trial.native_config(),
    }


def supported() -> str:
    """The plug-ins with a real-time path, by name."""
    return ", ".join(e.name for e in registry.experiments() if e.realtime is not None) or "none"
