"""High-speed scooping as an experiment plug-in (``regrasp run scoop``): a thin class over
:mod:`.campaign` (Tables I and II, the (alpha, d) map) and :mod:`.report` (figures)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from regrasp.campaign import RunStore, StoredTrial, TrialSpec
from regrasp.experiments.headline import Headline
from regrasp.experiments.protocol import CampaignOptions, Experiment, Option, RobustnessFactor, Table, stored_trials
from regrasp.experiments.realtime_plant import RealtimeSupport
from regrasp.experiments.scoop import campaign, report
from regrasp.experiments.scoop.agreement import agreement, agreement_table, pooled_sweeps
from regrasp.experiments.scoop.calibration import CALIBRATION
from regrasp.experiments.scoop.config import ScoopConfig
from regrasp.experiments.scoop.realtime import realtime_trial
from regrasp.experiments.scoop.settings import TABLE_II
from regrasp.experiments.scoop.trial import run_trial
from regrasp.faults.spec import without_default_faults

__all__ = ["ScoopPlugin"]


class ScoopPlugin(Experiment):
    """Scoop a thin card off a table with a two-digit direct-drive gripper: the paper's
    Table I (single digit) and Table II (two digits), and a map over (alpha, d)."""

    name = "scoop"
    paper = campaign.PAPER
    description = "scoop a thin card off a table (Tables I and II, a success map over alpha and d)"
    config_model = ScoopConfig
    key_columns = campaign.KEY_COLUMNS
    metric_columns = campaign.METRIC_COLUMNS
    trial_fn = run_trial
    realtime = RealtimeSupport("scoop", realtime_trial)
    quick = {"trials": 1, "map_trials": 0}
    calibration = CALIBRATION
    # The card and the table away from the configured ones (the controller models
    # no friction; its plan keeps the configured card's thickness) and the encoders (latency, noise);
    # the card's thickness and friction also together.
    robustness = (
        RobustnessFactor("card thickness", "trial.plant.card_thickness_scale", (0.5, 1.5, 2.0, 3.0)),
        RobustnessFactor("card friction", "trial.plant.card_friction_scale", (0.5, 0.7, 1.3, 1.5)),
        RobustnessFactor("table friction", "trial.plant.table_friction_scale", (0.5, 0.7, 1.5, 2.0)),
        RobustnessFactor("encoder latency", "trial.encoder_latency_samples", (0.0, 2.0, 4.0)),
        RobustnessFactor("encoder noise", "trial.encoder_noise_counts", (0.0, 4.0, 16.0)),
    )
    robustness_combined = (("card thickness", "card friction"),)

    def robustness_counts(self, config: ScoopConfig, trials: Sequence[StoredTrial]) -> tuple[int, int]:
        """The Table II settings the paper succeeds in at least 90 % of the time (alpha
        40 deg, d 5 mm, the swivel tip at beta 15 and 25 deg): the others are meant to fail."""
        keep = {
            (sweep, i)
            for sweep, settings in TABLE_II.items()
            for i, setting in enumerate(settings)
            if setting["paper_successes"] >= 0.9 * setting["paper_trials"]
        }
        mine = [t for t in trials if t.row["table"] == "II" and (t.row["sweep"], int(t.row["setting"])) in keep]
        return sum(t.success for t in mine), len(mine)

    online_judge = (
        "the judge watches the plant at every physics step until the strike and every tick after (ScoopJudge); "
        "the controller's collision flag is recorded beside its verdict, never read by it"
    )
    options = (
        Option("--trials", "trials per setting of Tables I and II", field="trials"),
        Option("--map-trials", "trials per cell of the (alpha, d) map; 0: no map", field="map_trials"),
        Option(
            "--table-ii-gains",
            "mapped (default: the thumb gains giving the paper's strike speeds) or paper (the paper's own gains)",
            field="table_ii_gains",
            kind=str,
        ),
    )

    def specs(self, config: ScoopConfig) -> Sequence[TrialSpec]:
        return campaign.specs(config.trials, config.map_trials, config.seed, config.base_trial(), config.table_ii_gains)

    def fault_specs(self, config: ScoopConfig, n: int, workdir: Path) -> Sequence[TrialSpec]:
        """``n`` trials spread over Table II (two digits, the paper's gripper), whose
        settings mostly scoop: a fault's effect shows against successes."""
        specs = [s for s in self.specs(config) if s.key["table"] == "II"]
        return specs[:: max(1, len(specs) // max(n, 1))][:n]

    def store_config(self, config: ScoopConfig) -> Mapping[str, Any]:
        # The settings tables are code, not config: kept in config.json so that a run
        # directory made with other tables is not resumed.
        settings = [
            [t, s, i, setting]
            for t, s, i, setting in campaign.campaign_settings(config.map_trials, config.table_ii_gains)
        ]
        return {"experiment": self.name, **without_default_faults(config.model_dump(mode="json")), "settings": settings}

    def summarize(self, config: ScoopConfig, store: RunStore) -> dict[str, Any]:
        return campaign.summarize(stored_trials(store), config.map_trials, config.trial, config.table_ii_gains)

    def headline(self, config: ScoopConfig, summary: Mapping[str, Any]) -> Headline:
        """Table II: every row's successes and each sweep's Spearman correlation with the
        paper's counts; Table I's v_x is an imposed input (its gains were fitted to give
        it), so it is no headline."""
        successes: dict[str, tuple[int, int]] = {}
        for sweep, entries in summary["sweeps"].items():
            for e in entries:
                setting = f"beta={e['beta']:g}/{e['tip']}" if sweep == "swivel" else f"{sweep}={e['value']:g}"
                successes[f"{sweep}/{setting}"] = (int(e["successes"]), int(e["trials"]))
        correlations = {k: float(v) for k, v in summary["spearman_with_paper"].items()}
        a = agreement(summary["sweeps"])
        values: dict[str, float | None] = {"table_ii/mean_abs_difference_pp": a["mean_abs_difference_pp"]}
        values |= {f"{s}/mean_abs_difference_pp": v for s, v in a["mean_abs_difference_pp_by_sweep"].items()}
        return Headline(successes=successes, correlations=correlations, values=values)

    def config_from_store(self, stored: Mapping[str, Any]) -> ScoopConfig:
        # store_config adds the settings tables and the name beside the config's fields.
        fields = {k: v for k, v in stored.items() if k not in ("experiment", "settings")}
        config: ScoopConfig = super().config_from_store(fields)
        return config

    def announce(self, config: ScoopConfig, out: Path) -> str:
        return (
            f"Scooping a thin card ({self.paper}): {self.expected_trials(config)} trials ({config.trials} per "
            f"setting, {config.map_trials} per map cell), seed {config.seed}, results in {out}"
        )

    def report(self, config: ScoopConfig, summary: Mapping[str, Any]) -> Sequence[Table | str]:
        out: list[Table | str] = [
            Table("Table I: single digit, means over trials (paper in brackets)", *campaign.table1_rows(summary)),
            Table("Table II: two digits, successes (paper)", *campaign.table2_rows(summary)),
        ]
        rho = ", ".join(f"{k} {v:+.2f}" for k, v in summary["spearman_with_paper"].items())
        out.append(f"Spearman rank correlation with the paper's rows: {rho}")
        out += agreement_table(agreement(summary["sweeps"]), "Table II: absolute agreement with the paper")
        if "map" in summary:
            m = summary["map"]
            header = ["alpha \\ d", *[f"{1e3 * d:.0f} mm" for d in m["d"]]]
            rows = [
                [f"{a:.0f} deg", *["out of reach" if r is None else f"{100 * r:.0f}%" for r in row]]
                for a, row in zip(m["alpha_deg"], m["success_rate"])
            ]
            out.append(Table("Success rate over (alpha, d)", header, rows))
        return out

    def seeds_report(self, config: ScoopConfig, summaries: Mapping[int, Mapping[str, Any]]) -> Sequence[Table | str]:
        """Table II's absolute agreement with the paper, pooled over the seeds."""
        pooled = pooled_sweeps([summaries[s] for s in sorted(summaries)])
        return agreement_table(agreement(pooled), "Table II: absolute agreement with the paper, pooled over the seeds")

    def figures(
        self, config: ScoopConfig, store: RunStore, summary: Mapping[str, Any], options: CampaignOptions
    ) -> Sequence[Path]:
        paths = [report.plot_sweeps(store.root, summary)]
        if "map" in summary:
            paths.append(report.plot_map(store.root, summary))
        return paths
