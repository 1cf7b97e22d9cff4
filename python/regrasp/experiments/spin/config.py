"""The validated configuration of ``regrasp run spin`` ("Nonprehensile Manipulation for
Rapid Object Spinning via Multisensory Learning from Demonstration").

From the paper: the targets (90, 120, 180 deg), 10 trials each, M = 4 demonstrations,
K = 5 components, the camera at 12.5 Hz (T_v = 80 ms), the 29 deg wind-up, the 25 deg
limit of one force-closure step, the motors (0.97 N m at the joint). The rest is this
project's (see the experiment's ``calibration``): the gains, the grip forces, the
closing time T_a of eq. 10, the camera's latency and noise, the randomised ranges.
Angles in degrees where the paper uses them, everything else SI. A target outside
(0, 360) deg, fewer than 2 demonstrations or an unknown field is refused by name.
"""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal, cast

from pydantic import Field, field_validator

from regrasp import _native
from regrasp.core.config_errors import StrictModel
from regrasp.core.control_timing import ControlTiming, control_timing_field
from regrasp.faults.spec import Faults, faults_field

__all__ = ["CameraSection", "ControllerSection", "PlantSection", "SpinConfig"]

Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]


#: Virtual compute time of one control tick (s): the criterion median 2.24 us of
#: `gaiting_tick_turn`, the slower of the two methods' ticks (benches/spin.rs;
#: `spin_tick_fling` 524 ns), run once (warm-up 1 s, 3 s of samples) on 2026-12-16 on
#: the project's shared 2-core x86-64 VM.
TICK_COMPUTE_S = 2.238e-6


class CameraSection(StrictModel):
    """The camera over the disk: frame rate (Hz), latency from exposure to the estimate (s),
    and the angle noise of one frame's tag estimate (deg, one sigma)."""

    fps: float = Field(12.5, gt=0.0, le=1000.0, allow_inf_nan=False)
    latency: float = Field(0.02, ge=0.0, le=1.0, allow_inf_nan=False)
    noise_deg: float = Field(0.2, ge=0.0, le=10.0, allow_inf_nan=False)


class ControllerSection(StrictModel):
    """Eq. 9's gains (N m/rad, N m s/rad, every joint), the grips (N), the catch (eq. 10)."""

    kp: Positive = 6.0
    kd: Positive = 0.3
    grip_force: NonNegative = 3.0
    catch_grip_force: NonNegative = 3.0
    closing_time: float = Field(0.062, ge=0.0, le=1.0, allow_inf_nan=False, description="T_a of eq. 10 (s)")
    timing: Literal["extrapolated", "frame"] = "extrapolated"


class PlantSection(StrictModel):
    """The plant away from what the teacher demonstrated on and the controllers assume
    (the robustness sweep): each a factor on the nominal disk's (inertia, bearing
    damping and dry friction) or the motors' torque limit, in the evaluation trials only
    (the demonstrations keep the nominal plant); 1 = the nominal plant."""

    inertia_scale: float = Field(1.0, gt=0.0, le=10.0, description="the disk's inertia over nominal (0.057 kg m^2)")
    bearing_damping_scale: float = Field(1.0, ge=0.0, le=20.0, description="the bearing's damping over its draw")
    bearing_friction_scale: float = Field(1.0, ge=0.0, le=20.0, description="the bearing's dry friction over nominal")
    actuator_scale: float = Field(1.0, gt=0.0, le=3.0, description="the motors' torque limit over nominal")


