"""The scoop experiment's calibrated parameters: every default somebody chose, how, and
on which campaign seeds (:mod:`regrasp.core.calibration`). Values are read from
the config's defaults and the settings tables, so that this list cannot drift from them."""

from __future__ import annotations

from regrasp.core.calibration import FIRST_BLOCK, Calibrated
from regrasp.core.control_timing import declared_compute
from regrasp.experiments.scoop.config import TICK_COMPUTE_S, ScoopTrial
from regrasp.experiments.scoop.frozen_plant import FROZEN_PLANT
from regrasp.experiments.scoop.settings import TABLE_I, TABLE_II_THUMB_GAINS

__all__ = ["CALIBRATION", "RUN_SETTINGS"]

_D = ScoopTrial()
#: The plant was tuned while watching the campaign (and its Spearman bench) on seed 0;
#: Tables I and II's thumb gains were found on the trials of calibration campaign seed 0
#: (all 30 of each Table I v-experiment, the first 10 of each Table II one), under the
#: realistic loop.
_WATCHED = (0,)
_GAIN_SEEDS = (0,)

_CAMPAIGN: tuple[Calibrated, ...] = (
    # --- the paper's inputs ----------------------------------------------------------
    Calibrated("trial.alpha_deg", _D.alpha_deg, "deg", "paper", "the paper's default attack angle"),
    Calibrated("trial.d", _D.d, "m", "paper", "the paper's default finger distance"),
    Calibrated(
        "trial.approach_gains", _D.approach_gains, "1/s", "paper", "p-gains (finger, thumb) before the collision"
    ),
    Calibrated(
        "trial.strike_gains",
        _D.strike_gains,
        "1/s",
        "paper",
        "p-gains (finger, thumb) after the collision; Table II runs the thumb's mapped (TABLE_II_THUMB_GAINS)",
    ),
    Calibrated("trial.approach_speed", _D.approach_speed, "m/s", "paper", "the arm's speed at the ground strike"),
    Calibrated("trial.card_mass", _D.card_mass, "kg", "paper", "the paper's card"),
    Calibrated("trial.card_width", _D.card_width, "m", "paper", "the paper's card"),
    Calibrated("trial.card_thickness", _D.card_thickness, "m", "paper", "the paper's card"),
    Calibrated(
        "settings.TABLE_I.v.strike_gains[1]",
        tuple(float(s["strike_gains"][1]) for s in TABLE_I["v"]),
        "1/s",
        "fitted",
        "root-found (brentq) until the mean simulated v_x over the 30 trials of each setting of campaign "
        "seed 0, under the realistic loop, equals the paper's (benches/scoop_trial.py --calibrate I; "
        "re-bisected from (8.6, 22.7, 39.2, 55.9), found under the ideal loop): Table I's v_x is an imposed "
        "input, not a result",
        _GAIN_SEEDS,
        exposed=FIRST_BLOCK,
    ),
    Calibrated(
        "settings.TABLE_II_THUMB_GAINS",
        tuple(TABLE_II_THUMB_GAINS.values()),
        "1/s",
        "fitted",
        "the thumb gains run for the paper's Table II gains (60, 80, 90, 100, 110): root-found until the mean "
        "simulated v_x at alpha 55 deg, d 15 mm over the first 10 trials of each v-experiment of campaign "
        "seed 0 equals the paper's (1.14, 1.40, 1.60, 1.82, 2.03 m/s; benches/scoop_trial.py --calibrate II "
        "--calibration-trials 10); the alpha, d and swivel sweeps and the map run the mapped gain of their "
        "paper's: "
        "Table II's v_x is an imposed input, as the strike speed is what section III-C's energy threshold "
        "is about; at the paper's own gains this plant strikes at 1.69-2.40 m/s",
        _GAIN_SEEDS,
        exposed=FIRST_BLOCK,
        paper_value=(60.0, 80.0, 90.0, 100.0, 110.0),
        paper_source="Table II's thumb gains (run with --table-ii-gains paper)",
    ),
    Calibrated(
        "settings.TABLE_I.alpha.strike_gains[1]",
        float(TABLE_I["alpha"][0]["strike_gains"][1]),
        "1/s",
        "fitted",
        "the slowest v-experiment's gain (first chosen because its v'_x and omega_y matched the paper's "
        "alpha = 55 deg row; follows that gain's re-bisection)",
        _GAIN_SEEDS,
        exposed=FIRST_BLOCK,
    ),
    # --- chosen while watching the simulated scoop ---------------------------------------
    Calibrated(
        "trial.friction_card_tip",
        _D.friction_card_tip,
        "",
        "fitted",
        "changed four times (0.4-0.6, 0.2-0.4, 0.35-0.6, 0.25-0.45), the last so that the v sweep rises",
        _WATCHED,
    ),
    Calibrated("trial.friction_card_table", _D.friction_card_table, "", "fitted", "drawn per trial", _WATCHED),
    Calibrated("trial.friction_tip_table", _D.friction_tip_table, "", "fitted", "drawn per trial", _WATCHED),
    Calibrated(
        "trial.finger_goal_press",
        _D.finger_goal_press,
        "m",
        "fitted",
        "the finger's goal 10 mm into the card (sets the pinch)",
        _WATCHED,
    ),
    Calibrated(
        "trial.thumb_goal_overshoot",
        _D.thumb_goal_overshoot,
        "m",
        "fitted",
        "the thumb's goal past the finger",
        _WATCHED,
    ),
    Calibrated(
        "trial.thumb_goal_lift", _D.thumb_goal_lift, "m", "fitted", "the thumb's goal above the ground", _WATCHED
    ),
    Calibrated(
        "trial.velocity_gain",
        _D.velocity_gain,
        "N m s/rad",
        "fitted",
        "one of the authors' controller values, kept because v_x rises with the thumb gain",
        _WATCHED,
    ),
    Calibrated("trial.torque_limit", _D.torque_limit, "N m", "fitted", "motor torque limit", _WATCHED),
    Calibrated(
        "trial.deviation_threshold",
        _D.deviation_threshold,
        "rad",
        "fitted",
        "encoder deviation meaning a collision",
        _WATCHED,
    ),
    Calibrated("trial.min_lift", _D.min_lift, "m", "fitted", "the judge's least lift of the card", _WATCHED),
    declared_compute(TICK_COMPUTE_S, "benches/impedance.rs: scoop_controller_tick"),
)

