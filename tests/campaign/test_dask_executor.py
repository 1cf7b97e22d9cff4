"""Campaigns on Dask: the in-hand quick campaign (12 trials) on a LocalCluster of 2 worker
processes gives the local pool's files byte for byte; a worker killed mid-campaign, a
client killed mid-campaign and resumed, and a scheduler lost mid-campaign lose no trial
and write none twice; bad executors are refused before any trial runs."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

distributed = pytest.importorskip("distributed")

from regrasp.campaign import executors  # noqa: E402 - after the skip
from regrasp.campaign.executors import (  # noqa: E402
    MAX_BATCH,
    DaskExecutor,
    ExecutorChoice,
    ExecutorError,
    VersionMismatch,
    batch_size,
)
from regrasp.cli import main  # noqa: E402
from regrasp.experiments import registry  # noqa: E402
from regrasp.experiments.protocol import CampaignOptions  # noqa: E402

QUICK = ["--repetitions", "1", "--quiet", "--seed", "0", "--calibration-seed"]  # a regression run of seed 0
TRIALS = 12
REPO = Path(__file__).resolve().parents[2]


def rows(out: Path) -> list[dict[str, str]]:
    if not (out / "trials.csv").exists():
        return []
    with (out / "trials.csv").open(newline="") as f:
        return list(csv.DictReader(f))


def row_count(out: Path) -> int:
    try:
        return max(0, (out / "trials.csv").read_bytes().count(b"\n") - 1)
    except FileNotFoundError:
        return 0


def assert_same_run(a: Path, b: Path) -> None:
    """trials.csv and summary.json byte for byte, and every series array bit for bit
    (the .npz containers hold file times, so their bytes differ)."""
    assert (a / "trials.csv").read_bytes() == (b / "trials.csv").read_bytes()
    assert (a / "summary.json").read_bytes() == (b / "summary.json").read_bytes()
    names = sorted(p.name for p in (a / "series").glob("*.npz"))
    assert names == sorted(p.name for p in (b / "series").glob("*.npz")) and len(names) == TRIALS
    for name in names:
        with np.load(a / "series" / name) as x, np.load(b / "series" / name) as y:
            assert x.files == y.files
            for k in x.files:
                assert np.array_equal(x[k], y[k], equal_nan=True), (name, k)


def when_rows(out: Path, at_least: int, action: Callable[[], None], timeout: float = 120.0) -> dict[str, int]:
    """Runs ``action`` in a thread once ``out/trials.csv`` holds ``at_least`` rows; the
    returned dict gets the row count seen then (``"rows"``)."""
    seen: dict[str, int] = {}

    def watch() -> None:
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            n = row_count(out)
            if n >= at_least:
                seen["rows"] = n
                action()
                return
            time.sleep(0.005)

    threading.Thread(target=watch, daemon=True).start()
    return seen


def local_cluster() -> distributed.LocalCluster:
    """2 worker processes of one thread each, no dashboard, on free ports."""
    return distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        scheduler_kwargs={"dashboard_address": ":0"},
        silence_logs=50,
    )


@pytest.fixture(scope="module")
def pool_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("pool") / "run"
    assert main(["run", "inhand", "--out", str(out), "--workers", "2", *QUICK]) == 0
    return out


@pytest.fixture(scope="module")
def cluster() -> Iterator[str]:
    """A LocalCluster of 2 worker processes (one thread each); yields its address."""
    with local_cluster() as c:
        yield str(c.scheduler_address)


def test_batches_shrink_to_one_trial_and_stay_bounded() -> None:
    assert batch_size(120, 2) == 15 and batch_size(8, 2) == 1 and batch_size(0, 2) == 0
    assert batch_size(10_000, 2) == MAX_BATCH
    sizes = []
    left = 120
    while left:
        sizes.append(batch_size(left, 2))
        left -= sizes[-1]
    assert sum(sizes) == 120 and sizes == sorted(sizes, reverse=True) and sizes[-1] == 1


def test_dask_gives_the_pools_files_byte_for_byte(pool_run: Path, cluster: str, tmp_path: Path) -> None:
    out = tmp_path / "dask"
    assert main(["run", "inhand", "--out", str(out), "--executor", "dask", "--scheduler", cluster, *QUICK]) == 0
    assert_same_run(pool_run, out)
    assert json.loads((out / "meta.json").read_text())["executor"] == "dask"


def test_a_local_cluster_started_by_the_command_gives_the_same_files(pool_run: Path, tmp_path: Path) -> None:
    out = tmp_path / "local"
    assert main(["run", "inhand", "--out", str(out), "--executor", "dask", "--workers", "2", *QUICK]) == 0
    assert_same_run(pool_run, out)


def test_a_worker_killed_mid_campaign_loses_nothing(pool_run: Path, tmp_path: Path) -> None:
    """SIGKILL one of the 2 worker processes once the first trial is stored: Dask reruns
    its batch elsewhere, the campaign completes, every trial is stored exactly once."""
    with (
        local_cluster() as c,
        distributed.Client(c, set_as_default=False) as client,
    ):
        pids = client.run(os.getpid)
        victim = sorted(pids.values())[0]
        out = tmp_path / "killed"
        seen = when_rows(out, 1, lambda: os.kill(victim, signal.SIGKILL))
        assert (
            main(["run", "inhand", "--out", str(out), "--executor", "dask", "--scheduler", c.scheduler_address, *QUICK])
            == 0
        )
        assert 1 <= seen["rows"] < TRIALS, "the worker was not killed mid-campaign"
        assert victim not in client.run(os.getpid).values()
    table = rows(out)
    assert [int(r["index"]) for r in table] == list(range(TRIALS))
    assert_same_run(pool_run, out)


def test_a_client_killed_mid_campaign_resumes_to_the_same_files(pool_run: Path, cluster: str, tmp_path: Path) -> None:
    """The command (the client, the store's one writer) is SIGKILLed after 3 rows;
    rerunning it resumes on the same cluster, runs only the missing trials, and the files
    equal the pool's."""
    out = tmp_path / "cut"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO / "python"), os.environ.get("PYTHONPATH", "")])}
    command = [sys.executable, "-m", "regrasp.cli", "run", "inhand", "--out", str(out), "--executor", "dask"]
    proc = subprocess.Popen([*command, "--scheduler", cluster, *QUICK], env=env, stdout=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while row_count(out) < 3 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.005)
        proc.kill()
    finally:
        proc.wait()
    cut = row_count(out)
    assert 3 <= cut < TRIALS, f"the client was not killed mid-campaign ({cut} rows)"
    before = {int(r["index"]) for r in rows(out)}
    inhand = registry.get("inhand")
    config, _ = inhand.load_config(None, {"repetitions": 1})
    options = CampaignOptions(progress=False, executor=ExecutorChoice("dask", cluster))
    inhand.execute(config, out, options)
    table = rows(out)
    assert [int(r["index"]) for r in table] == list(range(TRIALS)) and before < set(range(TRIALS))
    assert_same_run(pool_run, out)


