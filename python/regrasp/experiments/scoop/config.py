"""The validated configuration of a scoop campaign: the trials of Tables I and II and
the (alpha, d) map, each a :class:`~regrasp.experiments.scoop.trial_config.ScoopTrial`
(the trial's own fields and defaults, :mod:`.trial_config`) with its setting on top."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, ValidationError, model_validator

from regrasp.core.config_errors import StrictModel
from regrasp.experiments.scoop.settings import TABLE_I, TABLE_II, config_for
from regrasp.experiments.scoop.trial_config import TICK_COMPUTE_S, FrictionRange, ScoopTrial, reasons
from regrasp.faults.spec import Faults

__all__ = ["TICK_COMPUTE_S", "FrictionRange", "ScoopConfig", "ScoopTrial"]


class ScoopConfig(StrictModel):
    """A campaign: ``trials`` per setting of Tables I and II and ``map_trials`` per
    reachable cell of the (alpha, d) map (0: no map), every trial's config being
    ``trial`` with its setting's own fields (attack angle, finger distance, gains, tilt,
    tip) on top. Every setting must give a valid config; map cells the gripper cannot
    reach are left out."""

    trials: int = Field(default=30, ge=1, le=10_000, description="trials per setting of Tables I and II")
    map_trials: int = Field(default=10, ge=0, le=10_000, description="trials per cell of the (alpha, d) map; 0: none")
    seed: int = Field(default=0, ge=0, description="the campaign's random seed")
    table_ii_gains: Literal["mapped", "paper"] = Field(
        default="mapped",
        description=(
            "Table II's thumb gains: 'mapped' (the gains giving this plant the paper's strike speeds, "
            "settings.TABLE_II_THUMB_GAINS) or 'paper' (the paper's own 60-110)"
        ),
    )
    trial: ScoopTrial = Field(
        default_factory=ScoopTrial, description="every trial's config before its setting's fields"
    )
    faults: Faults = Field(default_factory=Faults, description="sensor and timing faults of every trial (none)")

    def base_trial(self) -> ScoopTrial:
        """``trial`` with the campaign's ``faults`` (when any: else ``trial`` itself)."""
        return self.trial.model_copy(update={"faults": self.faults}) if self.faults.active else self.trial

    @model_validator(mode="after")
    def _no_camera_faults(self) -> ScoopConfig:
        if self.faults.camera or self.trial.faults.camera:
            raise ValueError("faults.camera: the scoop has no camera (its controller sees the encoders only)")
        return self

    @model_validator(mode="after")
    def _every_setting_is_valid(self) -> ScoopConfig:
        for table, sweeps in (("I", TABLE_I), ("II", TABLE_II)):
            for sweep, settings in sweeps.items():
                for i, setting in enumerate(settings):
                    try:
                        config_for(setting, self.trial)
                    except ValidationError as e:
                        raise ValueError(f"Table {table}, {sweep} sweep, setting {i}: {reasons(e)}") from None
        return self
