"""The four-finger regrasp as an experiment plug-in (``regrasp run fourfinger``): a thin
class over :mod:`.campaign` (the lift, the headline regrasps, the randomised
transitions) and :mod:`.report` (Figs. 8-15 analogues)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.campaign import RunStore, TrialSpec
from regrasp.core.verdict import Verdict
from regrasp.experiments.fourfinger import campaign, judge, report
from regrasp.experiments.fourfinger.calibration import CALIBRATION
from regrasp.experiments.fourfinger.config import FourFingerConfig, FourFingerTrial
from regrasp.experiments.fourfinger.realtime import realtime_trial
from regrasp.experiments.fourfinger.trial import run_trial
from regrasp.experiments.headline import Headline
from regrasp.experiments.protocol import CampaignOptions, Experiment, Option, RobustnessFactor, Table, stored_trials
from regrasp.experiments.realtime_plant import RealtimeSupport

__all__ = ["FourFingerPlugin"]


class FourFingerPlugin(Experiment):
    """A four-finger, 13-joint hand lifts a PVC pipe and hands its grasp from one finger
    to another, instantaneously or by shifting the grasping force linearly."""

    name = "fourfinger"
    paper = campaign.PAPER
    description = "four-finger hand: lift a pipe, regrasp it instantaneously or by shifting the grasping force"
    config_model = FourFingerConfig
    key_columns = campaign.KEY_COLUMNS
    metric_columns = campaign.METRIC_COLUMNS
    trial_fn = run_trial
    realtime = RealtimeSupport("fourfinger", realtime_trial, payload_len=26)
    quick = {"repetitions": 1}
    # The encoder and F/T readings, the controller's grasping parameters (reference,
    # measured) and its torques.
    controller_columns = ("q", "href", "hmeas", "ft", "tau")

    def judge_series(self, params: FourFingerTrial, series: Mapping[str, npt.NDArray[np.float64]]) -> Verdict:
        return judge.verdict(params, series)

    options = (Option("--repetitions", "randomised trials per transition and mode", field="repetitions"),)
    # The plant away from the controller's pipe and motors ([plant]) and the F/T sensor
    # (which the controller does not model); mass and friction also together, heavier
    # and more slippery level by level.
    robustness = (
        RobustnessFactor("pipe mass", "plant.mass_scale", (0.5, 1.5, 2.0, 3.0)),
        RobustnessFactor("pipe diameter", "plant.diameter_scale", (0.8, 0.9, 1.1, 1.2)),
        RobustnessFactor("friction", "plant.friction_scale", (1.5, 0.8, 0.7, 0.5)),
        RobustnessFactor("actuator strength", "plant.actuator_scale", (0.5, 0.7, 1.5)),
        RobustnessFactor("F/T latency", "sensors.force_latency_ms", (0.0, 2.5, 5.0)),
        RobustnessFactor("F/T noise", "sensors.force_noise", (0.5, 2.0, 4.0)),
    )
    robustness_combined = (("pipe mass", "friction"),)
    calibration = CALIBRATION

    def specs(self, config: FourFingerConfig) -> Sequence[TrialSpec]:
        return campaign.specs(config)

    def summarize(self, config: FourFingerConfig, store: RunStore) -> dict[str, Any]:
        return campaign.summarize(config, stored_trials(store))

    def headline(self, config: FourFingerConfig, summary: Mapping[str, Any]) -> Headline:
        """The lift's largest friction angle and error; per transition and mode the pipe
        held, the vibration, how far the pipe moved, the smallest margin of a touching
        finger to its friction cone, and the vibration ratio (median and smallest over the
        paired trials: median, smallest and largest)."""
        lift = summary.get("lift") or {}
        values: dict[str, float | None] = {
            "lift/max_friction_angle_rad": lift.get("max_friction_angle_rad"),
            "lift/lift_error_mm": lift.get("lift_error_mm"),
        }
        successes: dict[str, tuple[int, int]] = {}
        for row in summary.get("transitions") or ():
            name = f"{row['from']}->{row['to']}/{row['mode']}"
            successes[name] = (int(row["successes"]), int(row["trials"]))
            for figure in (
                "grasp_force_vibration_rms_n",
                "object_displacement_mm",
                "object_rotation_deg",
                "min_friction_margin_rad",
            ):
                values[f"{name}/{figure}"] = row.get(figure)
            for figure in ("vibration_ratio", "vibration_ratio_min", "vibration_ratio_max"):
                if row.get(figure) is not None:
                    values[f"{row['from']}->{row['to']}/{figure}"] = row[figure]
        return Headline(successes=successes, values=values)

    def announce(self, config: FourFingerConfig, out: Path) -> str:
        return (
            f"Four-finger regrasp ({self.paper}): {self.expected_trials(config)} trials (the lift, two headline "
            f"regrasps, {config.repetitions} randomised per transition and mode), seed {config.seed}, results in {out}"
        )

    def report(self, config: FourFingerConfig, summary: Mapping[str, Any]) -> Sequence[Table | str]:
        out: list[Table | str] = [f"Grasping force h_g = {summary['grasp_force_n']:.3f} N"]
        lift = summary.get("lift")
        if lift:
            out.append(
                f"Lift 20 mm: lift error {lift['lift_error_mm']:.2f} mm, largest friction angle "
                f"{lift['max_friction_angle_rad']:.3f} rad (limit atan(mu) = {lift['friction_limit_rad']:.3f} rad)"
            )
        h = summary.get("headline_regrasps", {})
        if "vibration_ratio" in h:
            out.append(
                f"Headline {{1,2,4}} -> {{1,2,3}}: vibration RMS instantaneous "
                f"{h['instantaneous']['grasp_force_vibration_rms_n']:.4f} N, smooth "
                f"{h['smooth']['grasp_force_vibration_rms_n']:.4f} N, ratio {h['vibration_ratio']:.1f}"
            )
        out.append(
            Table(
                "Randomised regrasps (medians of the vibration RMS; the ratio instantaneous/smooth over the pairs "
                "of a seed; largest displacement and rotation)",
                *campaign.table_rows(summary),
            )
        )
        return out

    def figures(
        self, config: FourFingerConfig, store: RunStore, summary: Mapping[str, Any], options: CampaignOptions
    ) -> Sequence[Path]:
        plan = campaign.plan(config)
        paths = []
        done = {t.index for t in stored_trials(store)}
        for index in (0, 1, 2):
            # A trial that raised before it ran (a grasp outside its cone) has no series.
            if index not in done or not store.series_path(index).exists():
                continue
            series = store.series(index)
            p, _ = plan[index]
            paths.append(
                report.plot_lift(store.root, series, p) if p.lift else report.plot_regrasp(store.root, series, p)
            )
        return paths
