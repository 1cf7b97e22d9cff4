"""The validated configuration of the four-finger regrasp experiment ("Regrasping
Control by Multi-fingered Robot Hand").

The TOML file may set any subset::

    repetitions = 10
    [object]
    mass = 0.2182      # kg
    diameter = 0.070   # m
    length = 0.135     # m
    friction = 0.686
    [regrasp]
    t0 = 6.0           # s, start of the shift
    tf = 8.0           # s, end of the shift
    grasp_force = 1.5  # N, h_g (default: from the pipe, see below)

Defaults are the paper's where it gives them (the pipe, the 6-8 s shift, the switch at
7 s, the 20 mm lift, 2 ms control). The grasping force h_g follows from the pipe's mass,
diameter and friction (:mod:`.grasp_force`: the least force that keeps every contact of
the campaign's grasps inside its friction cone, times the margin the paper's 1.5 N has
for its pipe), unless ``regrasp.grasp_force`` fixes it. The sensors' figures and the
randomisation of the campaign are this project's (stated per field). Unknown fields and
values out of range are errors naming the field; ``regrasp.tf <= regrasp.t0``, a
negative grasp force, and a grasp no force can hold (or that the fixed force leaves
outside its cone: the message names the finger, the angle and the friction) are refused
here, before any trial runs.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from regrasp.core.config_errors import StrictModel
from regrasp.core.control_timing import ControlTiming, control_timing_field
from regrasp.experiments.fourfinger.grasp_force import UnholdableGrasp, contact_angles, grasp_force
from regrasp.experiments.fourfinger.transitions import GRASPS, name
from regrasp.faults.spec import Faults, faults_field

__all__ = [
    "FourFingerConfig",
    "FourFingerTrial",
    "Mode",
    "LiftSection",
    "ObjectSection",
    "PlantSection",
    "RandomSection",
    "RegraspSection",
    "SensorSection",
]


#: Virtual compute time of one control tick (s): the criterion median 4.67 us of
#: `fourfinger_tick_shifting`, the slower of its two ticks (benches/fourfinger.rs;
#: `fourfinger_tick_initial` 3.65 us), run once (warm-up 1 s, 3 s of samples) on
#: 2026-12-16 on the project's 2-core x86-64 VM, idle, after the tick's speed-up.
TICK_COMPUTE_S = 4.665e-6


class ObjectSection(StrictModel):
    """The object: the paper's PVC pipe."""

    mass: float = Field(0.2182, gt=0.0, allow_inf_nan=False, description="kg")
    diameter: float = Field(0.070, gt=0.02, lt=0.10, allow_inf_nan=False, description="m")
    length: float = Field(0.135, gt=0.07, le=0.2, allow_inf_nan=False, description="m")
    friction: float = Field(0.686, gt=0.0, le=2.0, allow_inf_nan=False, description="static, finger-object")


class RegraspSection(StrictModel):
    """The regrasp's timing and grasping force."""

    t0: float = Field(6.0, ge=1.0, allow_inf_nan=False, description="s, start of the shift")
    tf: float = Field(8.0, allow_inf_nan=False, description="s, end of the shift")
    grasp_force: float | None = Field(
        None,
        ge=0.0,
        le=10.0,
        allow_inf_nan=False,
        description="N, h_g (default: the law of the pipe's mass, diameter and friction; the paper's pipe: 1.5 N)",
    )
    switch_time: float | None = Field(
        None, description="s, the instantaneous switch (default: the middle of [t0, tf], 7 s for the paper's 6-8 s)"
    )

    @model_validator(mode="after")
    def _shift_increases(self) -> RegraspSection:
        if not self.tf > self.t0:
            raise ValueError(f"regrasp.tf must be > regrasp.t0: got tf = {self.tf} s, t0 = {self.t0} s")
        return self

    @property
    def switch(self) -> float:
        return 0.5 * (self.t0 + self.tf) if self.switch_time is None else self.switch_time


class LiftSection(StrictModel):
    """The lift of section 5.3."""

    height: float = Field(0.020, ge=-0.03, le=0.03, allow_inf_nan=False, description="m, upward")
    start: float = Field(1.0, ge=0.5, allow_inf_nan=False, description="s")
    duration: float = Field(2.0, gt=0.0, allow_inf_nan=False, description="s")
    hold: float = Field(1.0, ge=0.0, allow_inf_nan=False, description="s after the lift ends")


class SensorSection(StrictModel):
    """The sensors as the controller gets them (the paper gives none of these figures)."""

    encoder_counts: int = Field(
        8192 * 80, ge=64, description="counts per joint turn: a 2048-line encoder (x4) behind the 1/80 gear"
    )
    force_resolution: float = Field(0.005, gt=0.0, description="N per count of the F/T converter")
    force_noise: float = Field(0.02, ge=0.0, description="N, standard deviation of each force channel")
    force_range: float = Field(20.0, gt=0.0, description="N, saturation")
    force_latency_ms: float = Field(2.0, ge=0.0, le=20.0, description="ms, sample to visibility")


class RandomSection(StrictModel):
    """The randomisation of the campaign's repetitions (part (c)): each drawn uniformly
    within +- the figure per trial; the lift and the two headline trials use none."""

    mass: float = Field(0.10, ge=0.0, lt=0.5, description="relative error of the pipe's mass")
    friction: float = Field(0.05, ge=0.0, lt=0.5, description="relative error of the friction coefficient")
    contact_height: float = Field(0.003, ge=0.0, le=0.01, description="m, each contact's height")
    contact_azimuth_deg: float = Field(2.0, ge=0.0, le=5.0, description="deg, each contact's azimuth")
    force_noise_scale: tuple[float, float] = Field((0.5, 2.0), description="range of the F/T noise's scale")


