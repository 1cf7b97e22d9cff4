"""The controller host as a process, against a plant end driven by the test: it maps no
Python library, and a plant that stops publishing makes its watchdog's safe stop within
the limit, sent to the plant and counted in its report."""

from __future__ import annotations

import json
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from regrasp._native import InHandController
from regrasp.experiments.realtime_campaign import host_binary
from regrasp.experiments.realtime_wire import END, PAYLOAD_LEN, PlantLink
from regrasp.kinematics import PlanarFinger

try:
    HOST = host_binary()
except FileNotFoundError as e:  # pragma: no cover - the binary is built by cargo, not pip
    pytest.skip(str(e), allow_module_level=True)


def _grasp() -> np.ndarray:
    """The hand's joints with its tips on a 50.2 mm cube (as the host's Rust tests)."""
    left, right = PlanarFinger.paper("left"), PlanarFinger.paper("right")
    return np.concatenate([left.tip_center_ik((0.086, 0.0336)), right.tip_center_ik((0.086, -0.0336))])


def _start(tmp_path: Path, link: PlantLink, stale_ms: int = 20) -> tuple[subprocess.Popen[bytes], Path]:
    config = tmp_path / "controller.json"
    config.write_text(json.dumps(dict(InHandController.defaults(0.0502))))
    report = tmp_path / "host.json"
    argv = [str(HOST), "--strategy", "inhand", "--config", str(config), "--plant", f"udp://127.0.0.1:{link.port}"]
    argv += ["--report", str(report), "--fifo", "0", "--no-mlock", "--stale-ms", str(stale_ms)]
    return subprocess.Popen(argv, stderr=subprocess.PIPE), report


def _payload() -> np.ndarray:
    p = np.zeros(PAYLOAD_LEN)
    p[:4] = _grasp()
    return p


def test_the_host_maps_no_python_library(tmp_path: Path) -> None:
    link = PlantLink()
    host, report = _start(tmp_path, link, stale_ms=5000)
    try:
        link.wait_for_host(30.0)
        origin = time.monotonic_ns()
        link.publish(0, origin, _payload())
        time.sleep(0.05)  # the loop runs now
        maps = Path(f"/proc/{host.pid}/maps").read_text()
        link.publish(1_000_000, origin + 1_000_000, _payload(), END)
        assert host.wait(timeout=30) == 0, host.stderr.read() if host.stderr else ""
    finally:
        host.kill()
        link.close()
    libraries = {line.split()[-1] for line in maps.splitlines() if len(line.split()) >= 6}
    assert any("libc" in lib for lib in libraries), "the maps were read"
    assert not [lib for lib in libraries if "python" in lib.lower()], libraries
    assert json.loads(report.read_text())["stop"] == "finished"


def test_a_plant_that_stops_publishing_is_a_safe_stop_within_the_limit(tmp_path: Path) -> None:
    link = PlantLink()
    # A limit longer than this machine's stalls of the test's own loop (up to 0.1 s seen
    # under load), so that only the silence after the last sample trips it.
    host, report = _start(tmp_path, link, stale_ms=300)
    try:
        link.wait_for_host(30.0)
        origin = time.monotonic_ns()
        for k in range(100):
            due = origin + k * 1_000_000
            time.sleep(max(0.0, (due - time.monotonic_ns()) * 1e-9))
            link.publish(k * 1_000_000, due, _payload())
            link.newest_command()
        assert not link.safe_stop_seen, "a safe stop while the plant still published"
        last = time.monotonic_ns()
        while not link.safe_stop_seen and time.monotonic_ns() - last < 1_000_000_000:
            link.newest_command()
            time.sleep(0.0002)
        seen = time.monotonic_ns() - last
        assert host.wait(timeout=30) == 0
    finally:
        host.kill()
        link.close()
    r = json.loads(report.read_text())
    assert r["stop"] == "fault" and "stale data" in r["stale"], r
    assert r["safe_stop_sent"] and link.safe_stop_seen
    # The limit after the last sample, plus a period to the tick that sees it and up to
    # 30 ms for the host (no SCHED_FIFO here) and the test's own polling on a loaded
    # machine (the Rust test of the same fault bounds it to 5 ms).
    assert 300_000_000 <= seen < 330_000_000, seen
    assert r["control"]["runs"] >= 80