class SpinConfig(StrictModel):
    """The campaign: for each target, ``trials`` learned spins and ``trials`` gaits."""

    seed: int = Field(0, ge=0)
    targets_deg: list[float] = Field(default_factory=lambda: [90.0, 120.0, 180.0], min_length=1)
    trials: int = Field(10, ge=1, le=1000)
    gaiting: bool = Field(True, description="also run the finger-gaiting baseline (Table 3)")
    demonstrations: int = Field(4, ge=2, le=50, description="M: the teacher's demonstrations")
    demonstration_files: list[str] = Field(
        default_factory=list,
        description="recorded demonstrations (CSV or NPZ files, LeRobot dataset directories) instead of the teacher's",
    )
    gmm_components: int = Field(5, ge=1, le=100)
    profile_dt: float = Field(0.005, gt=0.0, le=0.05, description="sample period of the learned table (s)")
    camera: CameraSection = Field(default_factory=CameraSection)
    controller: ControllerSection = Field(default_factory=ControllerSection)
    plant_factors: PlantSection = Field(default_factory=PlantSection)
    friction: tuple[float, float] = (0.9, 1.2)
    bearing_damping: tuple[float, float] = (0.003, 0.006)
    initial_angle_deg: tuple[float, float] = (-180.0, 180.0)
    encoder_noise_counts: NonNegative = 0.5
    tolerance_deg: Positive = Field(5.0, description="a trial succeeds held within this of its target")
    gaiting_max_duration: Positive = 80.0
    control_timing: ControlTiming = control_timing_field(TICK_COMPUTE_S)
    faults: Faults = faults_field()

    @field_validator("targets_deg")
    @classmethod
    def _targets_in_a_turn(cls, v: list[float]) -> list[float]:
        for x in v:
            if not (math.isfinite(x) and 0.0 < x < 360.0):
                raise ValueError(f"every target must be in (0, 360) deg, got {x}")
        return v

    @field_validator("friction", "bearing_damping")
    @classmethod
    def _range(cls, v: tuple[float, float]) -> tuple[float, float]:
        if not (math.isfinite(v[0]) and math.isfinite(v[1]) and 0.0 <= v[0] <= v[1]):
            raise ValueError(f"must be a range (low, high) with 0 <= low <= high, got {v}")
        return v

    def spin_controller(self, target_deg: float, profile: dict[str, Any]) -> dict[str, Any]:
        """The Rust ``SpinConfig`` mapping of one target."""
        c = self.controller
        base = dict(_native.SpinController.defaults())
        gains = dict(cast(dict[str, Any], base["gains"]))
        base.update(
            gains={**gains, "kp": [c.kp] * 4, "kd": [c.kd] * 4},
            profile=profile,
            grip_force=c.grip_force,
            catch_grip_force=c.catch_grip_force,
            target=math.radians(target_deg),
            closing_time=c.closing_time,
            camera_period=1.0 / self.camera.fps,
            timing=c.timing,
        )
        return base

    def gaiting_controller(self, target_deg: float) -> dict[str, Any]:
        """The Rust ``GaitingConfig`` mapping of one target."""
        base = dict(_native.GaitingController.defaults())
        gains = dict(cast(dict[str, Any], base["gains"]))
        base.update(
            gains={**gains, "kp": [self.controller.kp] * 4, "kd": [self.controller.kd] * 4},
            target=math.radians(target_deg),
        )
        return base


class SpinTrial(StrictModel):
    """Everything one trial needs (picklable): the method (``"spin"`` or ``"gaiting"``),
    the target (deg), the controller's config mapping (the learned profile in it for the
    spin), the camera, the randomised ranges, the limits of the run, the control timing
    and the faults."""

    method: Literal["spin", "gaiting"]
    target_deg: float
    controller: dict[str, Any]
    fps: float
    latency: float
    camera_noise_deg: float
    encoder_noise_counts: float
    friction: tuple[float, float]
    bearing_damping: tuple[float, float]
    initial_angle_deg: tuple[float, float]
    max_duration: float
    hold_time: float
    tolerance_deg: float
    record: bool = False
    plant_factors: PlantSection = Field(default_factory=PlantSection)
    control_timing: ControlTiming = Field(default_factory=lambda: ControlTiming(compute=TICK_COMPUTE_S))
    faults: Faults = Field(default_factory=Faults)
