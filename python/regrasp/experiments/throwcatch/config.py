"""Validated configuration of the throw-and-catch experiment, after
"Dynamic Regrasping with Asynchronous Vision Feedback using a Minimalist Robotic System".

The paper gives no numbers for its throw, objects or camera beyond "a ViperX 6-DoF arm, an
ALOHA 2 gripper, a RealSense D435 (RGB only) and FoundationPose": the defaults here are
chosen for the project's ViperX plant and written down in each field. Lengths in metres,
times in seconds, angles in degrees where the name says ``_deg`` (converted to radians
once, when the controller is built).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from regrasp.core.config_errors import StrictModel
from regrasp.core.control_timing import ControlTiming, control_timing_field, periods_field
from regrasp.faults.spec import Faults, faults_field

#: Virtual compute time of one control tick (s): the criterion median 659 ns of
#: `throwcatch_tick_throwing` (benches/throwcatch.rs), run once (warm-up 1 s, 3 s of
#: samples) on 2026-12-16 on the project's shared 2-core x86-64 VM.
TICK_COMPUTE_S = 6.59e-7


class ObjectSection(StrictModel):
    """A box held with its y extent between the jaws (the jaws hold 17 to 89 mm)."""

    name: str = Field(min_length=1)
    size: tuple[float, float, float] = Field(description="extents along the fingers (x), the jaw axis (y) and z, m")
    mass: float = Field(gt=0.0, le=1.0, description="kg")
    friction: float = Field(default=1.0, ge=0.1, le=3.0)
    grasp_x: float = Field(
        default=0.0,
        ge=-0.02,
        le=0.02,
        description="nominal initial grasp: the object's centre along the fingers from the pinch point (m)",
    )
    grasp_z: float = Field(
        default=0.0,
        ge=-0.03,
        le=0.03,
        description="nominal initial grasp: the object's centre above the pinch point (m)",
    )
    grasp_pitch_deg: float = Field(
        default=0.0, ge=-20.0, le=20.0, description="nominal initial grasp: the object turned about the jaw axis"
    )

    @model_validator(mode="after")
    def _fits(self) -> ObjectSection:
        x, y, z = self.size
        if not (0.01 <= x <= 0.1 and 0.02 <= y <= 0.075 and 0.02 <= z <= 0.15):
            raise ValueError(
                f"object {self.name}: size {self.size} m must be within x [0.01, 0.1], y [0.02, 0.075] "
                "(between the jaws, with room to open around it), z [0.02, 0.15]"
            )
        return self


class GraspChangeSection(StrictModel):
    """``Δx_EE^O``: the grasp after the catch relative to the one before, in the gripper
    frame of the initial grasp (see ``regrasp_control::throwcatch::GraspChange``)."""

    dx: float = Field(default=0.0, ge=-0.05, le=0.05, description="m, along the fingers")
    dz: float = Field(default=-0.008, ge=-0.05, le=0.05, description="m, across the fingers in the throw's plane")
    pitch_deg: float = Field(default=-20.0, ge=-90.0, le=90.0, description="about the jaw axis")


class ThrowSection(StrictModel):
    """The desired object trajectory: its two factors (Algorithm 1) and the throw's timing."""

    release_position: tuple[float, float, float] = Field(
        default=(0.44, 0.0, 0.20), description="x_d^O(0): the object's centre at release, world (m)"
    )
    vertical_speed: float = Field(
        default=1.6, gt=0.0, le=5.0, description="v_{O,d}(0), m/s (1.6: a 13 cm toss, 0.163 s to the apex)"
    )
    throw_duration: float = Field(default=0.25, ge=0.05, le=2.0, description="from rest to release (s)")
    start_drop: float = Field(
        default=0.10, ge=0.0, le=0.3, description="the object starts at rest this far below the release point (m)"
    )
    grasp_change: GraspChangeSection = GraspChangeSection()


