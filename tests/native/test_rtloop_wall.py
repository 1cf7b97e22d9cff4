"""regrasp.rtloop in wall mode, kept short (tens of ms each): deadlines on CLOCK_MONOTONIC,
the GIL released while waiting, and real-time requests granted, refused with a reason
(a warning, or an error when strict), never silently."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import warnings

import pytest

from regrasp import RegraspError
from regrasp.rtloop import Loop, reference_loop

MS = 1_000_000


def test_a_short_wall_run_keeps_the_schedule_and_measures() -> None:
    loop = Loop("wall")
    times: list[int] = []
    loop.add_task("control", rate_hz=1000, budget_ns=900_000, callback=lambda t, p: times.append(t))
    steps: list[tuple[int, int]] = []
    result = loop.run(50 * MS, lambda a, b: steps.append((a, b)))
    assert result["stop"] == "duration" and result["end_ns"] == 50 * MS
    st = loop.stats()
    task = st["tasks"]["control"]
    # Each release either ran, on the ms grid, or was dropped as missed on a busy machine.
    assert task["runs"] + task["missed_releases"] == 50
    assert all(t % MS == 0 for t in times) and times == sorted(times)
    assert st["wakeup_ns"]["count"] == st["instants"] == len(steps)
    assert task["compute_ns"]["count"] == task["runs"] and task["compute_ns"]["max"] > 0
    # A run is for the latest release at or before its start: it starts within a period.
    assert task["latency_ns"]["max"] < MS
    assert st["realtime"] == {
        "SCHED_FIFO": "not requested",
        "CPU affinity": "not requested",
        "mlockall": "not requested",
    }
    # A second run resumes on the same grid.
    loop.run(5 * MS)
    assert loop.stats()["tasks"]["control"]["runs"] + loop.stats()["tasks"]["control"]["missed_releases"] == 55


def test_other_python_threads_run_while_the_loop_waits() -> None:
    progress = [0]
    stop = threading.Event()

    def spin() -> None:
        while not stop.is_set():
            progress[0] += 1

    th = threading.Thread(target=spin)
    th.start()
    try:
        loop = Loop("wall")
        loop.add_task("control", rate_hz=1000, callback=lambda t, p: None)
        before = progress[0]
        loop.run(30 * MS)
        during = progress[0] - before
    finally:
        stop.set()
        th.join()
    assert during > 1000


def test_an_impossible_priority_is_refused_with_a_warning_or_an_error_when_strict() -> None:
    loop = Loop("wall", fifo_priority=1000)
    loop.add_task("control", rate_hz=1000, callback=lambda t, p: None)
    with pytest.warns(RuntimeWarning, match="SCHED_FIFO refused: Invalid argument"):
        loop.run(2 * MS)
    realtime = loop.stats()["realtime"]
    assert realtime is not None and realtime["SCHED_FIFO"].startswith("refused")
    assert loop.stats()["tasks"]["control"]["runs"] > 0  # the run went on

    strict = Loop("wall", fifo_priority=1000, strict_realtime=True)
    strict.add_task("control", rate_hz=1000, callback=lambda t, p: None)
    with pytest.raises(RegraspError, match="SCHED_FIFO was refused: Invalid argument"):
        strict.run(2 * MS)


UNPRIVILEGED = """
import os, resource, warnings
from regrasp.rtloop import Loop
resource.setrlimit(resource.RLIMIT_RTPRIO, (0, 0))
os.setgroups([]); os.setgid(65534); os.setuid(65534)
loop = Loop("wall", fifo_priority=10)
loop.add_task("control", rate_hz=1000, callback=lambda t, p: None)
with warnings.catch_warnings(record=True) as w:
    warnings.simplefilter("always")
    loop.run(2_000_000)
print(loop.stats()["realtime"]["SCHED_FIFO"])
print(*[str(x.message) for x in w], sep="\\n")
"""


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="needs root to drop privileges")
def test_an_unprivileged_process_is_told_why_sched_fifo_is_refused() -> None:
    out = subprocess.run([sys.executable, "-c", UNPRIVILEGED], capture_output=True, text=True, timeout=60)
    if out.returncode != 0 and "PermissionError" in out.stderr:
        pytest.skip(f"cannot run the interpreter as nobody here: {out.stderr[-200:]}")
    assert out.returncode == 0, out.stderr
    status, warning = out.stdout.splitlines()[:2]
    assert status.startswith("refused: Operation not permitted"), status
    assert "needs root, CAP_SYS_NICE" in status
    assert warning.startswith("rtloop wall mode: SCHED_FIFO refused: Operation not permitted")


def test_granted_settings_are_restored_after_the_run() -> None:
    affinity = os.sched_getaffinity(0)
    loop = Loop("wall", fifo_priority=1, cpu=0)
    loop.add_task("control", rate_hz=1000, callback=lambda t, p: None)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        loop.run(3 * MS)
    realtime = loop.stats()["realtime"]
    assert realtime is not None
    if realtime["SCHED_FIFO"] != "granted":
        pytest.skip(f"SCHED_FIFO not permitted here: {realtime['SCHED_FIFO']}")
    assert realtime["CPU affinity"] == "granted"
    assert os.sched_getscheduler(0) == os.SCHED_OTHER
    assert os.sched_getaffinity(0) == affinity


def test_the_reference_loop_wakes_once_per_period_at_most() -> None:
    latencies, realtime = reference_loop(MS, 20)
    assert 0 < latencies.shape[0] <= 20 and latencies.dtype.name == "uint64"
    assert realtime["SCHED_FIFO"] == "not requested"
