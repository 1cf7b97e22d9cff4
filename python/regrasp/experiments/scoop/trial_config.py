"""The validated configuration of one scoop trial.

Defaults come from the scooping paper,
"High-Speed Scooping through Dynamic Manipulation: Model and Practice" (Cha, Lee and Seo), where it gives them (alpha = 55 deg, d = 15 mm, gains
(20, 20) before and (50, 100) after collision, the arm at 0.38 m/s, a 19 g card 57 mm
wide and 0.76 mm thick). The rest is this project's, and some of it was chosen while
building the plant, by watching what the simulated scoop does:

* the velocity gain, 0.15 N m/(turn/s) (one of the values the authors' published
  controller uses), because with it the strike speed rises with the thumb's p-gain
  (under the realistic loop about 2.3 m/s at gain 100 against the paper's 1.82, so the
  campaign runs Table II at thumb gains mapped to the paper's v_x:
  :data:`regrasp.experiments.scoop.settings.TABLE_II_THUMB_GAINS`);
* the friction ranges, drawn per trial: card-table 0.3-0.5, card-tip 0.25-0.45 (the
  plant's most sensitive parameter: at 0.15 the thumb slides under the card at
  alpha = 60 deg, at 0.55 it pushes it at 55 deg), tip-table 0.25-0.35;
* the goal offsets (thumb 4 mm past the finger and 6 mm above the ground, finger
  10 mm into the card), which set the pinch;
* the torque limit, 1.5 N m, the joint stops and the digit geometry (which fix the
  reachable attack angles at about 37-90 deg: the paper's practical minimum was 40).

These put the plant's transitions near the paper's settings; they are not fitted to
Table II's counts. Angles are in degrees (as in the paper's tables), everything else in
SI units. Unknown fields are errors; so are values out of range, each naming the field
and the allowed range, and an attack angle or finger distance the gripper cannot reach
(the range it can reach is in the message).
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from regrasp import _native
from regrasp.core.config_errors import StrictModel
from regrasp.core.control_timing import ControlTiming, control_timing_field
from regrasp.faults.spec import Faults, faults_field

__all__ = ["TICK_COMPUTE_S", "FrictionRange", "PlantSection", "ScoopTrial", "reasons"]

NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Coefficient = Annotated[float, Field(ge=0.0, le=2.0, allow_inf_nan=False)]
FrictionRange = tuple[Coefficient, Coefficient]


#: Virtual compute time of one control tick (s): the criterion median 408 ns of
#: `scoop_controller_tick` (benches/impedance.rs), run once (warm-up 1 s, 3 s of
#: samples) on 2026-12-16 on the project's shared 2-core x86-64 VM.
TICK_COMPUTE_S = 4.08e-7


class PlantSection(StrictModel):
    """The plant away from the configured card and table (the robustness sweep): a
    factor on the card's thickness (the plan keeps ``card_thickness``) and on each
    trial's drawn frictions, card-tip (the card's) and card-table and tip-table (the
    table's), which the controller models none of. 1 = as configured and drawn."""

    card_thickness_scale: float = Field(
        1.0, gt=0.0, le=5.0, description="the simulated card's thickness over card_thickness (which the plan uses)"
    )
    card_friction_scale: float = Field(1.0, gt=0.0, le=3.0, description="card-tip friction over its draw")
    table_friction_scale: float = Field(1.0, gt=0.0, le=3.0, description="card-table and tip-table over their draws")


class ScoopTrial(StrictModel):
    """One scoop trial: the task, the gripper's controller, the plant and the sensors.
    Unknown fields are errors and values are immutable (``StrictModel``)."""

    # --- the task (Table II's parameters) ---------------------------------------
    alpha_deg: float = Field(55.0, gt=0.0, lt=90.0, description="thumb's attack angle at touchdown (deg)")
    d: float = Field(0.015, ge=0.0, lt=0.057, description="finger contact's distance from the card's far edge (m)")
    beta_deg: float = Field(0.0, ge=0.0, lt=45.0, description="table tilt about the strike direction (deg)")
    tip: Literal["swivel", "fixed"] = "swivel"
    single_digit: bool = Field(False, description="only the thumb strikes (Table I)")
    # --- gains: the paper's p-gains (finger, thumb), 1/s, of a position-velocity cascade
    approach_gains: tuple[NonNegative, NonNegative] = (20.0, 20.0)
    strike_gains: tuple[NonNegative, NonNegative] = (50.0, 100.0)
    velocity_gain: Positive = Field(0.15 / (2 * math.pi), description="N m s/rad, all motors")
    torque_limit: Positive = Field(1.5, description="motor torque limit (N m)")
    max_stiffness_rate: Positive = Field(2000.0, description="bound on dK/dt (N m/rad per s)")
    # --- the arm ------------------------------------------------------------------
    approach_speed: Positive = Field(0.38, description="arm speed at the ground strike (m/s)")
    approach_height: Positive = Field(0.002, description="thumb tip's height above the table at the start (m)")
    stop_deceleration: Positive = 100.0
    close_time: NonNegative = 0.15
    lift_speed: Positive = 0.4
    lift_acceleration: Positive = 8.0
    lift_height: NonNegative = 0.08
    hold_time: NonNegative = 0.05
    # --- the gripper's pose over the card and its goal ------------------------------
    strike_gap: NonNegative = Field(0.005, description="thumb tip to card edge at touchdown (m)")
    thumb_proximal_angle_deg: float = Field(115.0, ge=0.0, le=180.0)
    finger_clearance: NonNegative = 0.0003
    thumb_goal_overshoot: float = Field(0.004, ge=-0.02, le=0.03, allow_inf_nan=False)
    thumb_goal_lift: float = Field(0.006, ge=-0.01, le=0.02, allow_inf_nan=False)
    finger_goal_press: float = Field(0.010, ge=-0.01, le=0.02, allow_inf_nan=False)
    finger_park_deg: tuple[float, float] = (40.0, 150.0)
    # --- collision detection ----------------------------------------------------------
    deviation_threshold: Positive = Field(0.015, description="encoder deviation meaning contact (rad)")
    effort_threshold: float = Field(math.inf, gt=0.0, description="effort change meaning contact (N m); inf: off")
    debounce: int = Field(2, ge=1, le=20)
    # --- the card and the randomisation (uniform, +- half-widths) ----------------------
    card_width: Positive = 0.057
    card_length: Positive = 0.086
    card_thickness: Positive = 0.00076
    card_mass: Positive = 0.019
    card_offset_x: NonNegative = Field(0.0015, description="+- m along the strike")
    card_offset_y: NonNegative = Field(0.005, description="+- m across")
    card_yaw_deg: NonNegative = Field(3.0, le=30.0, description="+- deg")
    friction_card_table: FrictionRange = (0.3, 0.5)
    friction_card_tip: FrictionRange = (0.25, 0.45)
    friction_tip_table: FrictionRange = (0.25, 0.35)
    plant: PlantSection = Field(default_factory=PlantSection)
    # --- sensors and simulation ----------------------------------------------------
    control_rate: float = Field(1000.0, ge=100.0, le=10000.0, description="encoder and control rate (Hz)")
    encoder_bits: int = Field(
        14, ge=8, le=24, description="counts per motor turn, as a power of 2 (14: 0.38 mrad, a magnetic encoder's)"
    )
    encoder_noise_counts: NonNegative = Field(1.0, description="count jitter (counts; 0: ideal)")
    encoder_latency_samples: int = Field(
        1,
        ge=0,
        le=10,
        description="control periods between sampling and reading (1: the previous bus cycle's reading; 0: ideal)",
    )
    command_delay_samples: int = Field(
        1,
        ge=0,
        le=10,
        description=(
            "control periods between computing the torques and arm reference and their acting (1: written at "
            "the next bus cycle, regrasp.experiments.actuation; 0: ideal, at the instant of the measurement)"
        ),
    )
    timestep: float = Field(1e-4, gt=0.0, le=5e-4, description="physics step (s)")
    # --- the judge --------------------------------------------------------------------
    min_lift: Positive = Field(0.01, description="card's lowest point above the table for success (m)")
    control_timing: ControlTiming = control_timing_field(TICK_COMPUTE_S)
    faults: Faults = faults_field()

    @model_validator(mode="after")
    def _check(self) -> ScoopTrial:
        if self.d >= self.card_width:
            raise ValueError(f"d must be in [0, card_width = {self.card_width}) m, got {self.d}")
        for name in ("friction_card_table", "friction_card_tip", "friction_tip_table"):
            lo, hi = getattr(self, name)
            if lo > hi:
                raise ValueError(f"{name} must be (low, high) with low <= high, got ({lo}, {hi})")
        steps = 1.0 / (self.control_rate * self.timestep)
        if abs(steps - round(steps)) > 1e-9:
            raise ValueError(
                f"control_rate = {self.control_rate} Hz must make a whole number of timesteps "
                f"({self.timestep} s) per tick, got {steps:.4f}"
            )
        try:
            _native.ScoopPlan(self.native_plan_kwargs())  # type: ignore[arg-type]
        except _native.UnreachableTask as err:
            raise ValueError(_unreachable_message(err, self)) from None
        return self

    def native_plan_kwargs(self) -> dict[str, Any]:
        """The config mapping of :class:`regrasp._native.ScoopPlan` (SI units, radians)."""
        from regrasp.plants.scoop_gripper import ScoopGripperModel

        g = ScoopGripperModel()
        return dict(
            thumb=dict(base_x=-g.base_separation / 2, base_z=0.0, link=g.link, tip_length=g.tip_length),
            finger=dict(base_x=g.base_separation / 2, base_z=0.0, link=g.link, tip_length=g.tip_length),
            card_width=self.card_width,
            card_thickness=self.card_thickness,
            alpha=math.radians(self.alpha_deg),
            d=self.d,
            strike_gap=self.strike_gap,
            thumb_proximal_angle=math.radians(self.thumb_proximal_angle_deg),
            finger_clearance=self.finger_clearance,
            thumb_goal_overshoot=self.thumb_goal_overshoot,
            thumb_goal_lift=self.thumb_goal_lift,
            finger_goal_press=self.finger_goal_press,
            single_digit=self.single_digit,
            finger_park=[math.radians(a) for a in self.finger_park_deg],
            velocity_gain=self.velocity_gain,
            approach_gains=dict(finger=self.approach_gains[0], thumb=self.approach_gains[1]),
            strike_gains=dict(finger=self.strike_gains[0], thumb=self.strike_gains[1]),
            torque_limit=self.torque_limit,
            max_stiffness_rate=self.max_stiffness_rate,
            deviation_threshold=self.deviation_threshold,
            effort_threshold=self.effort_threshold,
            debounce=self.debounce,
            approach_speed=self.approach_speed,
            stop_deceleration=self.stop_deceleration,
            close_time=self.close_time,
            lift_speed=self.lift_speed,
            lift_acceleration=self.lift_acceleration,
            lift_height=self.lift_height,
            hold_time=self.hold_time,
        )

    @property
    def plan(self) -> _native.ScoopPlan:
        """The controller's plan for this configuration (valid: checked at validation)."""
        return _native.ScoopPlan(self.native_plan_kwargs())  # type: ignore[arg-type]

    def alpha_range_deg(self) -> tuple[float, float]:
        """The attack angles (deg) the gripper can reach with the other fields fixed."""
        lo, hi = self.plan.alpha_range()
        return math.degrees(lo), math.degrees(hi)

    def d_range(self) -> tuple[float, float]:
        """The finger distances (m) the gripper can reach with the other fields fixed."""
        return self.plan.d_range()


def reasons(error: Any) -> str:
    """A config's validation errors on one line: field and message."""
    return "; ".join(
        ".".join(map(str, x["loc"])) + ": " * bool(x["loc"]) + x["msg"].removeprefix("Value error, ")
        for x in error.errors()
    )


def _unreachable_message(err: _native.UnreachableTask, config: ScoopTrial) -> str:
    """The native error restated with this config's field names and units."""
    message, name, _value, lo, hi = err.args
    why = message[message.rfind("(") :]
    if name == "alpha":
        return (
            f"alpha_deg = {config.alpha_deg:g} is outside the attack angles the gripper can reach with "
            f"d = {config.d:g} m: [{math.degrees(lo):.2f}, {math.degrees(hi):.2f}] deg {why}"
        )
    return (
        f"d = {config.d:g} m is outside the finger distances the gripper can reach with "
        f"alpha_deg = {config.alpha_deg:g}: [{lo:.4f}, {hi:.4f}] m {why}"
    )
