"""Campaigns: many trials of one experiment, run on every core, written as they finish,
resumable after an interruption, identical for any number of workers.

* :class:`TrialSpec`: what one trial is (its index, key, parameters and seed).
* :class:`RunStore`: the run directory (config snapshot, metadata, ``trials.csv``,
  per-trial series, ``summary.json``).
* :func:`run_campaign`: runs the trials a store does not hold yet.
* :func:`failure_counts`: how many stored trials failed, by failure class.
"""

from regrasp.campaign.runner import run_campaign
from regrasp.campaign.spec import TrialSpec
from regrasp.campaign.store import CampaignMismatch, RunStore, StoredTrial, failure_counts

__all__ = ["CampaignMismatch", "RunStore", "StoredTrial", "TrialSpec", "failure_counts", "run_campaign"]
