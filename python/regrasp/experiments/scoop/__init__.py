"""High-speed scooping of a thin card, after "High-Speed Scooping through Dynamic
Manipulation: Model and Practice" (Cha, Lee and Seo): config, trial, judge, models, the
paper's settings and the campaign.

>>> from regrasp.experiments.scoop import ScoopTrial, run_trial
>>> result = run_trial(ScoopTrial(alpha_deg=40, d=0.005), seed=1)
>>> result.success, result.failure, result.metrics["vx"]  # doctest: +SKIP
"""

from regrasp.experiments.scoop.config import ScoopTrial
from regrasp.experiments.scoop.judge import ScoopJudge
from regrasp.experiments.scoop.settings import TABLE_I, TABLE_II, config_for, paper_figures
from regrasp.experiments.scoop.trial import run_trial, trial_key

__all__ = [
    "TABLE_I",
    "TABLE_II",
    "ScoopTrial",
    "ScoopJudge",
    "config_for",
    "paper_figures",
    "run_trial",
    "trial_key",
]
