"""The machine's own stalls, without the plant or the host: a bare loop sleeping 1 ms
(SCHED_FIFO when granted) for ``--seconds``, each wake-up more than ``--stall-ms`` late
printed with the CPU time the hypervisor stole meanwhile (``steal`` of ``/proc/stat``,
in clock ticks of ``SC_CLK_TCK``).

    python benches/wake_stalls.py --seconds 20

A stall that comes with steal on the loop's CPU is the virtual machine taking the vCPU
away: no process on it can keep a 1 kHz loop through it, however little it computes
(the real-time runs' ~100 ms stalls, docs/realtime-host.md)."""

from __future__ import annotations

import argparse
import os
import time


def _steal() -> dict[str, int]:
    """Stolen clock ticks per CPU line of ``/proc/stat`` (the 8th value)."""
    with open("/proc/stat") as f:
        lines = [line.split() for line in f if line.startswith("cpu")]
    return {fields[0]: int(fields[8]) for fields in lines}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=20.0, help="how long (default: %(default)s)")
    p.add_argument("--stall-ms", type=float, default=20.0, help="a wake-up this late is a stall (default: %(default)s)")
    p.add_argument("--fifo", type=int, default=70, help="SCHED_FIFO priority, 0: none (default: %(default)s)")
    args = p.parse_args()
    if args.fifo > 0:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(args.fifo))
        except OSError as e:
            print(f"SCHED_FIFO refused ({e.strerror}): the loop runs without it")
    start, end = _steal(), time.monotonic_ns() + int(args.seconds * 1e9)
    wakes, worst, stalls = 0, 0, 0
    while time.monotonic_ns() < end:
        before = _steal()
        due = time.monotonic_ns() + 1_000_000
        time.sleep(1e-3)
        late = time.monotonic_ns() - due
        wakes, worst = wakes + 1, max(worst, late)
        if late > args.stall_ms * 1e6:
            stalls += 1
            after = _steal()
            stolen = {cpu: after[cpu] - before[cpu] for cpu in after if cpu != "cpu"}
            print(f"stall {late / 1e6:.0f} ms, stolen ticks meanwhile {stolen}")
    total = {cpu: n - start[cpu] for cpu, n in _steal().items()}
    print(
        f"{wakes} wake-ups, worst {worst / 1e6:.1f} ms late, {stalls} stalls over {args.stall_ms:g} ms; "
        f"stolen over the run {total} ticks of 1/{os.sysconf('SC_CLK_TCK')} s"
    )


if __name__ == "__main__":
    main()