#: Defaults that had no declaration before issue 22: each set with the scoop's code, before
#: any run on seeds 100-104, and kept while the campaign ran on seed 0.
_SET_WITH_THE_CODE: tuple[Calibrated, ...] = (
    Calibrated(
        "trial.encoder_bits, trial.encoder_noise_counts, trial.encoder_latency_samples, trial.command_delay_samples",
        (_D.encoder_bits, _D.encoder_noise_counts, _D.encoder_latency_samples, _D.command_delay_samples),
        "bit, counts, periods, periods",
        "physical",
        "the digits' encoders and bus (as the frozen plant's entries without the trial prefix)",
    ),
    Calibrated(
        "trial.card_length, trial.card_offset_x, trial.card_offset_y, trial.card_yaw_deg",
        (_D.card_length, _D.card_offset_x, _D.card_offset_y, _D.card_yaw_deg),
        "m, m, m, deg",
        "physical",
        "a playing card's length and the spread of its placement (assumed)",
    ),
    Calibrated(
        "trial.max_stiffness_rate, trial.approach_height, trial.stop_deceleration, trial.close_time",
        (_D.max_stiffness_rate, _D.approach_height, _D.stop_deceleration, _D.close_time),
        "1/s^2, m, m/s^2, s",
        "fitted",
        "the impedance ramp, the approach's height, the arm's stop and the closing: set with the controller",
        _WATCHED,
    ),
    Calibrated(
        "trial.strike_gap, trial.thumb_proximal_angle_deg, trial.finger_clearance, trial.finger_park_deg",
        (_D.strike_gap, _D.thumb_proximal_angle_deg, _D.finger_clearance, *_D.finger_park_deg),
        "m, deg, m, deg",
        "fitted",
        "the digits' start pose before the strike: set with the plant",
        _WATCHED,
    ),
    Calibrated(
        "trial.effort_threshold, trial.debounce",
        (_D.effort_threshold, _D.debounce),
        "N m, samples",
        "fitted",
        "the collision rule beside the encoder deviation: no effort threshold (inf), 2 samples in a row",
        _WATCHED,
    ),
    Calibrated(
        "trial.lift_speed, trial.lift_acceleration, trial.lift_height, trial.hold_time",
        (_D.lift_speed, _D.lift_acceleration, _D.lift_height, _D.hold_time),
        "m/s, m/s^2, m, s",
        "fitted",
        "success rule: the lift the judge's min_lift is read after, and how long the card must stay held",
        _WATCHED,
    ),
    Calibrated(
        "trial.control_rate",
        _D.control_rate,
        "Hz",
        "physical",
        "an assumed 1 kHz digit controller (the paper gives none)",
    ),
    Calibrated("trial.timestep", _D.timestep, "s", "numerical", "MuJoCo's step: ten per control period"),
    Calibrated("trial.beta_deg", _D.beta_deg, "deg", "physical", "a level table; the tilted settings set their own"),
)

#: Fields that say what to run, not how the digits, the card or the judge behave.
_ROBUSTNESS_FACTOR = (
    "the robustness sweep's factor: the plant alone moves from what the controller is told (1: unchanged)"
)

RUN_SETTINGS: dict[str, str] = {
    "trials": "the paper's 30 trials per setting",
    "map_trials": "trials per cell of the (alpha, d) map (0: no map)",
    "seed": "the campaign's seed (its role: regrasp.core.calibration.seed_role)",
    "table_ii_gains": "Table II at the mapped thumb gains (default) or the paper's own: both reported",
    "trial.tip": "swivel or fixed tips: the paper's two variants, set per setting",
    "trial.single_digit": "the paper's single-digit variant, set per setting",
    "trial.faults.": "no fault by default (docs/faults.md)",
    "trial.control_timing.": "the shared loop rule (control_timing.compute's declaration)",
    "trial.plant.card_thickness_scale": _ROBUSTNESS_FACTOR,
    "trial.plant.card_friction_scale": _ROBUSTNESS_FACTOR,
    "trial.plant.table_friction_scale": _ROBUSTNESS_FACTOR,
}

#: The campaign's, then the frozen plant's (:mod:`.frozen_plant`).
CALIBRATION: tuple[Calibrated, ...] = _CAMPAIGN + FROZEN_PLANT + _SET_WITH_THE_CODE
