"""Campaigns: many trials of one experiment, run on every core, written as they finish,
resumable after an interruption, identical for any number of workers.

* :class:`TrialSpec`: what one trial is (its index, key, parameters and seed).
* :class:`RunStore`: the run directory (config snapshot, metadata, ``trials.csv``,
  per-trial series, ``summary.json``).
* :func:`run_campaign`: runs the trials a store does not hold yet.
"""

from regrasp.campaign.runner import run_campaign
from regrasp.campaign.spec import TrialSpec
from regrasp.campaign.store import CampaignMismatch, RunStore

__all__ = ["CampaignMismatch", "RunStore", "TrialSpec", "run_campaign"]
