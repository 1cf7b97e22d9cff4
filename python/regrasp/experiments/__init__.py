"""Experiments: one plug-in per strategy, run by the shared machinery.

* :mod:`.protocol`: the :class:`~regrasp.experiments.protocol.Experiment` base class a
  strategy's plug-in derives from (config model, trials, judge, summary, printed report,
  figures, its own command-line options, its calibration);
* :mod:`.registry`: the one registry the CLI (``regrasp run <name>``, ``regrasp list``)
  and the benchmarks are built from; :mod:`.builtin` lists the project's strategies;
* :mod:`.lockstep`: the one driver every trial's plant, sensors and controller run on;
  :mod:`.fault_session`: a trial's faults; :mod:`.fault_campaign`, :mod:`.sensing_sweep`,
  :mod:`.multiseed`: the campaigns built on the plug-ins;
* one package per strategy, each with the same modules: ``config`` (``<Name>Config``, the
  trial's parameters), ``trial`` (``run_trial``), ``judge`` (ground truth only, a
  :class:`~regrasp.core.verdict.Verdict`), ``calibration`` (every chosen value),
  ``campaign``, ``report`` and the plug-in, ``experiment``: ``inhand``, ``throwcatch``,
  ``scoop``, ``fourfinger``, ``spin``.

The types under all of them (trial result, seeds, verdict, config errors, control
timing, calibration) are in :mod:`regrasp.core`.
"""
