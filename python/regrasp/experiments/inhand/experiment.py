"""The in-hand regrasp as an experiment plug-in (``regrasp run inhand``): a thin class
over :mod:`.campaign` (trials and Table 3) and :mod:`.report` (figures)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.campaign import RunStore
from regrasp.campaign.spec import TrialSpec
from regrasp.core.verdict import Verdict
from regrasp.experiments.headline import Headline
from regrasp.experiments.inhand import campaign, report
from regrasp.experiments.inhand.calibration import CALIBRATION
from regrasp.experiments.inhand.config import InHandConfig, InHandTrial
from regrasp.experiments.inhand.judge import judge
from regrasp.experiments.inhand.realtime import realtime_trial
from regrasp.experiments.inhand.trial import run_trial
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

__all__ = ["InHandPlugin"]


class InHandPlugin(Experiment):
    """Rotate a cube by rolling contact, release it and catch it 90 deg on: the paper's
    60 regraspings (3 cubes x 4 initial positions x 5 repetitions) and its Table 3."""

    name = "inhand"
    paper = campaign.PAPER
    description = "rotate, release and catch a cube 90 deg on in a two-finger hand (Table 3)"
    config_model = InHandConfig
    key_columns = campaign.KEY_COLUMNS
    metric_columns = campaign.METRIC_COLUMNS
    trial_fn = run_trial
    realtime = RealtimeSupport("inhand", realtime_trial)
    quick = {"repetitions": 1}
    controller_columns = ("phase", "belief_theta", "camera_", "tau_")
    # The campaign's, with the servo refitted for the realistic loop.
    # The plant away from the controller's cube and motors ([plant]: the cube's size and
    # mass, the tips' and table's friction, the motors' limit) and the camera (latency,
    # noise: the controller does not model them); mass and tip friction also together.
    robustness = (
        RobustnessFactor("cube size", "plant.size_scale", (0.8, 0.9, 1.1, 1.2)),
        RobustnessFactor("cube mass", "plant.mass_scale", (0.5, 1.5, 2.0, 3.0)),
        RobustnessFactor("tip friction", "plant.tip_friction", (1.5, 0.8, 0.7, 0.5)),
        RobustnessFactor("table friction", "plant.table_friction", (0.5, 2.0, 4.0)),
        RobustnessFactor("actuator strength", "plant.actuator_scale", (0.5, 0.7, 1.5)),
        RobustnessFactor("camera latency", "camera.latency", (0.0, 5.0, 10.0, 20.0)),
        RobustnessFactor("camera noise", "camera.centroid_noise_px", (0.5, 2.0, 4.0, 8.0)),
    )
    robustness_combined = (("cube mass", "tip friction"),)
    calibration = CALIBRATION
    camera = CameraFields(
        rate="camera.fps", latency="camera.latency", noise=("camera.centroid_noise_px", "camera.edge_noise_px")
    )
    options = (
        Option("--repetitions", "repetitions per object and setting", field="repetitions"),
        Option("--engine", "physics engine: mujoco (default) or rapier", field="engine", kind=str),
        Option(
            "--catch-rule",
            "vision_timed (default), paper (the paper's 70 deg catch, no extrapolation) or estimator (the state estimator's belief)",
            field="catch_rule",
            kind=str,
        ),
        Option("--video", "also render the first trial to MP4 (headless GL)", kind=bool),
    )

    def specs(self, config: InHandConfig) -> Sequence[TrialSpec]:
        return campaign.paper_specs(config)

    def judge_series(self, params: InHandTrial, series: Mapping[str, npt.NDArray[np.float64]]) -> Verdict:
        return judge(series, params)

    def summarize(self, config: InHandConfig, store: RunStore) -> dict[str, Any]:
        return campaign.summarize(config, stored_trials(store))

    def headline(self, config: InHandConfig, summary: Mapping[str, Any]) -> Headline:
        """Table 3: every regrasp and each cell (setting/object); the longest completion
        and settled times of the successes, and the mean completion time."""
        successes = {"all": (int(summary["successes"]), int(summary["trials"]))}
        for setting, row in summary["table3"].items():
            for obj, cell in row.items():
                successes[f"{setting}/{obj}"] = (int(cell["successes"]), int(cell["trials"]))
        values = {k: summary.get(k) for k in ("max_completion_s", "max_settled_s", "mean_completion_s")}
        return Headline(successes=successes, values=values)

    def announce(self, config: InHandConfig, out: Path) -> str:
        return f"In-hand regrasping ({self.paper}): {self.expected_trials(config)} trials, seed {config.seed}, results in {out}"

    def report(self, config: InHandConfig, summary: Mapping[str, Any]) -> Sequence[Table | str]:
        header, rows = campaign.table3_rows(config, summary)
        out: list[Table | str] = [Table("Table 3: success rate [%] per setting and object", header, rows)]
        if summary["max_completion_s"] is not None:
            out.append(
                f"{summary['successes']}/{summary['trials']} successful; completion time of the successes: "
                f"max {summary['max_completion_s']:.3f} s, mean {summary['mean_completion_s']:.3f} s"
                + (
                    f"; at rest (settled): max {summary['max_settled_s']:.3f} s"
                    if summary.get("max_settled_s") is not None
                    else ""
                )
            )
        else:
            out.append(f"{summary['successes']}/{summary['trials']} successful")
        if summary["failures"]:
            out.append("failures by phase: " + ", ".join(f"{k} {v}" for k, v in sorted(summary["failures"].items())))
        return out

    def figures(
        self, config: InHandConfig, store: RunStore, summary: Mapping[str, Any], options: CampaignOptions
    ) -> Sequence[Path]:
        names = [s.name for s in config.settings]
        paths = [*report.plot_e1(store, config, "E1" if "E1" in names else names[0]), report.plot_theta2(store, config)]
        if options.extras.get("video"):
            spec = campaign.paper_specs(config)[0]
            paths.append(report.render_video(spec.params, spec.seed, store.root / "trial_00000.mp4"))
        return paths
