"""Validated configuration of the in-hand regrasp experiment, defaults from
"Dynamic In-Hand Regrasping Using a High-Speed Robot Hand and High-Speed Vision".

Lengths in metres, times in seconds, angles in degrees where the paper gives degrees
(names ending in ``_deg``); converted to radians once, when the controller is built.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from regrasp import _native
from regrasp.core.config_errors import StrictModel
from regrasp.core.control_timing import ControlTiming, control_timing_field, periods_field
from regrasp.faults.spec import Faults, faults_field

#: Virtual compute time of one control tick (s): the criterion median 788 ns of
#: `inhand_tick_rotating` (benches/inhand.rs), run once (warm-up 1 s, 3 s of samples) on
#: 2026-12-16 on the project's shared 2-core x86-64 VM.
TICK_COMPUTE_S = 7.88e-7


class ObjectSection(StrictModel):
    """A cube (the paper's Table 1: 'diameter' is the side length)."""

    name: str = Field(min_length=1)
    size: float = Field(gt=0.0, le=0.08, description="side length D (m)")
    mass: float = Field(gt=0.0, le=2.0, description="kg")


class SettingSection(StrictModel):
    """An initial position (the paper's Table 2)."""

    name: str = Field(min_length=1)
    cog_x: float = Field(ge=0.05, le=0.13, description="initial x of the cube's CoG (m)")
    grasp_offset: float = Field(ge=-0.04, le=0.04, description="initial grasp x minus cog_x (m)")


class CameraSection(StrictModel):
    fps: float = Field(default=700.0, gt=0.0, le=10_000.0)
    latency: float = Field(default=0.001, ge=0.0, le=0.1, description="exposure to visibility (s)")
    pixel_size: float = Field(default=0.25e-3, gt=0.0, le=0.01, description="m per pixel on the table")
    centroid_noise_px: float = Field(default=0.3, ge=0.0, le=50.0)
    edge_noise_px: float = Field(default=0.5, ge=0.0, le=50.0)
    mode: Literal["model", "image"] = "model"
    occlusion: bool = Field(
        default=True,
        description=(
            "fingertips hide the cube's pixels where their discs, seen from above, cover its square "
            "(regrasp.sensors.occlusion); False: an ideal camera that sees through the fingers. In this "
            "hand a tip reaches over the square only by pressing into the cube (see the module), so it "
            "triggers rarely; it is on so that a geometry where it matters is not judged with an ideal camera"
        ),
    )
    occlusion_max_covered: float = Field(
        default=0.25,
        gt=0.0,
        le=1.0,
        description=(
            "covered fraction of the cube's silhouette beyond which the binarised blob no longer passes "
            "for the cube and the frame gives no estimate (below it the moments of the visible part are used)"
        ),
    )


class EncoderSection(StrictModel):
    """The hand's joint encoders, read by the 1 kHz controller. The paper gives no encoder
    figures; the defaults are those of a 16-bit joint encoder (65536 counts per turn,
    0.096 mrad a count), with the jitter and the one-cycle transfer of a real drive."""

    counts_per_rev: int = Field(
        default=65536, gt=0, description="counts per joint turn (16 bit: 0.096 mrad; the paper gives none)"
    )
    noise_counts: float = Field(
        default=1.0,
        ge=0.0,
        le=1000.0,
        description="standard deviation of the noise on the signal before it is digitised (counts; 0: ideal)",
    )
    delay_steps: int = periods_field(
        "control periods between sampling and reading (1: the reading of the previous bus cycle; 0: ideal)"
    )


#: The Rust controller's defaults (``InHandConfig::realistic_loop``), the one source of
#: the controller section's defaults (any cube: its side is the trial's).
_NATIVE = _native.InHandController.defaults(0.05)
_SERVO = _NATIVE["servo"]
_ESTIMATOR = _NATIVE["estimator"]


def _deg(rad: float) -> float:
    """A native default (rad) in the config's degrees (rounded: 65 deg, not 65.00000000000001)."""
    return round(math.degrees(rad), 9)


class ControllerSection(StrictModel):
    """The Rust controller's parameters (see ``regrasp_control::inhand::InHandConfig``);
    every default is the native one (``InHandController.defaults``)."""

    omega: float = Field(default=_NATIVE["omega"], gt=0.0, le=200.0, description="eq. 13 angular velocity (rad/s)")
    extrapolate_vision: bool = Field(
        default=_NATIVE["extrapolate_vision"],
        description="extrapolate camera angles over their age (latency + time since exposure)",
    )
    rotate_speed: float = Field(
        default=_NATIVE["rotate_speed"], gt=0.0, le=500.0, description="cap on eq. 13 joint rates (rad/s)"
    )
    release_theta_f_deg: float = Field(default=_deg(_NATIVE["release_theta_f"]), gt=-90.0, lt=90.0)
    release_left_deg: tuple[float, float] = (_deg(_NATIVE["release_left"][0]), _deg(_NATIVE["release_left"][1]))
    release_right_theta1_deg: float = Field(default=_deg(_NATIVE["release_right_theta1"]), ge=-180.0, le=180.0)
    catch_trigger: Literal["angle", "predicted"] = Field(
        default=_NATIVE["catch_trigger"],
        description=(
            "'angle': catch once the cube passes catch_theta_obj_deg (the paper's section 3.3); "
            "'predicted': once past catch_earliest_theta_deg, catch when the angle predicted for "
            "the tips' arrival reaches catch_arrival_theta_deg (vision-timed; see docs/strategies/inhand.md)"
        ),
    )
    catch_theta_obj_deg: float = Field(default=_deg(_NATIVE["catch_theta_obj"]), ge=0.0, le=90.0)
    catch_earliest_theta_deg: float = Field(default=_deg(_NATIVE["catch_earliest_theta"]), ge=0.0, le=90.0)
    catch_arrival_theta_deg: float = Field(default=_deg(_NATIVE["catch_arrival_theta"]), ge=0.0, le=180.0)
    catch_lead_time: float = Field(
        default=_NATIVE["catch_lead_time"],
        ge=0.0,
        le=0.1,
        description=(
            "added to the predicted travel time of the catch (s); 0.01 with ideal timing, 0.005 refitted on "
            "calibration seeds 0-3 for the realistic loop (0.03 made the catch fire at its earliest angle for "
            "every cube spinning faster than about 500 deg/s)"
        ),
    )
    release_time_constant: float = Field(default=_NATIVE["release_time_constant"], ge=1e-4, le=10.0)
    catch_speed: float = Field(default=_NATIVE["catch_speed"], gt=0.0, le=200.0)
    catch_squeeze: float = Field(default=_NATIVE["catch_squeeze"], ge=-0.01, le=0.01)
    squeeze: float = Field(
        default=_NATIVE["squeeze"],
        ge=0.0,
        le=0.01,
        description=(
            "grip preload: how far the tip references press into the faces (m); 0.004 with the ideal loop's "
            "servo (kp 8), 0.008 refitted on calibration seeds 0-3 for kp 3, whose grip at 0.004 is under half "
            "as strong and lets the heavy cube slip out of the rolling"
        ),
    )
    hold_speed: float = Field(default=_NATIVE["hold_speed"], gt=0.0, le=200.0)
    grasp_duration: float = Field(
        default=_NATIVE["grasp_duration_ns"] / 1e9, ge=0.0, le=1.0, description="grasping before rotating (s)"
    )
    kp: float = Field(
        default=_SERVO["kp"],
        gt=0.0,
        le=1000.0,
        description="joint servo P gain (N m/rad); 8 with ideal timing, 3 refitted on seed 0: 8 oscillates with the 2 ms loop delay",
    )
    kd: float = Field(
        default=_SERVO["kd"],
        ge=0.0,
        le=100.0,
        description="joint servo D gain (N m s/rad); 0.08 with ideal timing, 0.05 refitted on seed 0",
    )
    torque_limit: float = Field(
        default=_SERVO["torque_limit"], gt=0.0, le=100.0, description="N m, also the motors' range"
    )
    speed_limit: float = Field(default=_SERVO["speed_limit"], gt=0.0, le=500.0)
    accel_limit: float = Field(default=_SERVO["accel_limit"], gt=0.0, le=1e6)
    compensate_delay: bool = Field(
        default=True,
        description=(
            "servo on the joint angles predicted over the known loop delay (encoders.delay_steps + "
            "command_delay_steps control periods; the native delay_compensation_ns); False: on the readings"
        ),
    )
    velocity_filter_hz: float = Field(
        default=_NATIVE["velocity_filter_hz"],
        gt=0.0,
        le=10_000.0,
        description="cut-off of the joint velocity filter; 300 with ideal timing, 1000 refitted on seed 0 (less phase lag)",
    )

    max_joint_rate: float = Field(
        default=_NATIVE["max_joint_rate"],
        gt=0.0,
        le=1e6,
        description=(
            "fastest plausible joint rate (rad/s): an encoder reading implying more (a spike, a stuck count "
            "jumping back) is replaced by its prediction for a tick; twice the fastest rate the simulated "
            "hand reaches in a regrasp (about 54 rad/s, at the torque-limited release)"
        ),
    )

    def native_kwargs(self) -> dict[str, object]:
        """The fields of ``regrasp._native.InHandController``'s config mapping (radians,
        ns), all but ``object_size``."""
        rad = math.radians
        return dict(
            omega=self.omega,
            extrapolate_vision=self.extrapolate_vision,
            rotate_speed=self.rotate_speed,
            release_theta_f=rad(self.release_theta_f_deg),
            release_left=[rad(self.release_left_deg[0]), rad(self.release_left_deg[1])],
            release_right_theta1=rad(self.release_right_theta1_deg),
            catch_theta_obj=rad(self.catch_theta_obj_deg),
            catch_trigger=self.catch_trigger,
            catch_earliest_theta=rad(self.catch_earliest_theta_deg),
            catch_arrival_theta=rad(self.catch_arrival_theta_deg),
            catch_lead_time=self.catch_lead_time,
            release_time_constant=self.release_time_constant,
            catch_speed=self.catch_speed,
            catch_squeeze=self.catch_squeeze,
            squeeze=self.squeeze,
            hold_speed=self.hold_speed,
            grasp_duration_ns=int(round(self.grasp_duration * 1e9)),
            servo=dict(
                kp=self.kp,
                kd=self.kd,
                torque_limit=self.torque_limit,
                speed_limit=self.speed_limit,
                accel_limit=self.accel_limit,
            ),
            velocity_filter_hz=self.velocity_filter_hz,
            max_joint_rate=self.max_joint_rate,
            period_ns=1_000_000,
        )


class EstimatorSection(StrictModel):
    """The cube's state estimator of ``catch_rule = "estimator"`` (the native
    ``EstimatorConfig``): a Kalman filter on the cube's angle and rate, predicted at 1 kHz
    by both fingers' rolling kinematics while they hold it and by a free spin with Coulomb
    friction after the release, each camera frame fused at its exposure instant. Every
    default is declared in :mod:`.calibration` with how it was chosen."""

    camera_angle_std_deg: float = Field(
        default=round(math.degrees(_ESTIMATOR["camera_angle_std"]), 9),
        gt=0.0,
        le=45.0,
        description="a frame's angle noise",
    )
    rolling_rate_std: float = Field(
        default=_ESTIMATOR["rolling_rate_std"], gt=0.0, le=1e3, description="noise of the kinematics' rate (rad/s)"
    )
    rolling_accel_psd: float = Field(
        default=_ESTIMATOR["rolling_accel_psd"], gt=0.0, le=1e9, description="rolling cube's acceleration (rad^2/s^3)"
    )
    free_accel_psd: float = Field(
        default=_ESTIMATOR["free_accel_psd"], gt=0.0, le=1e9, description="free cube's acceleration (rad^2/s^3)"
    )
    free_spin_friction: float = Field(
        default=_ESTIMATOR["free_spin_friction"],
        ge=0.0,
        le=10.0,
        description="free spin's deceleration = this x g / cube side (rad/s^2)",
    )
    release_rate_retained: float = Field(
        default=_ESTIMATOR["release_rate_retained"],
        ge=0.0,
        le=2.0,
        description="share of its rate the cube keeps as the tips leave it",
    )
    release_rate_spread: float = Field(
        default=_ESTIMATOR["release_rate_spread"], ge=0.0, le=1.0, description="standard deviation of that share"
    )
    initial_angle_std_deg: float = Field(
        default=round(math.degrees(_ESTIMATOR["initial_angle_std"]), 9), gt=0.0, le=45.0
    )
    max_angle_std_deg: float = Field(
        default=round(math.degrees(_ESTIMATOR["max_angle_std"]), 9),
        gt=0.0,
        le=90.0,
        description="eq. 13 holds the fingers while the angle is less certain than this",
    )
    catch_with_friction: bool = Field(
        default=_ESTIMATOR["catch_with_friction"],
        description="the predicted catch counts the free spin's friction over the tips' travel "
        "(false: the estimated rate held over it, as the camera rules predict)",
    )

    def native_kwargs(self) -> dict[str, float | bool]:
        """The native ``EstimatorConfig`` mapping (radians)."""
        rad = math.radians
        return dict(
            camera_angle_std=rad(self.camera_angle_std_deg),
            rolling_rate_std=self.rolling_rate_std,
            rolling_accel_psd=self.rolling_accel_psd,
            free_accel_psd=self.free_accel_psd,
            free_spin_friction=self.free_spin_friction,
            release_rate_retained=self.release_rate_retained,
            release_rate_spread=self.release_rate_spread,
            initial_angle_std=rad(self.initial_angle_std_deg),
            max_angle_std=rad(self.max_angle_std_deg),
            catch_with_friction=self.catch_with_friction,
        )


class PlantSection(StrictModel):
    timestep: float = Field(default=1e-4, gt=0.0, le=1e-3)
    table_friction: float = Field(default=0.07, ge=0.0, le=2.0)
    tip_friction: float = Field(default=1.0, ge=0.0, le=3.0)
    tip_solref: float = Field(default=0.01, gt=0.0, le=0.1, description="time constant of tip contacts (s)")
    armature: float = Field(default=2e-4, gt=0.0, le=0.1)
    # The plant away from what the controller assumes (the robustness sweep): factors on
    # the cube's size and mass (the controller keeps the object's) and on the motors'
    # torque limit (the controller keeps controller.torque_limit); 1 = the modelled plant.
    size_scale: float = Field(default=1.0, ge=0.7, le=1.3, description="the cube's side over object.size")
    mass_scale: float = Field(default=1.0, gt=0.0, le=10.0, description="the cube's mass over object.mass")
    actuator_scale: float = Field(default=1.0, gt=0.0, le=3.0, description="the motors' torque limit over nominal")


class RandomizationSection(StrictModel):
    """Per-repetition randomness, drawn from the trial's seed."""

    position: float = Field(default=0.001, ge=0.0, le=0.01, description="uniform +- on the cube's x and y (m)")
    angle_deg: float = Field(default=1.0, ge=0.0, le=10.0, description="uniform +- on its initial angle")
    friction_spread: float = Field(default=0.2, ge=0.0, le=0.9, description="uniform +- fraction on frictions")


class JudgeSection(StrictModel):
    """What counts as a successful regrasp (read from ground truth)."""

    angle_tolerance_deg: float = Field(default=10.0, gt=0.0, le=45.0)
    min_force: float = Field(default=0.2, gt=0.0, description="each finger's normal force on the cube (N)")
    settle_rate_deg_s: float = Field(default=30.0, gt=0.0, description="cube spin below which it is at rest")
    settle_speed: float = Field(default=0.02, gt=0.0, description="cube speed below which it is at rest (m/s)")
    settle_time: float = Field(default=0.02, gt=0.0, le=1.0, description="how long it must stay held at rest (s)")


PAPER_OBJECTS = (
    ObjectSection(name="A", size=0.0502, mass=0.06),
    ObjectSection(name="B", size=0.0555, mass=0.08),
    ObjectSection(name="C", size=0.0662, mass=0.15),
)
PAPER_SETTINGS = (
    SettingSection(name="E1", cog_x=0.104, grasp_offset=-0.018),
    SettingSection(name="E2", cog_x=0.095, grasp_offset=-0.009),
    SettingSection(name="E3", cog_x=0.086, grasp_offset=0.000),
    SettingSection(name="E4", cog_x=0.076, grasp_offset=0.010),
)


class InHandSections(StrictModel):
    """What a trial and a campaign share: sensors, controller, plant, randomness, judge."""

    camera: CameraSection = CameraSection()
    encoders: EncoderSection = EncoderSection()
    controller: ControllerSection = ControllerSection()
    estimator: EstimatorSection = EstimatorSection()
    plant: PlantSection = PlantSection()
    randomization: RandomizationSection = RandomizationSection()
    judge: JudgeSection = JudgeSection()
    duration: float = Field(default=0.4, gt=0.0, le=5.0, description="time after rotating starts (s)")
    command_delay_steps: int = periods_field(
        "control periods between computing a torque and its acting on the joints (1: written at the "
        "next bus cycle, regrasp.experiments.actuation; 0: ideal, at the instant of its measurement)"
    )
    catch_rule: Literal["vision_timed", "paper", "estimator"] = Field(
        default="vision_timed",
        description=(
            "'vision_timed': the controller's fields as given (the project's predicted catch with "
            "extrapolated camera angles, by default); 'paper': the paper's section 3.3 rule, catch once the "
            "camera's angle passes controller.catch_theta_obj_deg (70), camera angles not extrapolated; "
            "'estimator': the predicted catch, the release and eq. 13 on the state estimator's angle "
            "([estimator]) instead of the newest frame (the catch's prediction with the free spin's friction "
            "when estimator.catch_with_friction)"
        ),
    )
    engine: Literal["mujoco", "rapier"] = Field(
        default="mujoco",
        description="physics engine of the plant: 'mujoco' (the default) or 'rapier' (crates/sim-rapier)",
    )
    control_timing: ControlTiming = control_timing_field(TICK_COMPUTE_S)
    faults: Faults = faults_field()

    @model_validator(mode="after")
    def _engine_has_the_camera(self) -> InHandSections:
        if self.engine == "rapier" and self.camera.mode == "image":
            raise ValueError("camera.mode 'image' renders MuJoCo's scene: engine 'rapier' has only camera.mode 'model'")
        moved = (self.plant.size_scale, self.plant.mass_scale, self.plant.actuator_scale) != (1.0, 1.0, 1.0)
        if self.engine == "rapier" and moved:
            raise ValueError(
                "plant.size_scale, mass_scale, actuator_scale move the MuJoCo plant: engine 'rapier' takes none"
            )
        if self.engine == "rapier" and self.faults.active:
            raise ValueError("faults are injected into the MuJoCo trial's loop: engine 'rapier' takes no [faults]")
        return self

    def native_controller_config(self, object_size: float) -> dict[str, object]:
        """The config mapping of ``regrasp._native.InHandController`` for a cube of side
        ``object_size``, with ``catch_rule`` applied."""
        kwargs: dict[str, object] = {"object_size": object_size, **self.controller.native_kwargs()}
        if self.controller.compensate_delay:
            kwargs["delay_compensation_ns"] = (self.encoders.delay_steps + self.command_delay_steps) * 1_000_000
        if self.catch_rule == "paper":
            kwargs.update(catch_trigger="angle", extrapolate_vision=False)
        if self.catch_rule == "estimator":
            kwargs.update(catch_trigger="predicted", belief="estimator", estimator=self.estimator.native_kwargs())
        return kwargs


class InHandTrial(InHandSections):
    """Everything one trial needs: a pure function of this and a seed."""

    object: ObjectSection
    setting: SettingSection

    @property
    def plant_size(self) -> float:
        """The simulated cube's side (m): the object's, moved by ``plant.size_scale``."""
        return self.object.size * self.plant.size_scale

    @property
    def plant_mass(self) -> float:
        """The simulated cube's mass (kg): the object's, moved by ``plant.mass_scale``."""
        return self.object.mass * self.plant.mass_scale

    @model_validator(mode="after")
    def _grasp_on_the_face(self) -> InHandTrial:
        half = self.object.size / 2
        if abs(self.setting.grasp_offset) >= half:
            raise ValueError(
                f"setting {self.setting.name}: grasp_offset {self.setting.grasp_offset} m lies off the "
                f"face of object {self.object.name} (|offset| must be < size/2 = {half} m)"
            )
        return self


class InHandConfig(InHandSections):
    """A campaign: every object x setting x repetition (the paper's 3 x 4 x 5 = 60)."""

    repetitions: int = Field(default=5, ge=1, le=10_000)
    seed: int = Field(default=0, ge=0, description="the campaign's random seed")
    objects: tuple[ObjectSection, ...] = Field(default=PAPER_OBJECTS, min_length=1)
    settings: tuple[SettingSection, ...] = Field(default=PAPER_SETTINGS, min_length=1)

    @model_validator(mode="after")
    def _every_trial_is_valid(self) -> InHandConfig:
        names = [o.name for o in self.objects]
        if len(set(names)) != len(names):
            raise ValueError(f"object names must be unique, got {names}")
        names = [s.name for s in self.settings]
        if len(set(names)) != len(names):
            raise ValueError(f"setting names must be unique, got {names}")
        for o in self.objects:
            for s in self.settings:
                self.trial(o, s)
        return self

    def trial(self, obj: ObjectSection, setting: SettingSection) -> InHandTrial:
        """The trial of one object in one setting, with the campaign's sections."""
        shared = {name: getattr(self, name) for name in InHandSections.model_fields}
        return InHandTrial(object=obj, setting=setting, **shared)


IDEAL_LOOP: dict[str, object] = {
    "command_delay_steps": 0,
    "encoders": {"noise_counts": 0.0, "delay_steps": 0},
    "camera": {"occlusion": False},
    "controller": {
        "kp": 8.0,
        "kd": 0.08,
        "velocity_filter_hz": 300.0,
        "catch_lead_time": 0.01,
        "squeeze": 0.004,
        "compensate_delay": False,
    },
}
"""The fields that turn the realistic defaults back into the ideal loop (noise-free encoders
read at once, commands acting at the instant of their measurement, a camera that sees
through the fingertips) with the servo tuned for it: ``InHandConfig(**IDEAL_LOOP)``
gives the earlier reproduction's trials bit for bit."""