def _set_version(version: str) -> str:
    import regrasp

    old = str(regrasp.__version__)
    regrasp.__version__ = version  # type: ignore[misc]
    return old


def test_a_worker_of_another_version_is_refused_before_any_trial(cluster: str, tmp_path: Path) -> None:
    with distributed.Client(cluster, set_as_default=False) as client:
        old = client.run(_set_version, "0.0.0+other")
        try:
            with pytest.raises(VersionMismatch, match=r"regrasp 0\.0\.0\+other \(this process: "):
                DaskExecutor(client)
            out = tmp_path / "refused"
            code = main(["run", "inhand", "--out", str(out), "--executor", "dask", "--scheduler", cluster, *QUICK])
            assert code == 2 and row_count(out) == 0
        finally:
            client.run(_set_version, next(iter(old.values())))


def test_an_unreachable_scheduler_is_a_clear_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(executors, "CONNECT_TIMEOUT_S", 2.0)  # the test's patience, not a user's
    out = tmp_path / "nowhere"
    code = main(["run", "inhand", "--out", str(out), "--executor", "dask", "--scheduler", "tcp://127.0.0.1:9", *QUICK])
    err = capsys.readouterr().err
    assert code == 2 and "cannot reach the Dask scheduler at 'tcp://127.0.0.1:9'" in err, err
    assert row_count(out) == 0