class PlantSection(StrictModel):
    """The plant away from what the controller assumes (the robustness sweep): each a
    factor on a nominal figure the controller keeps (the pipe's mass, diameter and
    friction of ``[object]``, the motors' torque per command and their limit); 1 = the
    plant the controller models."""

    mass_scale: float = Field(1.0, gt=0.0, le=10.0, description="the pipe's mass over object.mass")
    diameter_scale: float = Field(1.0, ge=0.6, le=1.4, description="the pipe's diameter over object.diameter")
    friction_scale: float = Field(1.0, gt=0.0, le=3.0, description="the friction over object.friction")
    actuator_scale: float = Field(
        1.0, gt=0.0, le=3.0, description="the motors' torque per commanded torque, and their limit, over nominal"
    )


class FourFingerConfig(StrictModel):
    """``regrasp run fourfinger``: the lift, the two headline regrasps and the campaign."""

    seed: int = Field(0, ge=0, description="campaign seed")
    repetitions: int = Field(
        10, ge=0, le=1000, description="randomised trials per transition and mode (10: about 3 minutes on 2 cores)"
    )
    object: ObjectSection = ObjectSection()
    regrasp: RegraspSection = RegraspSection()
    lift: LiftSection = LiftSection()
    sensors: SensorSection = SensorSection()
    random: RandomSection = RandomSection()
    plant: PlantSection = PlantSection()
    vibration_window: float = Field(
        3.0,
        gt=0.0,
        le=5.0,
        description="s: the vibration RMS's window from the start of each transition (the switch, or t0), the same "
        "length in both modes; at least tf - t0, so that it covers the whole shift",
    )
    release_time: float = Field(0.5, gt=0.0, lt=1.0, description="s: the fixture lets go of the pipe")
    control_timing: ControlTiming = control_timing_field(TICK_COMPUTE_S)
    faults: Faults = faults_field()

    @model_validator(mode="after")
    def _no_camera_faults(self) -> FourFingerConfig:
        if self.faults.camera:
            raise ValueError(
                "faults.camera: the four-finger hand has no camera (its controller reads encoders and F/T)"
            )
        return self

    @model_validator(mode="after")
    def _window_covers_the_shift(self) -> FourFingerConfig:
        shift = self.regrasp.tf - self.regrasp.t0
        if self.vibration_window < shift:
            raise ValueError(
                f"vibration_window = {self.vibration_window} s must cover the whole shift, "
                f"regrasp.tf - regrasp.t0 = {shift} s"
            )
        return self

    @model_validator(mode="after")
    def _grasps_hold(self) -> FourFingerConfig:
        """Refuses a pipe no grasping force holds, or one the fixed force does not."""
        o = self.object
        try:
            h = self.grasp_force
        except UnholdableGrasp as e:
            raise ValueError(f"object: {e}") from None
        for fingers in GRASPS:
            angles = contact_angles(fingers, o.mass, o.diameter, h)
            k = max(range(3), key=lambda i: angles[i])
            if angles[k] > math.atan(o.friction):
                raise ValueError(
                    f"regrasp.grasp_force = {h} N leaves the grasp {{{name(fingers, ',')}}} outside its friction "
                    f"cone: finger {fingers[k] + 1}'s force is at {angles[k]:.4f} rad from the contact normal, "
                    f"above atan(mu) = {math.atan(o.friction):.4f} rad (object.friction = {o.friction:g}); "
                    "leave it unset for the force the pipe needs"
                )
        return self

    @property
    def grasp_force(self) -> float:
        """h_g (N): ``regrasp.grasp_force`` if set, else the law's (:mod:`.grasp_force`)."""
        if self.regrasp.grasp_force is not None:
            return self.regrasp.grasp_force
        o = self.object
        return grasp_force(GRASPS, o.mass, o.diameter, o.friction)


Mode = Literal["hold", "instantaneous", "smooth"]


class FourFingerTrial(StrictModel):
    """One trial: the lift (``mode="hold"``) or a regrasp from ``initial`` to ``final``
    fingers (0-based, thumb first), with or without the campaign's randomisation, under
    ``control_timing`` and ``faults`` (:meth:`of`: the campaign config's)."""

    config: FourFingerConfig
    mode: Mode
    initial: tuple[int, int, int] = (0, 1, 3)
    final: tuple[int, int, int] = (0, 1, 2)
    randomise: bool = False
    control_timing: ControlTiming
    faults: Faults

    @classmethod
    def of(
        cls,
        config: FourFingerConfig,
        mode: Mode,
        initial: tuple[int, int, int] = (0, 1, 3),
        final: tuple[int, int, int] = (0, 1, 2),
        randomise: bool = False,
    ) -> FourFingerTrial:
        """The trial of ``config`` (its control timing and faults) in ``mode``."""
        return cls(
            config=config,
            mode=mode,
            initial=initial,
            final=final,
            randomise=randomise,
            control_timing=config.control_timing,
            faults=config.faults,
        )

    @property
    def lift(self) -> bool:
        return self.mode == "hold"

    @property
    def switch_end(self) -> float:
        """When the final grasp alone holds (s)."""
        r = self.config.regrasp
        return r.switch if self.mode == "instantaneous" else r.tf

    @property
    def transition_start(self) -> float:
        """When the transition starts (s): the switch, or t0; the vibration window's start."""
        r = self.config.regrasp
        return r.switch if self.mode == "instantaneous" else r.t0

    @property
    def duration(self) -> float:
        """The trial's length (s): the lift's, or (both modes alike) until the later
        transition's vibration window has ended."""
        c = self.config
        if self.lift:
            return c.lift.start + c.lift.duration + c.lift.hold
        return max(c.regrasp.t0, c.regrasp.switch) + c.vibration_window + 0.2
