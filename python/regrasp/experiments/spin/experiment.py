"""The disk spin as an experiment plug-in (``regrasp run spin``): learning from
demonstrations, then the learned spin and the finger-gaiting baseline at every target
(the paper's Tables 2 and 3), a thin class over :mod:`.campaign` and :mod:`.report`."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from regrasp.campaign import RunStore
from regrasp.campaign.runner import run_campaign
from regrasp.experiments.headline import Headline
from regrasp.experiments.protocol import (
    CameraFields,
    CampaignOptions,
    Experiment,
    Option,
    RobustnessFactor,
    Table,
    stored_trials,
)
from regrasp.experiments.realtime_plant import RealtimeSupport
from regrasp.experiments.spin import campaign, report
from regrasp.experiments.spin.calibration import CALIBRATION
from regrasp.experiments.spin.config import SpinConfig
from regrasp.experiments.spin.realtime import realtime_trial
from regrasp.experiments.spin.trial import run_trial

__all__ = ["SpinPlugin"]


class SpinPlugin(Experiment):
    """Spin a disk by a move learned from demonstration and stop it at 90, 120 and 180 deg
    by a vision-timed catch; finger gaiting as the baseline."""

    name = "spin"
    paper = campaign.PAPER
    description = "spin a disk by a learned fling and catch it at a target angle (Tables 2 and 3)"
    config_model = SpinConfig
    key_columns = campaign.KEY_COLUMNS
    metric_columns = campaign.METRIC_COLUMNS
    trial_fn = run_trial
    realtime = RealtimeSupport("spin", realtime_trial)
    quick = {"trials": 2, "targets_deg": [90.0, 180.0]}
    camera = CameraFields(rate="camera.fps", latency="camera.latency", noise=("camera.noise_deg",))
    # The plant away from the nominal disk and motors ([plant_factors], evaluation trials only:
    # the teacher demonstrates on the nominal plant) and the camera (which the
    # controllers do not model); inertia and bearing damping also together.
    robustness = (
        RobustnessFactor("disk inertia", "plant_factors.inertia_scale", (0.5, 1.5, 2.0, 3.0)),
        RobustnessFactor("bearing damping", "plant_factors.bearing_damping_scale", (0.5, 1.5, 2.0, 4.0)),
        RobustnessFactor("bearing friction", "plant_factors.bearing_friction_scale", (0.5, 2.0, 4.0)),
        RobustnessFactor("actuator strength", "plant_factors.actuator_scale", (0.5, 0.7, 1.5)),
        RobustnessFactor("camera latency", "camera.latency", (0.5, 2.5, 5.0)),
        RobustnessFactor("camera noise", "camera.noise_deg", (0.5, 2.0, 4.0)),
    )
    robustness_combined = (("disk inertia", "bearing damping"),)
    calibration = CALIBRATION
    online_judge = "the judge reads the fingertips' contacts with the disk from the plant at the trial's end"
    options = (
        Option("--trials", "trials per target and method", field="trials"),
        Option("--demonstrations", "M, the teacher's demonstrations", field="demonstrations"),
    )

    def expected_trials(self, config: SpinConfig) -> int:
        return campaign.expected_trials(config)

    def run(self, config: SpinConfig, store: RunStore, options: CampaignOptions) -> None:
        profile = campaign.learn_profile(config, store.root)
        run_campaign(
            campaign.specs(config, profile.controller_profile()),
            options.trial_function(type(self).trial_fn),
            store,
            workers=options.workers,
            progress=options.progress,
            description=self.name,
        )

    def sample_specs(self, config: SpinConfig, n: int) -> Sequence[Any]:
        specs = campaign.specs(config, campaign.learn_profile(config).controller_profile())
        return list(specs[:: max(1, len(specs) // max(n, 1))][:n])

    def summarize(self, config: SpinConfig, store: RunStore) -> dict[str, Any]:
        return campaign.summarize(config, stored_trials(store), store.root)

    def headline(self, config: SpinConfig, summary: Mapping[str, Any]) -> Headline:
        """Per method (spin, gaiting) and target: the successes, the mean final angle,
        its standard deviation and the mean time of completion (Tables 2 and 3)."""
        successes: dict[str, tuple[int, int]] = {}
        values: dict[str, float | None] = {}
        for method in ("spin", "gaiting"):
            for row in summary.get(method) or ():
                name = f"{method}/{row['target_deg']:g}deg"
                successes[name] = (int(row["successes"]), int(row["trials"]))
                for figure in ("mean_final_deg", "std_deg", "mean_time_s"):
                    values[f"{name}/{figure}"] = row.get(figure)
        return Headline(successes=successes, values=values)

    def announce(self, config: SpinConfig, out: Path) -> str:
        return (
            f"Disk spin ({self.paper}): {len(config.targets_deg)} targets, {config.trials} trials each per method; "
            f"{self.expected_trials(config)} trials, seed {config.seed}, results in {out}"
        )

    def report(self, config: SpinConfig, summary: Mapping[str, Any]) -> Sequence[Table | str]:
        out: list[Table | str] = [
            Table("Table 2: learned spin (paper in brackets)", *campaign.table_rows(summary, "spin"))
        ]
        if "gaiting" in summary:
            out.append(Table("Table 3: finger gaiting (paper in brackets)", *campaign.table_rows(summary, "gaiting")))
        learning = summary.get("learning")
        if learning:
            before = sum(learning["dtw_cost_before"])
            after = sum(learning["dtw_cost_after"])
            out.append(
                f"DTW cost against the reference: {before:.1f} before, {after:.1f} after alignment; "
                f"GMM (K = {learning['gmm']['components']}) log-likelihood per sample "
                f"{learning['gmm']['log_likelihood_per_sample']:.2f}"
            )
        return out

    def figures(
        self, config: SpinConfig, store: RunStore, summary: Mapping[str, Any], options: CampaignOptions
    ) -> Sequence[Path]:
        return report.figures(store, config)
