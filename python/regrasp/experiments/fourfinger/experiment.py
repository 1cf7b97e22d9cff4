"""The four-finger regrasp as an experiment plug-in (``regrasp run fourfinger``): a thin
class over :mod:`.campaign` (the lift, the headline regrasps, the randomised
transitions) and :mod:`.report` (Figs. 8-15 analogues)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from regrasp.campaign import RunStore, TrialSpec
from regrasp.core.calibration import Calibrated
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.fourfinger import campaign, report
from regrasp.experiments.fourfinger.config import TICK_COMPUTE_S, FourFingerConfig
from regrasp.experiments.fourfinger.trial import run_trial
from regrasp.experiments.headline import Headline
from regrasp.experiments.protocol import CampaignOptions, Experiment, Option, Table, stored_trials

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
    quick = {"repetitions": 1}
    options = (Option("--repetitions", "randomised trials per transition and mode", field="repetitions"),)
    calibration = (
        Calibrated("kp, kd, ki", (1500.0, 30.0, 20.0), "1/s^2, 1/s, 1/s^3", "paper", "the paper's PID gains at 2 ms"),
        Calibrated("regrasp.grasp_force", 1.5, "N", "paper", "h_g of section 5.3"),
        Calibrated("object.mass", 0.2182, "kg", "paper", "the PVC pipe of section 5.3"),
        Calibrated("object.diameter", 0.070, "m", "paper", "the PVC pipe of section 5.3"),
        Calibrated("object.length", 0.135, "m", "paper", "the PVC pipe of section 5.3"),
        Calibrated("object.friction", 0.686, "-", "paper", "the PVC pipe against the fingertips, section 5.3"),
        Calibrated(
            "hand azimuths",
            (180.0, 35.0, 0.0, -35.0),
            "deg",
            "physical",
            "thumb and finger contact azimuths, chosen from a static search of the grasps' friction angles "
            "(no simulation)",
        ),
        Calibrated(
            "contact heights",
            (0.02, 0.02, 0.04, 0.02),
            "m",
            "physical",
            "thumb, index, middle, ring contacts above the pipe's centre: the middle finger 20 mm higher, so that "
            "the grasps {1,2,3} and {1,3,4} are both inside their friction cones (the same static search)",
        ),
        Calibrated("armature", 2e-3, "kg m^2", "physical", "a 17 g, 6 mm rotor behind the 1/80 gear"),
        Calibrated("torque_limit", 0.75, "N m", "physical", "3 x rated torque of a 1.4 W servo x 80 x 70 %"),
        Calibrated(
            "joint friction, damping",
            (0.005, 0.01),
            "N m, N m s/rad",
            "physical",
            "guessed harmonic-drive losses; the paper gives none",
        ),
        Calibrated(
            "kf",
            5.0,
            "1/s",
            "fitted",
            "grasp-force integral gain: set once, kept after the first closed-loop trials of the headline regrasps "
            "(unrandomised, trial seeds 0 and 100: noise only)",
            seeds=(0,),
        ),
        Calibrated(
            "idle finger gap",
            5e-4,
            "m",
            "fitted",
            "fingers out of the grasp wait this far off the pipe: chosen after a resting idle finger's touches "
            "kicked the friction angles of the lift above atan(mu) (seed 0)",
            seeds=(0,),
        ),
        Calibrated(
            "approach_force, approach_time, approach_damping",
            (0.5, 0.5, 0.3),
            "N, s, N m s/rad",
            "fitted",
            "the smooth shift's joining finger is pushed to the pipe over the 0.5 s before t0 by a force ramping "
            "to 0.5 N, its joints damped: 0.2 N first (seed 0), raised to 0.5 N after the joining finger touched at "
            "0.2 N and reached its friction cone (joint dry friction leaves ~0.1 N tangential at rest)",
            seeds=(0,),
        ),
        Calibrated(
            "contact_force_threshold",
            0.1,
            "N",
            "physical",
            "a finger counts in the pose estimate while its F/T sensor reads this push: 5 x the sensor noise",
        ),
        Calibrated(
            "noslip_iterations",
            10,
            "-",
            "fitted",
            "MuJoCo's no-slip solver, added after seeing 0.1 mm/s creep of tips inside their cones (seed 0)",
            seeds=(0,),
        ),
        declared_compute(
            TICK_COMPUTE_S, "benches/fourfinger.rs: fourfinger_tick_shifting (the slower tick; initial 3.65 us)"
        ),
    )

    def specs(self, config: FourFingerConfig) -> Sequence[TrialSpec]:
        return campaign.specs(config)

    def summarize(self, config: FourFingerConfig, store: RunStore) -> dict[str, Any]:
        return campaign.summarize(config, stored_trials(store))

    def headline(self, config: FourFingerConfig, summary: Mapping[str, Any]) -> Headline:
        """The lift's largest friction angle and error; per transition and mode the pipe
        held, the vibration, how far the pipe moved, the smallest margin of a touching
        finger to its friction cone, and the vibration ratio (median and smallest over the
        paired trials)."""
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
            for figure in ("vibration_ratio", "vibration_ratio_min"):
                if row.get(figure) is not None:
                    values[f"{row['from']}->{row['to']}/{figure}"] = row[figure]
        return Headline(successes=successes, values=values)

    def announce(self, config: FourFingerConfig, out: Path) -> str:
        return (
            f"Four-finger regrasp ({self.paper}): {self.expected_trials(config)} trials (the lift, two headline "
            f"regrasps, {config.repetitions} randomised per transition and mode), seed {config.seed}, results in {out}"
        )

    def report(self, config: FourFingerConfig, summary: Mapping[str, Any]) -> Sequence[Table | str]:
        out: list[Table | str] = []
        lift = summary.get("lift")
        if lift:
            out.append(
                f"Lift 20 mm: lift error {lift['lift_error_mm']:.2f} mm, largest friction angle "
                f"{lift['max_friction_angle_rad']:.3f} rad (limit atan(mu) = {lift['friction_limit_rad']:.3f} rad)"
            )
        h = summary.get("headline", {})
        if "vibration_ratio" in h:
            out.append(
                f"Headline {{1,2,4}} -> {{1,2,3}}: vibration RMS instantaneous "
                f"{h['instantaneous']['grasp_force_vibration_rms_n']:.4f} N, smooth "
                f"{h['smooth']['grasp_force_vibration_rms_n']:.4f} N, ratio {h['vibration_ratio']:.1f}"
            )
        out.append(
            Table(
                "Randomised regrasps (medians of the vibration RMS; largest displacement and rotation)",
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
            if index not in done:
                continue
            series = store.series(index)
            p = plan[index]
            paths.append(
                report.plot_lift(store.root, series, p) if p.lift else report.plot_regrasp(store.root, series, p)
            )
        return paths
