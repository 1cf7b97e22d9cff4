"""regrasp: dynamic regrasping with a Rust real-time core and MuJoCo experiments.

The native core is :mod:`regrasp._native`; the public faces are the submodules
(:mod:`regrasp.kinematics`, ...) and the exceptions below.
"""

from regrasp._native import RegraspError, SingularConfiguration, __version__
from regrasp._native import IkNotConverged

__all__ = ["RegraspError", "SingularConfiguration", "__version__"]
__all__ += ["IkNotConverged"]
