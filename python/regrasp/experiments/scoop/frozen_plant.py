"""The scoop plant, frozen before evaluation: every plant parameter that was chosen while
building or tuning the plant, declared with its value and how it was chosen.

Re-frozen once, deliberately: the strike gains of Table I (re-found under the realistic
loop) and of Table II (the paper's v_x imposed instead of its gains), both on
calibration campaign seed 0, before Table II was evaluated again on seeds 100-104.

Table II's trends are evaluated on seeds 100 and on with exactly these values; a test
(``tests/campaign/test_realistic_sensing.py``) fails when a default of :class:`ScoopTrial` moves
away from them, so that a change of the plant is a visible change of this declaration,
not a quiet retune. The sensitivity of the trends to the most sensitive ones (the card-tip
friction range, the finger's press depth) is measured, not tuned: see
:mod:`regrasp.experiments.scoop.sensitivity`.
"""

from __future__ import annotations

from regrasp.core.calibration import FIRST_BLOCK, Calibrated

__all__ = ["FROZEN_PLANT", "frozen_values"]

_FIT = (0, 1, 2, 3)  # the campaign seeds the plant was built and its ranges chosen on
_CALIBRATION_SEED = (0,)  # the campaign seed the strike gains were found on (the 30 trials of each setting)

FROZEN_PLANT: tuple[Calibrated, ...] = (
    Calibrated(
        "friction_card_tip",
        (0.25, 0.45),
        "",
        "fitted",
        "card-tip friction range, drawn per trial: changed four times while watching Table II on seed 0",
        _FIT,
    ),
    Calibrated("friction_card_table", (0.3, 0.5), "", "fitted", "card-table friction range, drawn per trial", _FIT),
    Calibrated("friction_tip_table", (0.25, 0.35), "", "fitted", "tip-table friction range, drawn per trial", _FIT),
    Calibrated(
        "velocity_gain",
        0.15 / (2 * 3.141592653589793),
        "N m s/rad",
        "fitted",
        "one of the published controller's values, kept because the strike speed then rises with the gain",
        _FIT,
    ),
    Calibrated("thumb_goal_overshoot", 0.004, "m", "fitted", "thumb goal past the finger: sets the pinch", _FIT),
    Calibrated("thumb_goal_lift", 0.006, "m", "fitted", "thumb goal above the ground: sets the pinch", _FIT),
    Calibrated("finger_goal_press", 0.010, "m", "fitted", "finger goal into the card: sets the pinch", _FIT),
    Calibrated("torque_limit", 1.5, "N m", "fitted", "motor torque limit of the direct-drive digits", _FIT),
    Calibrated("card_width", 0.057, "m", "paper", "the paper's card"),
    Calibrated("card_thickness", 0.00076, "m", "paper", "the paper's card"),
    Calibrated("card_mass", 0.019, "kg", "paper", "the paper's card"),
    Calibrated("approach_speed", 0.38, "m/s", "paper", "the arm's speed at the ground strike"),
    Calibrated("encoder_bits", 14, "bit", "physical", "a magnetic motor encoder's resolution (0.38 mrad a count)"),
    Calibrated("encoder_noise_counts", 1.0, "counts", "physical", "count jitter"),
    Calibrated(
        "encoder_latency_samples", 1, "control periods", "physical", "the reading of the previous bus cycle (1 ms)"
    ),
    Calibrated(
        "command_delay_samples", 1, "control periods", "physical", "torques written at the next bus cycle (1 ms)"
    ),
    Calibrated(
        "TABLE_I.v.strike_gains",
        (8.3, 20.9, 34.4, 49.3),
        "1/s",
        "fitted",
        "Table I's thumb strike gains, root-found until the simulated v_x equals the paper's under the "
        "realistic loop: v_x is an imposed input, not a result (only v'_x and omega_y are compared). "
        "Re-frozen (was (8.6, 22.7, 39.2, 55.9), bisected under the ideal loop on trial seeds 0-3)",
        _CALIBRATION_SEED,
        exposed=FIRST_BLOCK,
    ),
    Calibrated(
        "TABLE_II.thumb_gains",
        (31.2, 45.6, 55.6, 66.1, 85.7),
        "1/s",
        "fitted",
        "Table II's thumb gains run for the paper's 60, 80, 90, 100, 110, root-found until the simulated v_x at "
        "alpha 55 deg, d 15 mm equals the paper's 1.14, 1.40, 1.60, 1.82, 2.03 m/s under the realistic loop. "
        "Re-frozen (was the paper's gains themselves, at which this plant strikes at 1.69-2.40 m/s)",
        _CALIBRATION_SEED,
        exposed=FIRST_BLOCK,
    ),
)


def frozen_values() -> dict[str, object]:
    """The frozen values by config field (the plant's, not Tables I and II's gains)."""
    return {p.name: p.value for p in FROZEN_PLANT if "." not in p.name}
