"""Wake-up latency of the rtloop wall clock at 1 kHz against a minimal reference loop,
interleaved in one process and session so that a noisy machine disturbs both alike.

    python benches/rtloop_jitter.py [--seconds 10] [--fifo PRIORITY] [--cpu N] [--spin-ns NS]

Each side runs `--seconds` in total (default 10 s, 10 000 periods), in 100 ms chunks taken
in turns (the order rotates), so that bursts of load on a shared machine fall on all sides
alike. A second copy of the reference runs as a third side: its p99 over the first's
(`aa_p99_ratio`, an A/A comparison) shows how far two identical loops differ on this
machine in this session, the noise floor against which `p99_ratio` is to be read. The scheduler side is `regrasp.rtloop.Loop`
in wall mode with one 1 kHz Python task (a no-op callable); the reference is a plain
`clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)` loop in Rust with one clock read per
wake-up (`regrasp.rtloop.reference_loop`). Both drop deadlines that passed while they
were late rather than waking for each. Both sides get the same real-time settings.

Latency is the clock reading after the wait minus the deadline. For the loop this is its
own wake-up (`stats()["wakeup_ns"]`, before the plant and tasks); `task_p99_us` is the
latency of the task's start (after the GIL is taken back and the loop's bookkeeping).

The last line printed is one JSON object: p50_us, p99_us, p999_us, max_us (loop),
ref_p50_us, ref_p99_us, ref_p999_us, ref_max_us (reference), p99_ratio (loop over
reference), aa_p99_ratio (second reference copy over the first), task_p99_us, missed_releases, sim_overhead_ns (criterion's median per tick of
`cargo bench -p regrasp-rtloop --bench rtloop_tick`, one_task; null when it has not run)
and sim_overhead_py_ns (a sim-mode tick with a no-op Python task, minus calling it directly).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import time
import warnings

import numpy as np

from regrasp.rtloop import Loop, reference_loop

PERIOD_NS = 1_000_000
TICKS_PER_CRITERION_ITERATION = 1000


def criterion_tick_ns() -> float | None:
    path = (
        pathlib.Path(__file__).resolve().parents[1]
        / "target"
        / "criterion"
        / "rtloop_tick"
        / "one_task"
        / "new"
        / "estimates.json"
    )
    if not path.is_file():
        return None
    return float(json.loads(path.read_text())["median"]["point_estimate"]) / TICKS_PER_CRITERION_ITERATION


def sim_overhead_py_ns(ticks: int = 200_000) -> float:
    """Median over 7 repeats of (sim-mode loop with a no-op Python task per tick) minus
    (the same number of direct calls of that task)."""

    def noop(t: int, p: int) -> None:
        return None

    looped, direct = [], []
    for _ in range(7):
        loop = Loop("sim", measure_host_compute=False)
        loop.add_task("noop", period_ns=1, callback=noop)
        t0 = time.perf_counter_ns()
        loop.run(ticks)
        looped.append((time.perf_counter_ns() - t0) / ticks)
        t0 = time.perf_counter_ns()
        for i in range(ticks):
            noop(i, 1)
        direct.append((time.perf_counter_ns() - t0) / ticks)
    return float(np.median(looped) - np.median(direct))


def quantiles_us(latencies_ns: np.ndarray) -> dict[str, float]:
    q = np.percentile(latencies_ns, [50, 99, 99.9], method="inverted_cdf")
    return {"p50": q[0] / 1e3, "p99": q[1] / 1e3, "p999": q[2] / 1e3, "max": latencies_ns.max() / 1e3}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=int, default=10, help="per side (default 10)")
    parser.add_argument("--fifo", type=int, default=None, help="SCHED_FIFO priority for both sides")
    parser.add_argument("--cpu", type=int, default=None, help="pin both sides to this CPU")
    parser.add_argument("--lock-memory", action="store_true", help="mlockall for both sides")
    parser.add_argument("--spin-ns", type=int, default=0, help="loop side: busy-wait the last NS")
    args = parser.parse_args()
    realtime = {"fifo_priority": args.fifo, "cpu": args.cpu, "lock_memory": args.lock_memory}

    loop = Loop("wall", spin_ns=args.spin_ns, **realtime)
    loop.add_task("control", period_ns=PERIOD_NS, callback=lambda t, p: None)
    chunk = 100  # periods per chunk: 100 ms
    reference: list[np.ndarray] = []
    reference_b: list[np.ndarray] = []
    ref_status: dict[str, str] = {}
    orders = (
        ("loop", "reference", "reference_b"),
        ("reference", "reference_b", "loop"),
        ("reference_b", "loop", "reference"),
    )
    with warnings.catch_warnings(record=True) as refused:
        warnings.simplefilter("always")
        for i in range(args.seconds * 1000 // chunk):
            for side in orders[i % 3]:
                if side == "loop":
                    loop.run(chunk * PERIOD_NS)
                else:
                    latencies, ref_status = reference_loop(PERIOD_NS, chunk, **realtime)
                    (reference if side == "reference" else reference_b).append(latencies)
    stats = loop.stats()
    wake = stats["wakeup_ns"]
    task = stats["tasks"]["control"]
    ref = quantiles_us(np.concatenate(reference))
    ref_b = quantiles_us(np.concatenate(reference_b))
    result = {
        "seconds_per_side": args.seconds,
        "p50_us": wake["p50"] / 1e3,
        "p99_us": wake["p99"] / 1e3,
        "p999_us": wake["p999"] / 1e3,
        "max_us": wake["max"] / 1e3,
        "ref_p50_us": ref["p50"],
        "ref_p99_us": ref["p99"],
        "ref_p999_us": ref["p999"],
        "ref_max_us": ref["max"],
        "p99_ratio": round(wake["p99"] / 1e3 / ref["p99"], 3),
        "ref_b_p99_us": ref_b["p99"],
        "aa_p99_ratio": round(ref_b["p99"] / ref["p99"], 3),
        "task_p99_us": task["latency_ns"]["p99"] / 1e3,
        "wakeups": wake["count"],
        "ref_wakeups": int(sum(len(r) for r in reference)),
        "missed_releases": task["missed_releases"],
        "realtime": stats["realtime"],
        "ref_realtime": ref_status,
        "sim_overhead_ns": criterion_tick_ns(),
        "sim_overhead_py_ns": round(sim_overhead_py_ns(), 1),
    }
    for w in refused:
        print(f"warning: {w.message}")
    print(f"1 kHz wall-clock wake-up latency over {args.seconds} s per side (us)")
    print(f"{'':12}{'p50':>9}{'p99':>9}{'p99.9':>9}{'max':>10}")
    print(
        f"{'rtloop':12}{result['p50_us']:9.1f}{result['p99_us']:9.1f}{result['p999_us']:9.1f}{result['max_us']:10.1f}"
    )
    print(f"{'reference':12}{ref['p50']:9.1f}{ref['p99']:9.1f}{ref['p999']:9.1f}{ref['max']:10.1f}")
    print(f"{'reference B':12}{ref_b['p50']:9.1f}{ref_b['p99']:9.1f}{ref_b['p999']:9.1f}{ref_b['max']:10.1f}")
    print(
        f"p99 ratio rtloop/reference {result['p99_ratio']:.3f} (A/A noise floor: reference B/reference "
        f"{result['aa_p99_ratio']:.3f}); task start p99 {result['task_p99_us']:.1f} us; "
        f"{result['missed_releases']} releases missed"
    )
    if result["sim_overhead_ns"] is not None:
        print(f"sim-mode scheduler overhead per tick (criterion) {result['sim_overhead_ns']:.1f} ns")
    else:
        print("sim-mode overhead: run `cargo bench -p regrasp-rtloop --bench rtloop_tick` first")
    print(f"sim-mode tick with a Python task, above the call itself: {result['sim_overhead_py_ns']:.1f} ns")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