class ControllerSection(StrictModel):
    kp: float = Field(default=1600.0, gt=0.0, le=1e5, description="computed-torque Kp (1/s^2), every joint (40 rad/s)")
    kd: float = Field(
        default=80.0, ge=0.0, le=1e4, description="computed-torque Kd (1/s), every joint (critically damped)"
    )
    torque_margin: float = Field(
        default=0.9, gt=0.0, le=1.0, description="fraction of each motor's limit the plan may need"
    )
    open_lead: float = Field(
        default=0.0, ge=0.0, le=0.1, description="jaws commanded open this long before the release (s)"
    )
    close_lead: float = Field(
        default=0.035,
        ge=0.0,
        le=0.1,
        description="jaws commanded closed this long before the apex (s): their travel time from open to a 40-50 mm object is 32-38 ms",
    )
    observe_time: float = Field(default=0.1, ge=0.0, le=2.0, description="settling before start frames count (s)")
    start_frames: int = Field(default=3, ge=1, le=100, description="frames averaged into X^O(0)")
    samples_per_tick: int = Field(default=50, ge=1, le=10_000, description="Algorithm 1 samples computed per 1 ms tick")
    model: Literal["identified", "true", "true_discrete", "prior"] = Field(
        default="identified",
        description=(
            "the controller's arm model: identified from excitation data (a real robot's); the simulator's "
            "truth (the MJCF's parameters); the same with MuJoCo's implicit damping folded into the armature "
            "(h * damping, what the 1 ms integrator's effective inertia is); or the CAD prior"
        ),
    )


class CameraSection(StrictModel):
    """A RealSense-class RGB camera and a FoundationPose-class tracker."""

    fps: float = Field(default=30.0, gt=0.0, le=1000.0)
    latency: float = Field(default=0.05, ge=0.0, le=1.0, description="exposure to estimate (s)")
    position_noise: float = Field(default=0.001, ge=0.0, le=0.05, description="m per axis, object at rest")
    rotation_noise_deg: float = Field(default=0.5, ge=0.0, le=10.0, description="per axis, object at rest")
    exposure: float = Field(default=0.01, gt=0.0, le=0.1, description="s")
    max_blur: float = Field(
        default=0.002, gt=0.0, le=0.1, description="smear (m) beyond which the tracker gives no estimate"
    )


class EncoderSection(StrictModel):
    """The arm's Dynamixel encoders: 4096 ticks per turn (1.53 mrad) for position,
    0.229 rpm per unit for velocity (``regrasp.identification``)."""

    noise_ticks: float = Field(
        default=0.5, ge=0.0, le=100.0, description="noise on the signal before it is digitised (ticks; 0: ideal)"
    )
    delay_steps: int = periods_field(
        "control periods between sampling and reading (1: the previous bus cycle's reading; 0: ideal)"
    )
    command_delay_steps: int = periods_field(
        "control periods between computing the torques and jaw target and their acting (1: written at the "
        "next bus cycle, regrasp.experiments.actuation; 0: ideal, at the instant of the measurement)"
    )


class IdentificationSection(StrictModel):
    """How the controller's model of the arm is obtained (``regrasp.identification``)."""

    prior_relative_error: float = Field(
        default=0.2, ge=0.0, le=0.9, description="the CAD prior's masses and inertias, +- fraction"
    )
    prior_seed: int = Field(default=1, ge=0)
    passes: int = Field(default=2, ge=1, le=5)
    duration: float = Field(default=20.0, ge=1.0, le=200.0, description="excitation per pass (s)")
    seed: int = Field(default=0, ge=0)


class RandomizationSection(StrictModel):
    """The initial grasp's spread about its nominal value, uniform, drawn per trial."""

    grasp_x: float = Field(default=0.004, ge=0.0, le=0.02, description="+- m along the fingers")
    grasp_z: float = Field(default=0.004, ge=0.0, le=0.02, description="+- m across them")
    grasp_pitch_deg: float = Field(default=3.0, ge=0.0, le=15.0)


class RefinementSection(StrictModel):
    """The iterative residual update of the throw (section III-C)."""

    iterations: int = Field(default=10, ge=1, le=100)
    gain: float = Field(default=0.7, gt=0.0, lt=2.0)
    max_translation: float = Field(default=0.05, gt=0.0, le=0.2, description="bound on the residual's x and z (m)")
    max_pitch_deg: float = Field(default=20.0, gt=0.0, le=60.0)
    randomize_grasp: bool = Field(default=True, description="draw each iteration's initial grasp as in the evaluation")


class JudgeSection(StrictModel):
    """What counts as a caught object with the desired grasp change (from ground truth)."""

    position_tolerance: float = Field(
        default=0.004, gt=0.0, le=0.05, description="grasp error along x and z of the gripper (m)"
    )
    angle_tolerance_deg: float = Field(default=2.5, gt=0.0, le=45.0, description="grasp error about the jaw axis")
    min_force: float = Field(default=1.0, gt=0.0, description="each pad's normal force on the object at the end (N)")
    max_relative_speed: float = Field(
        default=0.02, gt=0.0, description="object speed relative to the gripper at the end (m/s)"
    )
    hold_time: float = Field(default=0.3, ge=0.05, le=5.0, description="the trial runs this long after the apex (s)")


