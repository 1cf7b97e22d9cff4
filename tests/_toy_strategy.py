"""A complete minimal strategy, written only against the package's public API, as a new
contributor would add one: a 1-DoF hinge (a rod swinging in gravity, MuJoCo) driven to a
target angle by the computed-torque law (``regrasp.models.ComputedTorque`` on the chain
``regrasp.models.chain_from_mjcf`` reads from the plant's own model), on the shared
lockstep driver (:mod:`regrasp.experiments.lockstep`) with the project's encoder model.

* the controller sees encoder readings only (quantised, with noise; velocity by finite
  differences of the readings);
* the judge reads ground truth only: the hinge reached the target within
  ``tolerance_deg`` and stayed there, slower than ``settle_speed_deg_s``, for the last
  ``settle_time`` seconds;
* the plug-in (:class:`ToyPlugin`) gives the shared machinery its config, trials, summary
  and printed table; a test registers it and runs it with ``regrasp run toy``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, ClassVar

import mujoco
import numpy as np
from pydantic import Field

from regrasp.campaign import RunStore, TrialSpec, failure_counts
from regrasp.core.config_errors import StrictModel
from regrasp.core.control_timing import ControlTiming
from regrasp.core.seeds import trial_rngs, trial_seed
from regrasp.core.trial import Scalar, TrialResult
from regrasp.core.verdict import Verdict
from regrasp.experiments.fault_session import FaultSession
from regrasp.experiments.lockstep import Lockstep, Recorder
from regrasp.experiments.protocol import Experiment, Option, Table, TrialFn, stored_trials
from regrasp.faults.spec import Faults
from regrasp.models import ComputedTorque, chain_from_mjcf
from regrasp.plants.physics import step
from regrasp.sensors.encoders import Encoder, counts_resolution

MASS, LENGTH, DAMPING, ARMATURE = 0.5, 0.3, 0.01, 1e-3
TIMESTEP_S, CONTROL_PERIOD_NS = 5e-4, 1_000_000

HINGE_XML = f"""
<mujoco model="toy hinge">
  <option timestep="{TIMESTEP_S}" gravity="0 0 -9.81" integrator="implicitfast"/>
  <worldbody>
    <body name="base">
      <body name="link">
        <joint name="hinge" type="hinge" axis="0 1 0" damping="{DAMPING}" armature="{ARMATURE}"/>
        <geom type="capsule" fromto="0 0 0 {LENGTH} 0 0" size="0.01" mass="{MASS}" contype="0" conaffinity="0"/>
        <site name="tip" pos="{LENGTH} 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator><motor joint="hinge" ctrlrange="-100 100"/></actuator>
