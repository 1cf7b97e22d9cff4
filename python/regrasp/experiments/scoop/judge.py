"""The judge of a scoop: success and measurements from the plant's ground truth alone.

It never sees the controller (nor its collision flag or phase). Each control tick it observes the plant; at the end it
gives the verdict: success means the card is held off the table in a pinch: at the end
its lowest corner is at least ``min_lift`` above the table, and over the last
``HOLD_WINDOW`` seconds it never touched the table, both digits (fingertip or the distal
link carrying it) pressed on it in at least half of the ticks (contacts flicker while
a pinched card swings), and it moved with the gripper (its centre stayed within
``HOLD_DRIFT`` of where it was relative to the carriage). A card lying loose on a digit,
or sliding out, does not count.

It also measures what the paper's motion capture measured (Table I): the thumb's speed
``vx`` toward the card at the first thumb-card contact, and, averaged over a short
window after it, the card's velocity relative to the thumb ``vx_after`` and its angular
velocity ``omega_y``, both in the paper's frame of Fig. 2 (x from the card toward the
thumb, y = -world y), so that positive ``vx_after`` and negative ``omega_y`` are what
section III-A predicts.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from regrasp.core.trial import Scalar
from regrasp.core.verdict import Verdict
from regrasp.plants.scoop_gripper import ScoopGripperPlant

__all__ = ["HOLD_DRIFT", "HOLD_WINDOW", "WINDOW", "ScoopJudge"]

#: Window after the first thumb-card contact over which the post-strike twist is
#: averaged (s): long enough to smooth the contact's chatter, short enough to precede the
#: caging by the finger.
WINDOW = (0.001, 0.006)
#: The final stretch of the trial over which the pinch must hold (s).
HOLD_WINDOW = 0.04
#: How far the card may move relative to the carriage over the hold window (m).
HOLD_DRIFT = 0.005
_TOUCH = frozenset({"card", "thumb"})
_PINCH = (frozenset({"card", "thumb"}), frozenset({"card", "finger"}))
_ON_TABLE = frozenset({"card", "table"})
#: A digit on the table: the ground strike the gripper is slammed into.
_GROUND_STRIKE = (frozenset({"thumb", "table"}), frozenset({"finger", "table"}))


class ScoopJudge:
    """Observes one trial of a :class:`ScoopGripperPlant` and judges it."""

    def __init__(self, plant: ScoopGripperPlant, min_lift: float, tick: float) -> None:
        self.plant = plant
        self.min_lift = min_lift
        self._recent: deque[tuple[bool, bool, np.ndarray]] = deque(maxlen=max(1, round(HOLD_WINDOW / tick)))
        self._strike_t: float | None = None
        self._vx = math.nan
        self._prev_thumb_vx = 0.0
        self._prev_card_vx = 0.0
        self._window: list[tuple[float, float, float, float]] = []
        self.max_lift = 0.0
        self.max_tilt = 0.0
        self.max_penetration = 0.0
        self.max_thumb_reach = -math.inf
        self.ground_strike = False

    @property
    def awaiting_strike(self) -> bool:
        """Whether the thumb has yet to touch the card: until it does, the trial should
        call :meth:`watch_step` after every physics step, since the strike's impulse is
        over within a control tick."""
        return self._strike_t is None

    def watch_step(self) -> None:
        """Check, after one physics step, whether the thumb has just touched the card;
        if so, record the time and the thumb's speed toward the (resting) card at the
        step before."""
        p = self.plant
        thumb_vx = float(p.tip_velocity("thumb")[0])
        card_vx = float(p.card_velocity()[0][0])
        contacts = p.contacts()
        self.ground_strike = self.ground_strike or any(pair in contacts for pair in _GROUND_STRIKE)
        if self._strike_t is None and _TOUCH in contacts:
            self._strike_t = p.time
            self._vx = self._prev_thumb_vx - self._prev_card_vx
        self._prev_thumb_vx, self._prev_card_vx = thumb_vx, card_vx

    def observe(self) -> None:
        """Record the plant's state after one control tick."""
        p = self.plant
        t = p.time
        contacts = p.contacts()
        thumb_v = p.tip_velocity("thumb")
        card_v, card_w = p.card_velocity()
        self.ground_strike = self.ground_strike or any(pair in contacts for pair in _GROUND_STRIKE)
        self._recent.append(
            (
                all(pair in contacts for pair in _PINCH),
                _ON_TABLE in contacts,
                p.card_position() - np.array([0.0, 0.0, p.carriage_height()]),
            )
        )
        if self._strike_t is None and _TOUCH in contacts:
            self._strike_t = t
            self._vx = self._prev_thumb_vx - self._prev_card_vx
        if self._strike_t is not None and WINDOW[0] <= t - self._strike_t <= WINDOW[1]:
            self._window.append((thumb_v[0] - card_v[0], -card_w[1], card_v[2], card_w[1]))
        self._prev_thumb_vx, self._prev_card_vx = float(thumb_v[0]), float(card_v[0])
        corners = p.height_above_table(p.card_corners())
        self.max_lift = max(self.max_lift, float(corners.min()))
        self.max_tilt = max(self.max_tilt, p.card_tilt())
        self.max_penetration = max(self.max_penetration, p.card_penetration())
        if self._strike_t is not None:
            # How far the thumb tip got past the card's near edge, along the card.
            r = p.card_rotation()
            near_edge = p.card_position() - r[:, 0] * p.params.card_width / 2
            self.max_thumb_reach = max(self.max_thumb_reach, float((p.tip_position("thumb") - near_edge) @ r[:, 0]))

    def verdict(self) -> Verdict:
        """Success and failure class from what the judge observed. ``no_collision``: no
        digit ever touched the table (the ground strike did not happen) and the thumb
        never touched the card: ground truth from the plant's contacts, not the
        controller's collision detection (which the trial records beside the verdict)."""
        p = self.plant
        lowest = float(p.height_above_table(p.card_corners()).min())
        pinched_ticks = [pinched for pinched, _, _ in self._recent]
        pinched = 2 * sum(pinched_ticks) >= len(pinched_ticks) > 0
        touched_table = any(on_table for _, on_table, _ in self._recent)
        offsets = np.array([offset for _, _, offset in self._recent])
        drift = float(np.linalg.norm(offsets - offsets[-1], axis=1).max()) if len(offsets) else math.inf
        if not self.ground_strike and self._strike_t is None:
            failure: str | None = "no_collision"
        elif self.max_lift < 2 * p.params.card_thickness:
            failure = "pushed"  # never got under the card
        elif touched_table:
            failure = "dropped" if lowest < self.min_lift else "touching_table"
        elif lowest < self.min_lift:
            failure = "not_lifted"
        elif not pinched:
            failure = "not_pinched"
        elif drift > HOLD_DRIFT:
            failure = "slipping"
        else:
            failure = None
        metrics: dict[str, Scalar] = {
            "card_lowest_final": lowest,
            "card_max_lift": self.max_lift,
            "card_max_tilt_deg": math.degrees(self.max_tilt),
            "card_max_penetration": self.max_penetration,
            "thumb_reach": self.max_thumb_reach if self._strike_t is not None else math.nan,
            "pinched": pinched,
            "hold_drift": drift,
            "strike_time": self._strike_t if self._strike_t is not None else math.nan,
            "vx": self._vx,
            **self._twist(),
        }
        return Verdict(success=failure is None, failure=failure, measured=metrics)

    def _twist(self) -> dict[str, float]:
        if not self._window:
            nan = math.nan
            return {"vx_after": nan, "omega_y_deg_s": nan, "vz_after": nan, "omega_world_y": nan}
        w = np.array(self._window)
        return {
            "vx_after": float(w[:, 0].mean()),
            "omega_y_deg_s": math.degrees(float(w[:, 1].mean())),
            "vz_after": float(w[:, 2].mean()),
            "omega_world_y": float(w[:, 3].mean()),
        }
