"""The one place where plants step MuJoCo, and the process-local count of the time spent
there.

Every plant advances its physics through :func:`step`, which times ``mujoco.mj_step``
with ``time.perf_counter_ns``, or natively through :func:`native_stepper` (the lockstep
loop's native path: ``mj_step`` called from Rust, its time added with :func:`count`). :func:`physics_ns` is the total so far in this process;
the lockstep driver reports each run's share, and the campaign-overhead benchmark splits
a campaign's wall time into physics and everything else from it. The count is host time:
it never enters a trial's results, which stay deterministic.
"""

from __future__ import annotations

import ctypes
from functools import lru_cache
from pathlib import Path
from time import perf_counter_ns

import mujoco

from regrasp import _native

__all__ = ["count", "native_stepper", "physics_ns", "step"]

_elapsed_ns = 0


def step(model: mujoco.MjModel, data: mujoco.MjData, nstep: int = 1) -> None:
    """``mujoco.mj_step(model, data, nstep)``, timed."""
    global _elapsed_ns
    start = perf_counter_ns()
    mujoco.mj_step(model, data, nstep)
    _elapsed_ns += perf_counter_ns() - start


def physics_ns() -> int:
    """Host time spent inside :func:`step` in this process so far (ns)."""
    return _elapsed_ns


def count(ns: int) -> None:
    """Adds ``ns`` of host time spent stepping natively (a :func:`native_stepper`'s)."""
    global _elapsed_ns
    _elapsed_ns += int(ns)


@lru_cache(maxsize=1)
def _mj_step_address() -> int:
    """The address of ``mj_step`` in the MuJoCo library the ``mujoco`` module loaded."""
    libraries = sorted(Path(mujoco.__file__).parent.glob("libmujoco.so*"))
    if not libraries:
        raise RuntimeError(f"no libmujoco.so* beside {mujoco.__file__}")
    address = ctypes.cast(ctypes.CDLL(str(libraries[-1])).mj_step, ctypes.c_void_p).value
    if not address:
        raise RuntimeError("mj_step not found in the MuJoCo library")
    return int(address)


def native_stepper(
    model: mujoco.MjModel, data: mujoco.MjData, timestep_ns: int, *, steps_done: int | None = None
) -> _native.MjStepper:
    """``data`` of ``model`` stepped natively by the lockstep loop, ``timestep_ns`` a step
    (``(to - from) // timestep_ns`` steps an advance, or with ``steps_done`` whole steps
    counted from t = 0): the same ``mj_step`` as :func:`step`; after the run,
    :func:`count` its ``physics_ns``."""
    return _native.MjStepper(_mj_step_address(), model, data, timestep_ns, steps_done=steps_done)
