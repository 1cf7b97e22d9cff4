"""The checked-in stub of the native module matches what the compiled module exports."""

from __future__ import annotations

import subprocess
import sys


def test_stub_matches_compiled_module() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "regrasp._native", "--concise"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_package_is_typed() -> None:
    from importlib.resources import files

    assert files("regrasp").joinpath("py.typed").is_file()
    assert files("regrasp").joinpath("_native.pyi").is_file()