CUBE = ObjectSection(name="cube", size=(0.04, 0.04, 0.04), mass=0.08)
BOX = ObjectSection(name="box", size=(0.03, 0.05, 0.08), mass=0.2, grasp_z=0.01)


class PlantSection(StrictModel):
    """The thrown object away from its config (the robustness sweep): factors on every
    object's mass, extents and friction in the simulation. The controller knows none of
    them (its plan uses the camera's start pose; the refinement learns on the moved
    object, as it would on a user's); 1 = the configured objects."""

    mass_scale: float = Field(default=1.0, gt=0.0, le=10.0, description="the object's mass over its config's")
    size_scale: float = Field(default=1.0, ge=0.7, le=1.3, description="the object's extents over its config's")
    friction_scale: float = Field(default=1.0, gt=0.0, le=3.0, description="the friction over its config's")


class ThrowCatchSections(StrictModel):
    """What a throw and a campaign share: the throw, controller, sensors, randomness, judge."""

    throw: ThrowSection = ThrowSection()
    controller: ControllerSection = ControllerSection()
    camera: CameraSection = CameraSection()
    encoders: EncoderSection = EncoderSection()
    randomization: RandomizationSection = RandomizationSection()
    judge: JudgeSection = JudgeSection()
    plant: PlantSection = PlantSection()
    control_timing: ControlTiming = control_timing_field(TICK_COMPUTE_S)
    faults: Faults = faults_field()


class ThrowCatchTrial(ThrowCatchSections):
    """Everything one throw needs: a pure function of this and a seed."""

    object: ObjectSection
    randomize_grasp: bool = True
    residual: tuple[float, float, float] = Field(
        default=(0.0, 0.0, 0.0), description="(x m, z m, pitch rad) the throw aims with"
    )
    max_residual_translation: float = 0.05
    max_residual_pitch: float = math.radians(20.0)
    model_parameters: tuple[float, ...] | None = Field(
        default=None, description="the controller's dynamic parameters (None: as controller.model says, the truth)"
    )
    record_plan: bool = True


class ThrowCatchConfig(ThrowCatchSections):
    """A campaign: identification, then per object the refinement iterations, then the
    evaluation of the converged throw over randomised initial grasps, and a tracking
    check of one throw with the identified and with the true model."""

    seed: int = Field(default=0, ge=0, description="the campaign's random seed")
    objects: tuple[ObjectSection, ...] = Field(default=(CUBE, BOX), min_length=1)
    identification: IdentificationSection = IdentificationSection()
    refinement: RefinementSection = RefinementSection()
    evaluation_trials: int = Field(default=20, ge=0, le=10_000, description="throws per object after the refinement")
    baseline_trials: int = Field(
        default=20, ge=0, le=10_000, description="throws per object with no residual (no refinement), for comparison"
    )
    tracking_check: bool = Field(
        default=True, description="also throw once with the true model, for the tracking comparison"
    )

    @model_validator(mode="after")
    def _names_unique(self) -> ThrowCatchConfig:
        names = [o.name for o in self.objects]
        if len(set(names)) != len(names):
            raise ValueError(f"object names must be unique, got {names}")
        return self

    def trial(
        self,
        obj: ObjectSection,
        *,
        residual: tuple[float, float, float],
        randomize_grasp: bool,
        model_parameters: tuple[float, ...] | None,
        model: Literal["identified", "true", "true_discrete", "prior"] | None = None,
    ) -> ThrowCatchTrial:
        """One throw of ``obj`` with the campaign's sections (the controller's model
        replaced by ``model`` when given)."""
        shared = {name: getattr(self, name) for name in ThrowCatchSections.model_fields}
        if model is not None:
            shared["controller"] = self.controller.model_copy(update={"model": model})
        return ThrowCatchTrial(
            object=obj,
            randomize_grasp=randomize_grasp,
            residual=residual,
            max_residual_translation=self.refinement.max_translation,
            max_residual_pitch=math.radians(self.refinement.max_pitch_deg),
            model_parameters=model_parameters,
            **shared,
        )
