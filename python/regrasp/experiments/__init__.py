"""Experiments: one module per strategy, each with a validated config (defaults from its
paper), ``run_trial(config, seed) -> TrialResult`` and the campaign that reproduces the
paper's table. Shared machinery lives in :mod:`regrasp.experiments.trial` and the
campaign runner."""