def test_an_unknown_executor_and_a_scheduler_for_the_pool_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as e:
        main(["run", "inhand", "--out", str(tmp_path / "x"), "--executor", "ray", *QUICK])
    assert e.value.code == 2 and "invalid choice: 'ray'" in capsys.readouterr().err
    with pytest.raises(ExecutorError, match="executor must be 'pool' or 'dask', got 'ray'"):
        ExecutorChoice("ray")  # type: ignore[arg-type]
    code = main(["run", "inhand", "--out", str(tmp_path / "y"), "--executor", "pool", "--scheduler", "tcp://h:8786"])
    assert code == 2 and "needs the Dask executor" in capsys.readouterr().err
    assert row_count(tmp_path / "y") == 0


def test_without_dask_the_command_says_how_to_install_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    code = main(["run", "inhand", "--out", str(tmp_path / "x"), "--executor", "dask", *QUICK])
    err = capsys.readouterr().err
    assert code == 2 and 'pip install "regrasp[cluster]"' in err, err


def _start(args: list[str], log: Path) -> subprocess.Popen[bytes]:
    """``dask <args>`` (the command the package's cluster extra installs beside Python)."""
    dask = Path(sys.executable).with_name("dask")
    return subprocess.Popen([str(dask), *args], stdout=log.open("ab"), stderr=subprocess.STDOUT, start_new_session=True)


def _stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)  # the group this test started (the workers' nanny and its children)
    proc.wait()


def _scheduler_and_workers(tmp: Path) -> tuple[subprocess.Popen[bytes], subprocess.Popen[bytes], str]:
    file = tmp / f"scheduler-{time.monotonic_ns()}.json"
    log = tmp / "dask.log"
    scheduler = _start(
        [
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--no-dashboard",
            "--scheduler-file",
            str(file),
        ],
        log,
    )
    deadline = time.monotonic() + 60
    while not file.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.2)  # the file is written whole, but give it a moment
    address = json.loads(file.read_text())["address"]
    workers = _start(
        [
            "worker",
            "--scheduler-file",
            str(file),
            "--nworkers",
            "2",
            "--nthreads",
            "1",
            "--no-dashboard",
        ],
        log,
    )
    with distributed.Client(address, set_as_default=False, timeout=30) as client:
        client.wait_for_workers(2, timeout=60)
    return scheduler, workers, address


@pytest.mark.slow
def test_a_lost_scheduler_stops_the_command_clearly_and_a_rerun_resumes(
    pool_run: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """`dask scheduler` and `dask worker` as separate processes; the scheduler is
    SIGKILLed after 2 rows: the command stops (exit 3) saying the stored trials are kept
    and to rerun; a rerun on a new scheduler completes with the pool's files."""
    out = tmp_path / "lost"
    scheduler, workers, address = _scheduler_and_workers(tmp_path)
    try:
        seen = when_rows(out, 2, lambda: os.killpg(scheduler.pid, signal.SIGKILL))
        code = main(["run", "inhand", "--out", str(out), "--scheduler", address, *QUICK])
        err = capsys.readouterr().err
        assert code == 3, err
        assert f"lost the Dask scheduler at {address}" in err and "rerun the same command to resume" in err
        assert 2 <= seen["rows"] < TRIALS
    finally:
        _stop(scheduler)
        _stop(workers)
    kept = row_count(out)
    assert kept < TRIALS
    scheduler, workers, address = _scheduler_and_workers(tmp_path)
    try:
        assert main(["run", "inhand", "--out", str(out), "--scheduler", address, *QUICK]) == 0
    finally:
        _stop(scheduler)
        _stop(workers)
    assert [int(r["index"]) for r in rows(out)] == list(range(TRIALS))
    assert_same_run(pool_run, out)
