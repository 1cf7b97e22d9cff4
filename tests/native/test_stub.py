"""The checked-in stub of the native module matches what the compiled module exports,
and its typed dicts what the classes return."""

from __future__ import annotations

import ast
import subprocess
import sys
from importlib.resources import files

import numpy as np
import pytest

from regrasp import _native
from regrasp.plants import vx300s


def test_stub_matches_compiled_module() -> None:
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "regrasp._native", "--concise"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_package_is_typed() -> None:
    assert files("regrasp").joinpath("py.typed").is_file()
    assert files("regrasp").joinpath("_native.pyi").is_file()


def _typed_dict(name: str) -> dict[str, str]:
    """The fields of the stub's TypedDict `name` and their annotations, as written."""
    tree = ast.parse(files("regrasp").joinpath("_native.pyi").read_text())
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name == name:
            return {
                n.target.id: ast.unparse(n.annotation)
                for n in node.body
                if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
            }
    raise LookupError(name)


def _in_hand() -> _native.InHandController:
    c = _native.InHandController({"object_size": 0.05})
    q = np.array([0.5, 1.0, -0.5, -1.0])
    c.reset(0, q)
    c.update(1_000_000, q)
    return c


def _throw_catch() -> _native.ThrowCatchController:
    chain = vx300s.Vx300s(vx300s.load_model()).chain()
    c = _native.ThrowCatchController(chain)
    q = np.array([0.0, 0.3, 0.9, 0.0, -1.2, 0.0])
    c.reset(0, q)
    c.update(1_000_000, q, np.zeros(6))
    return c


@pytest.mark.parametrize(
    ("make", "typed_dict"),
    [(_in_hand, "_InHandDiagnostics"), (_throw_catch, "_ThrowCatchDiagnostics")],
)
def test_diagnostics_are_their_typed_dicts(make, typed_dict: str) -> None:
    controller = make()
    d = controller.diagnostics()
    fields = _typed_dict(typed_dict)
    assert list(d) == list(fields)
    for key, annotation in fields.items():
        value = d[key]
        if annotation == "int":
            assert type(value) is int, key
        elif annotation == "float":
            assert type(value) is float, key
        elif annotation.startswith("dict["):
            # The phase start times, by the phase names of the class.
            assert list(value) == list(controller.PHASES), key
            assert all(type(v) is int for v in value.values()), key
        else:
            assert annotation == "npt.NDArray[np.float64]", key
            assert isinstance(value, np.ndarray) and value.dtype == np.float64, key
