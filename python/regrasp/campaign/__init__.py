"""Campaigns: many trials of one experiment, run on every core or on a Dask cluster,
written as they finish, resumable after an interruption, identical for any executor and
number of workers.

* :class:`TrialSpec`: what one trial is (its index, key, parameters and seed).
* :class:`RunStore`: the run directory (config snapshot, metadata, ``trials.csv``,
  per-trial series, ``summary.json``).
* :func:`run_campaign`: runs the trials a store does not hold yet.
* :mod:`.executors`: where they run: the local pool (:class:`PoolExecutor`) or Dask
  (:class:`DaskExecutor`), opened by :func:`open_executor` from an :class:`ExecutorChoice`.
* :func:`failure_counts`: how many stored trials failed, by failure class.
"""

from regrasp.campaign.executors import (
    DaskExecutor,
    ExecutorChoice,
    ExecutorError,
    PoolExecutor,
    SchedulerLost,
    VersionMismatch,
    open_executor,
)
from regrasp.campaign.runner import run_campaign
from regrasp.campaign.spec import TrialSpec
from regrasp.campaign.store import CampaignMismatch, RunStore, StoredTrial, failure_counts

__all__ = [
    "CampaignMismatch",
    "DaskExecutor",
    "ExecutorChoice",
    "ExecutorError",
    "PoolExecutor",
    "RunStore",
    "SchedulerLost",
    "StoredTrial",
    "TrialSpec",
    "VersionMismatch",
    "failure_counts",
    "open_executor",
    "run_campaign",
]
