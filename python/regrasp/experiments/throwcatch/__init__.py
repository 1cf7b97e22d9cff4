"""The throw and catch of "Dynamic Regrasping with Asynchronous Vision Feedback using a
Minimalist Robotic System": throw the object straight up and catch it at the apex with a
desired grasp change, the throw refined from a slow camera.

* :mod:`.config`: the validated config (objects, throw, controller, camera, encoders,
  identification, refinement, judge);
* :func:`run_trial`: one throw in MuJoCo through the rtloop scheduler;
* :mod:`.judge`: success and Fig. 4's failure classes from ground truth;
* :mod:`.vision`: asynchronous vision feedback: e_throw and the residual update;
* :mod:`.campaign`: identification, refinement iterations per object, evaluation;
* :mod:`.report`: planned against actual object trajectory, joint tracking, torques.
"""

from regrasp.experiments.throwcatch.config import ThrowCatchConfig, ThrowCatchTrial
from regrasp.experiments.throwcatch.trial import run_trial

__all__ = ["ThrowCatchConfig", "ThrowCatchTrial", "run_trial"]
