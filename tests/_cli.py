"""`regrasp run` for tests: the argument list most tests repeat, and the check that a
run is refused, each in one place.

A test runs one seed, by default calibration seed 0 (a regression run, marked with
``--calibration-seed`` as the CLI requires: seeds below 100 are calibration seeds), quietly.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from regrasp.cli import main

# Seeds below this one are calibration seeds (regrasp.core.calibration: 100-104 and 150 are development seeds).
FIRST_EVALUATION_SEED = 100


def run_args(
    experiment: str,
    out: Path,
    *extra: str,
    seed: int | None = 0,
    config: Path | str | None = None,
    workers: int | None = None,
    quiet: bool = True,
) -> list[str]:
    """``run EXPERIMENT --out OUT`` on ``seed`` (None: the evaluation block), with ``config``
    and ``workers`` where given, ``--quiet`` unless told, then ``extra``."""
    args = ["run", experiment, "--out", str(out)]
    if seed is not None:
        args += ["--seed", str(seed)]
        if seed < FIRST_EVALUATION_SEED:
            args.append("--calibration-seed")
    if config is not None:
        args += ["--config", str(config)]
    if workers is not None:
        args += ["--workers", str(workers)]
    if quiet:
        args.append("--quiet")
    return [*args, *extra]


def run_cli(experiment: str, out: Path, *extra: str, **options: Any) -> int:
    """Runs ``run_args(experiment, out, *extra, **options)`` in this process; the exit code."""
    return main(run_args(experiment, out, *extra, **options))


def assert_refused(
    capsys: pytest.CaptureFixture[str], experiment: str, out: Path, message: str, *extra: str, **options: Any
) -> None:
    """The run is refused (exit code 2) before any trial, with ``message`` on stderr."""
    assert run_cli(experiment, out, *extra, **options) == 2
    assert message in capsys.readouterr().err
    assert not (out / "trials.csv").exists()
