"""Experiments: one plug-in per strategy, run by the shared machinery.

* :mod:`.protocol`: the :class:`~regrasp.experiments.protocol.Experiment` base class a
  strategy's plug-in derives from (config model, trials, summary, printed report,
  figures, its own command-line options);
* :mod:`.registry`: the one registry the CLI (``regrasp run <name>``, ``regrasp list``)
  and the benchmarks are built from; :mod:`.builtin` registers the project's strategies;
* :mod:`.trial`: what a trial returns (``TrialResult``) and how its randomness is derived;
* :mod:`.verdict`: the judge's decision (``Verdict``), the same type for every strategy;
* :mod:`.config_errors`: the strict config base model and messages naming the bad field;
* one package per strategy (``inhand``, ``throwcatch``, ``scoop``): config, trial, judge,
  campaign, report and the plug-in (``experiment.py``).
"""
