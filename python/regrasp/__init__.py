"""regrasp: dynamic regrasping with a Rust real-time core and MuJoCo experiments.

The native core is :mod:`regrasp._native`; the public faces are the submodules
(:mod:`regrasp.kinematics`, ...) and the exceptions below.
"""

import os as _os

# Headless rendering by default: MuJoCo reads MUJOCO_GL once, when it is first imported.
if "MUJOCO_GL" not in _os.environ and not _os.environ.get("DISPLAY"):
    _os.environ["MUJOCO_GL"] = "egl"

from regrasp._native import (
    IkNotConverged,
    RegraspError,
    SingularConfiguration,
    UnreachableTask,
    __version__,
)

__all__ = ["IkNotConverged", "RegraspError", "SingularConfiguration", "UnreachableTask", "__version__"]
from regrasp._native import PlanInfeasible

__all__ += ["PlanInfeasible"]
