"""The in-hand regrasp of "Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and
High-Speed Vision": rotate a cube in hand by rolling contact, release it and catch it
90 deg on.

* :mod:`.config`: the validated config with the paper's defaults (Tables 1 and 2);
* :func:`run_trial`: one trial in MuJoCo through the rtloop scheduler;
* :mod:`.judge`: success and completion time from ground truth;
* :mod:`.campaign`: the paper's 60 regraspings, Table 3, and the camera sweep;
* :mod:`.report`: Figs. 6-8 and 14, and an optional video.
"""

from regrasp.experiments.inhand.config import InHandConfig, InHandTrial
from regrasp.experiments.inhand.trial import run_trial

__all__ = ["InHandConfig", "InHandTrial", "run_trial"]
