"""The one place where plants step MuJoCo, and the process-local count of the time spent
there.

Every plant advances its physics through :func:`step`, which times ``mujoco.mj_step``
with ``time.perf_counter_ns``. :func:`physics_ns` is the total so far in this process;
the lockstep driver reports each run's share, and the campaign-overhead benchmark splits
a campaign's wall time into physics and everything else from it. The count is host time:
it never enters a trial's results, which stay deterministic.
"""

from __future__ import annotations

from time import perf_counter_ns

import mujoco

__all__ = ["physics_ns", "step"]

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
