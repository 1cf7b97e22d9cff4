"""A load generator for the real-time runs (``regrasp run NAME --realtime`` under load):
``--workers`` processes pinned to ``--cpu``, each alternating a dense matrix product (the
arithmetic units) and a copy of a buffer larger than the caches (the memory bus), for
``--seconds`` or until interrupted.

    python benches/realtime_load.py --cpu 0 --workers 2 --seconds 120 &
    regrasp run inhand --realtime --host-cpu 1 ...

With the host pinned to the other CPU, the figures say what a busy computer (a
perception stack, a logger, a browser) does to the loop beside it."""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import time

import numpy as np


def _burn(cpu: int, seconds: float) -> None:
    os.sched_setaffinity(0, {cpu})
    rng = np.random.default_rng(cpu)
    a = rng.random((256, 256))
    big = np.empty(8 * 1024 * 1024)  # 64 MiB
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        a = a @ a
        a /= np.abs(a).max()
        big[:] = 1.0
        _ = big.sum()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cpu", type=int, default=0, help="the CPU to load (default: %(default)s)")
    p.add_argument("--workers", type=int, default=2, help="busy processes on it (default: %(default)s)")
    p.add_argument("--seconds", type=float, default=120.0, help="how long (default: %(default)s)")
    args = p.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    procs = [mp.Process(target=_burn, args=(args.cpu, args.seconds)) for _ in range(args.workers)]
    for proc in procs:
        proc.start()
    for proc in procs:
        proc.join()


if __name__ == "__main__":
    main()