</mujoco>
"""


class ControllerSection(StrictModel):
    kp: float = Field(default=400.0, gt=0.0, le=1e5, description="1/s^2")
    kd: float = Field(default=40.0, ge=0.0, le=1e4, description="1/s (critically damped at kp = 400)")
    torque_limit: float = Field(default=5.0, gt=0.0, le=100.0, description="N m")
    velocity_filter_hz: float = Field(
        default=40.0, gt=0.0, le=500.0, description="low-pass of the differenced readings"
    )


class EncoderSection(StrictModel):
    counts_per_rev: int = Field(default=4096, ge=16, le=1 << 24)
    noise_counts: float = Field(default=0.5, ge=0.0, le=100.0)


class JudgeSection(StrictModel):
    tolerance_deg: float = Field(default=1.0, gt=0.0, le=45.0)
    settle_speed_deg_s: float = Field(default=5.0, gt=0.0)
    settle_time: float = Field(default=0.2, gt=0.0, le=5.0, description="s")


class ToyTrial(StrictModel):
    target_deg: float = Field(ge=-170.0, le=170.0)
    start_spread_deg: float = Field(default=5.0, ge=0.0, le=30.0)
    duration: float = Field(default=1.0, gt=0.0, le=10.0)
    controller: ControllerSection = ControllerSection()
    encoder: EncoderSection = EncoderSection()
    judge: JudgeSection = JudgeSection()
    control_timing: ControlTiming = ControlTiming(compute=0.0)  # the toy declares no compute time
    faults: Faults = Faults()


class ToyConfig(StrictModel):
    """Every target x repetition, each from a random initial angle (hinge at 0 rad is the
    rod horizontal)."""

    seed: int = Field(default=0, ge=0)
    repetitions: int = Field(default=3, ge=1, le=1000)
    targets_deg: tuple[float, ...] = Field(default=(30.0, -45.0), min_length=1)
    start_spread_deg: float = Field(default=5.0, ge=0.0, le=30.0, description="+- uniform initial angle")
    duration: float = Field(default=1.0, gt=0.0, le=10.0)
    controller: ControllerSection = ControllerSection()
    encoder: EncoderSection = EncoderSection()
    judge: JudgeSection = JudgeSection()
    control_timing: ControlTiming = ControlTiming(compute=0.0)  # the toy declares no compute time
    faults: Faults = Faults()

    def trial(self, target_deg: float) -> ToyTrial:
        return ToyTrial(
            target_deg=target_deg,
            start_spread_deg=self.start_spread_deg,
            duration=self.duration,
            controller=self.controller,
            encoder=self.encoder,
            judge=self.judge,
            control_timing=self.control_timing,
            faults=self.faults,
        )


def judge(series: Mapping[str, np.ndarray], trial: ToyTrial) -> Verdict:
    """Ground truth only: reached and settled at the target."""
    j = trial.judge
    t, q, qd = series["t"], series["q"], series["qd"]
    error_deg = np.degrees(q - math.radians(trial.target_deg))
    inside = (np.abs(error_deg) <= j.tolerance_deg) & (np.abs(np.degrees(qd)) <= j.settle_speed_deg_s)
    outside = np.flatnonzero(~inside)
    entered = 0 if outside.size == 0 else int(outside[-1]) + 1
    settled_s = float(t[entered]) if entered < len(t) else math.nan
    settled = bool(inside[-1]) and t[-1] - settled_s >= j.settle_time
    failure = None
    if not settled:
        failure = "not_reached" if abs(error_deg[-1]) > j.tolerance_deg else "not_settled"
    start = error_deg[0]
    overshoot = float(max(0.0, np.max(-np.sign(start) * error_deg)))
    return Verdict(
        success=settled,
        failure=failure,
        measured={
            "final_error_deg": float(error_deg[-1]),
            "overshoot_deg": overshoot,
            "settled_s": settled_s,
            "max_torque": float(np.max(np.abs(series["applied"]))),  # the plant's actuator force
        },
    )


def run_trial(trial: ToyTrial, seed: int) -> TrialResult:
    """One move to the target: plant, encoder and controller on the shared lockstep
    driver, one recorder."""
    start_rng, noise_rng = trial_rngs(seed, 2)
    model = mujoco.MjModel.from_xml_string(HINGE_XML)
    data = mujoco.MjData(model)
    data.qpos[0] = math.radians(start_rng.uniform(-trial.start_spread_deg, trial.start_spread_deg))
    mujoco.mj_forward(model, data)
    c = trial.controller
    law = ComputedTorque(chain_from_mjcf(model, "base", "tip"), [c.kp], [c.kd], [c.torque_limit])
    faults = FaultSession(trial.faults, CONTROL_PERIOD_NS, trial.control_timing)
    encoder = faults.encoders(
        Encoder(counts_resolution(trial.encoder.counts_per_rev), 1, noise_std=trial.encoder.noise_counts, rng=noise_rng)
    )
    target = math.radians(trial.target_deg)
    duration_ns = int(round(trial.duration * 1e9))
    recorder = Recorder(("t", "q", "qd", "applied", "reading", "torque"), duration_ns // CONTROL_PERIOD_NS + 1)
    dt = CONTROL_PERIOD_NS * 1e-9
    smoothing = 1.0 - math.exp(-2 * math.pi * c.velocity_filter_hz * dt)
    last, velocity = [math.nan], [0.0]
    steps_per_tick = int(round(dt / model.opt.timestep))

    def advance(t_prev_ns: int, t_ns: int) -> None:
        if t_ns > t_prev_ns:
            step(model, data, steps_per_tick)

    def control(k: int, t_ns: int) -> bool:
        q = float(encoder.read(t_ns, data.qpos[:1])[0])
        if not math.isnan(last[0]):
            velocity[0] += smoothing * ((q - last[0]) / dt - velocity[0])
        last[0] = q
        torque = float(law.update([q], [velocity[0]], [target], [0.0], [0.0])[0])
        actuate(torque)
        recorder.write(k, (t_ns * 1e-9, data.qpos[0], data.qvel[0], data.qfrc_actuator[0], q, torque))
        return False

    driver = Lockstep(advance, control_period_ns=CONTROL_PERIOD_NS, timing=faults.timing)
    # The motor holds the command the loop published (under a timing fault, maybe the last one).
    actuate = driver.actuator(lambda torque: data.ctrl.__setitem__(0, torque))
    run = driver.run(control, duration_ns + 1)
    series = recorder.series(run.ticks)
    verdict = judge(series, trial)
    result = TrialResult(
        key={"target_deg": trial.target_deg},
        success=verdict.success,
        failure=verdict.failure,
        metrics=verdict.metrics(),
        series=series,
    )
    torque = series["torque"][:, None]
    return faults.annotate(result, run, torque=torque, limit=trial.controller.torque_limit, fault_phase=False)


class ToyPlugin(Experiment):
    name: ClassVar[str] = "toy"
    paper: ClassVar[str] = "no paper: the plug-in test's 1-DoF hinge"
    description: ClassVar[str] = "drive a hinge to a target angle by computed torque, judged from ground truth"
    config_model: ClassVar[type[ToyConfig]] = ToyConfig
    key_columns: ClassVar[tuple[str, ...]] = ("target_deg", "repetition")
    metric_columns: ClassVar[tuple[str, ...]] = ("final_error_deg", "overshoot_deg", "settled_s", "max_torque")
    trial_fn: ClassVar[TrialFn] = run_trial
    controller_columns: ClassVar[tuple[str, ...]] = ("reading", "torque")
    options: ClassVar[tuple[Option, ...]] = (
        Option("--repetitions", "moves per target", field="repetitions"),
        Option("--kp", "the controller's position gain (1/s^2)", field="controller.kp", kind=float),
    )

    def specs(self, config: ToyConfig) -> Sequence[TrialSpec]:
        specs: list[TrialSpec] = []
        for target in config.targets_deg:
            trial = config.trial(target)
            for rep in range(config.repetitions):
                index = len(specs)
                key: dict[str, Scalar] = {"target_deg": target, "repetition": rep}
                specs.append(TrialSpec(index, key, trial, trial_seed(config.seed, index)))
        return specs

    def judge_series(self, params: ToyTrial, series: Mapping[str, np.ndarray]) -> Verdict:
        return judge(series, params)

    def summarize(self, config: ToyConfig, store: RunStore) -> dict[str, Any]:
        trials = stored_trials(store)
        return {
            "experiment": self.name,
            "trials": len(trials),
            "successes": sum(t.success for t in trials),
            "failures": failure_counts(trials),
            "max_abs_final_error_deg": max((abs(float(t.row["final_error_deg"])) for t in trials), default=None),
        }

    def report(self, config: ToyConfig, summary: Mapping[str, Any]) -> Sequence[Table | str]:
        rows = [[str(k), str(v)] for k, v in summary["failures"].items()]
        return [
            f"{summary['successes']}/{summary['trials']} reached and settled",
            Table("Failures", ["class", "trials"], rows),
        ]

    def figures(self, config: ToyConfig, store: RunStore, summary: Mapping[str, Any], options: Any) -> list[Path]:
        return []
