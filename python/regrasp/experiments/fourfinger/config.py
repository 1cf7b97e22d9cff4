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
    grasp_force = 1.5  # N, h_g

Defaults are the paper's where it gives them (the pipe, h_g, the 6-8 s shift, the switch
at 7 s, the 20 mm lift, 2 ms control). The sensors' figures and the randomisation of the
campaign are this project's (stated per field). Unknown fields and values out of range
are errors naming the field; ``regrasp.tf <= regrasp.t0`` and a negative grasp force are
refused here, before any trial runs.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from regrasp.core.config_errors import StrictModel
from regrasp.core.control_timing import ControlTiming, control_timing_field
from regrasp.faults.spec import Faults, faults_field

__all__ = [
    "FourFingerConfig",
    "FourFingerTrial",
    "Mode",
    "LiftSection",
    "ObjectSection",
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
    grasp_force: float = Field(1.5, ge=0.0, le=10.0, allow_inf_nan=False, description="N, h_g")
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
    vibration_window: float = Field(1.0, gt=0.0, le=2.0, description="s after the switch ends for the vibration RMS")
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
    def duration(self) -> float:
        c = self.config
        if self.lift:
            return c.lift.start + c.lift.duration + c.lift.hold
        return max(c.regrasp.tf, c.regrasp.switch) + c.vibration_window + 0.2
