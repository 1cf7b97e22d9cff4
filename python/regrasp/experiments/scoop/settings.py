"""The settings of the scooping paper's experiments, as data, with the paper's results beside them.

Each setting is a dict of :class:`ScoopTrial` fields plus the paper's figures under
keys starting with ``paper_``; :func:`config_for` turns one into a config. Angles in
degrees, lengths in metres, speeds in m/s, gains as the paper's (finger, thumb) p-gains.

Where the paper leaves a parameter unstated this module chooses, and says so:

* Table I's v-experiments vary v_x "by adjusting the motion controller's gain values"
  without giving them; the thumb gains here are the ones that give this plant the
  paper's v_x under the realistic loop (the mean over the 30 trials of each setting of
  calibration campaign seed 0, found with ``benches/scoop_trial.py --calibrate I``), the
  finger parked. The slowest, 0.36 m/s, needs a strike gain (8.3) below the approach
  gain (20).
* Table I's alpha-experiments keep the gains unchanged without saying at what v_x; their
  v'_x and omega_y at alpha = 55 deg (0.056 m/s, -76 deg/s) are those of the slowest
  v-experiment (0.067, -64 at v_x = 0.36 m/s), so they are run at that setting's gain.
* Table II gives the thumb's gains and, in its v-experiments (alpha 55 deg, d 15 mm),
  the v_x each gain gave on the authors' gripper: 1.14, 1.40, 1.60, 1.82 and 2.03 m/s at
  60, 80, 90, 100 and 110. At those gains this plant strikes faster (1.69 to 2.40 m/s,
  the strike energy 27 to 55 mJ against the paper's 12 to 39), which puts every
  setting of the alpha and d sweeps at d <= 15 mm far above the energy threshold of
  section III-C and the v sweep past its knee from its second setting. The strike
  speed is what the paper's model is about (eq. 2: the strike's kinetic energy against
  E_cage + E_loss), the gain is only how the authors got it, so every Table II thumb
  gain g is replaced by the gain that gives this plant, at alpha 55 deg and d 15 mm, the
  v_x the paper measured at g (:data:`TABLE_II_THUMB_GAINS`, the mean over the first 10
  of the 30 trials of each v-experiment of calibration seed 0, ``benches/scoop_trial.py
  --calibrate II --calibration-trials 10``); the paper's gains are kept beside them
  (``paper_strike_gains``). The swivel rows run the mapped gain of their 60.
  The finger's gains (its stiffness, which sets E_cage) stay the paper's.
* Table II's swivel experiments do not state alpha and d; "other conditions remain the
  same" is read as the best setting of the other sweeps, alpha = 40 deg, d = 5 mm.
"""

from __future__ import annotations

from typing import Any

from regrasp.experiments.scoop.trial_config import ScoopTrial

__all__ = ["TABLE_I", "TABLE_II", "TABLE_II_THUMB_GAINS", "config_for", "paper_figures"]

Setting = dict[str, Any]

TABLE_I: dict[str, list[Setting]] = {
    # v_x (m/s) against v'_x (m/s) and omega_y (deg/s); alpha 55 deg by default.
    "v": [
        {
            "single_digit": True,
            "strike_gains": (50.0, g),
            "paper_vx": vx,
            "paper_vx_after": va,
            "paper_omega_y_deg_s": w,
        }
        for g, vx, va, w in (
            (8.3, 0.36, 0.067, -64.0),
            (20.9, 0.79, 0.302, -314.0),
            (34.4, 1.18, 0.396, -524.0),
            (49.3, 1.51, 0.625, -969.0),
        )
    ],
    # alpha (deg) against v'_x and omega_y, gains unchanged.
    "alpha": [
        {
            "single_digit": True,
            "alpha_deg": a,
            "strike_gains": (50.0, 8.3),
            "paper_vx_after": va,
            "paper_omega_y_deg_s": w,
        }
        for a, va, w in ((40.0, 0.190, -120.0), (55.0, 0.056, -76.0), (70.0, 0.013, -8.0))
    ],
}

#: The paper's thumb gain after the collision (Table II) -> the thumb gain that gives this
#: plant the v_x the paper measured at it (alpha 55 deg, d 15 mm; calibration seed 0).
TABLE_II_THUMB_GAINS: dict[float, float] = {60.0: 31.2, 80.0: 45.6, 90.0: 55.6, 100.0: 66.1, 110.0: 85.7}
#: The paper's v_x at each of its Table II thumb gains (the v-experiments).
_PAPER_VX = {60.0: 1.14, 80.0: 1.40, 90.0: 1.60, 100.0: 1.82, 110.0: 2.03}


def _gains(finger: float, thumb: float) -> Setting:
    """A Table II setting's gains: the paper's, and the ones run (the thumb's mapped)."""
    return {"strike_gains": (finger, TABLE_II_THUMB_GAINS[thumb]), "paper_strike_gains": (finger, thumb)}


TABLE_II: dict[str, list[Setting]] = {
    "alpha": [
        {"alpha_deg": a, "d": 0.015, **_gains(50.0, 100.0), "paper_successes": s, "paper_trials": 30}
        for a, s in ((40.0, 30), (50.0, 25), (55.0, 11), (60.0, 3), (70.0, 1))
    ],
    "d": [
        {"alpha_deg": 55.0, "d": d, **_gains(50.0, 100.0), "paper_successes": s, "paper_trials": 30}
        for d, s in ((0.005, 30), (0.010, 23), (0.015, 11), (0.020, 0), (0.028, 0))
    ],
    "v": [
        {
            "alpha_deg": 55.0,
            "d": 0.015,
            **_gains(50.0, g),
            "paper_vx": _PAPER_VX[g],
            "paper_successes": s,
            "paper_trials": 30,
        }
        for g, s in ((60.0, 0), (80.0, 1), (90.0, 8), (100.0, 11), (110.0, 22))
    ],
    "swivel": [
        {
            "alpha_deg": 40.0,
            "d": 0.005,
            "beta_deg": b,
            "tip": tip,
            **_gains(40.0, 60.0),
            "paper_successes": s,
            "paper_trials": 30,
        }
        for b, tip, s in ((15.0, "swivel", 29), (15.0, "fixed", 3), (25.0, "swivel", 28), (25.0, "fixed", 0))
    ],
}


def config_for(setting: Setting, base: ScoopTrial | None = None) -> ScoopTrial:
    """The config of `setting` (its ``paper_*`` keys dropped) on top of `base`."""
    fields = {k: v for k, v in setting.items() if not k.startswith("paper_")}
    base_fields = base.model_dump() if base is not None else {}
    return ScoopTrial(**{**base_fields, **fields})


def paper_figures(setting: Setting) -> dict[str, Any]:
    """The paper's results recorded with `setting` (keys without the ``paper_`` prefix)."""
    return {k.removeprefix("paper_"): v for k, v in setting.items() if k.startswith("paper_")}
