"""The scoop on the wall clock (:mod:`regrasp.experiments.realtime_plant`): the trial's
scene, motor encoders and judge as :func:`.trial.run_trial` builds them, stepped by the
plant server, its controller in the host (``regrasp-host --strategy scoop``).

Sample payload: the four motor encoder readings; command payload: the torques (4), the
arm's position (relative to the start height) and velocity, the phase index
(``crates/host/src/strategy/scoop.rs``). The trial ends when a command says ``done`` or
``missed`` (one period after the lockstep loop would: it comes over the transport), or
after 1 s. The lockstep trial's command delay line is not modelled: the transport is the
delay. A safe stop of the host zeroes the torques and stops the arm where it is."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.core.trial import TrialResult
from regrasp.experiments.lockstep import Recorder
from regrasp.experiments.scoop.config import ScoopTrial
from regrasp.experiments.scoop.judge import ScoopJudge
from regrasp.experiments.scoop.models import caging_angle, strike_energy
from regrasp.experiments.scoop.trial import (
    MAX_DURATION_S,
    PHASES,
    SERIES,
    _cage_energy,
    build_scene,
    motor_encoders,
    trial_key,
)

__all__ = ["ScoopRealtime", "realtime_trial"]

Array = npt.NDArray[np.float64]
_OVER = (PHASES.index("done"), PHASES.index("missed"))


class ScoopRealtime:
    """One scoop trial for the plant server (:class:`~regrasp.experiments.realtime_plant.RealtimeTrial`)."""

    def __init__(self, config: ScoopTrial, seed: int) -> None:
        self.config, self.seed = config, seed
        self.scene = build_scene(config, seed)
        self.plant = self.scene.plant
        self.encoders = motor_encoders(config, self.scene.rng_noise)
        self.judge = ScoopJudge(self.plant, config.min_lift, 1.0 / config.control_rate)
        self.period_ns = round(1e9 / config.control_rate)
        self._step_ns = round(config.timestep * 1e9)
        self.steps = int(MAX_DURATION_S * config.control_rate)
        self.recorder = Recorder(SERIES, self.steps)
        self._held: tuple[Array, float, float] = (np.zeros(4), 0.0, -config.approach_speed)
        self._phase = PHASES.index("approach")
        self._reading = np.zeros(4)

    def native_config(self) -> Mapping[str, Any]:
        return self.config.native_plan_kwargs()

    def apply(self, command: Array | None, safe_stop: bool) -> None:
        if command is None:
            return
        if safe_stop:
            self._held = (np.zeros(4), self._held[1], 0.0)
            return
        self._held = (command[:4].copy(), float(command[4]), float(command[5]))
        self._phase = int(command[6])

    def measure(self, k: int, t_ns: int, payload: Array) -> None:
        if k > 0:
            self.judge.observe()
        self._reading = self.encoders.read(t_ns, self.plant.motor_angles())
        payload[:4] = self._reading

    def record(self, k: int, t_ns: int, command: Array | None) -> None:
        card_x, _, card_z = self.plant.card_position().tolist()
        thumb_x, _, thumb_z = self.plant.tip_position("thumb").tolist()
        torque, arm_z, arm_v = self._held
        row = (t_ns * 1e-9, self._phase, card_x, card_z, thumb_x, thumb_z, *torque.tolist(), arm_z, arm_v)
        self.recorder.rows[k] = (*row, *self._reading.tolist())

    def advance(self, t_ns: int, t_next_ns: int) -> None:
        steps = (t_next_ns - t_ns) // self._step_ns
        torque, arm_z, arm_v = self._held[0], self.scene.z0 + self._held[1], self._held[2]
        if self.judge.awaiting_strike:
            for _ in range(steps):
                self.plant.step(torque, arm_z, arm_v, 1)
                self.judge.watch_step()
        elif steps:
            self.plant.step(torque, arm_z, arm_v, steps)

    def finished(self) -> bool:
        return self._phase in _OVER

    def result(self, steps: int, host: Mapping[str, Any]) -> TrialResult:
        config, scene = self.config, self.scene
        series = self.recorder.series(steps)
        collision = (host.get("diagnostics") or {}).get("collision")
        verdict = self.judge.verdict()
        vx = float(verdict["vx"])
        plan = scene.plan
        finger, q_goal = plan.finger(), plan.goal()
        metrics: dict[str, float | bool | str] = {
            **verdict.metrics(),
            "collision_time": collision[0] if collision else math.nan,
            "collision_joint": collision[1] if collision else -1,
            "final_phase": PHASES[self._phase],
            "duration": float(series["t"][steps - 1]) if steps else 0.0,
            "friction_card_table": scene.friction.card_table,
            "friction_card_tip": scene.friction.card_tip,
            "friction_tip_table": scene.friction.tip_table,
            "card_x0": scene.pose.x,
            "card_y0": scene.pose.y,
            "card_yaw0_deg": math.degrees(scene.pose.yaw),
            "settle_sag_max": float(np.max(np.abs(scene.settled - plan.approach()))),
            "strike_energy": strike_energy(config.card_mass, vx) if math.isfinite(vx) else math.nan,
            "cage_energy": _cage_energy(config, finger, q_goal),
            "cage_energy_preloaded": _cage_energy(
                config, finger, q_goal, config.finger_goal_press - config.finger_clearance
            ),
            "caging_angle_deg": math.degrees(
                caging_angle(math.radians(config.alpha_deg), config.d / config.card_width)
            ),
        }
        return TrialResult(
            key=trial_key(config, self.seed),
            success=verdict.success,
            metrics=metrics,
            failure=verdict.failure,
            series=series,
        )


def realtime_trial(config: ScoopTrial, seed: int) -> ScoopRealtime:
    """The plug-in's :class:`~regrasp.experiments.realtime_plant.RealtimeSupport` trial."""
    return ScoopRealtime(config, seed)
