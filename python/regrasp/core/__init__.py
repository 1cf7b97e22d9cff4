"""The bottom layer: the types every experiment and the shared machinery build on, and
nothing above them.

* :mod:`.trial`: what one trial returns (:class:`~regrasp.core.trial.TrialResult`);
* :mod:`.seeds`: how a trial's randomness is derived from its seed;
* :mod:`.verdict`: the judge's decision (:class:`~regrasp.core.verdict.Verdict`), one
  type for every strategy;
* :mod:`.config_errors`: the strict config base model and the messages naming a bad field;
* :mod:`.control_timing`: the control task's budget, overrun rule and compute time;
* :mod:`.calibration`: the declaration of every chosen value, and the evaluation seeds.

It imports no other module of the package (an import-layer test and
``lint-imports`` check it).
"""
