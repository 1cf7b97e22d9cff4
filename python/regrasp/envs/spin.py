"""``regrasp/Spin-v0``: the disk spin, learned or by finger gaiting (:mod:`regrasp.experiments.spin`).

Observation (``Dict``): ``time_ns`` (loop time, ns), ``joints`` (4: left, right finger's
two joints; rad, the encoders' quadrature counts through the gear) and the newest
visible camera frame of the disk's tag: ``camera`` (1: its angle, rad, wrapped to
(-pi, pi], noisy), ``camera_frame_ns`` (exposure time, ns; -1 before the first) and
``camera_valid`` (0 or 1). Action (``Box(4)``): the joint torques (N m), bounded by the
hand's torque limit (the actuators' range). Shaping potential: minus the disk's turn's
distance from the target over the target (ground truth).

Trials: the campaign's (the spin's after its learning from demonstrations, which runs
when the env is made, and the gaiting baseline's). The episode ends when the
experiment's controller, run beside the policy on the same readings, has held for
``hold_time`` (the trial's rule), or at ``max_duration``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from functools import lru_cache
from typing import Any

import numpy as np
from gymnasium import spaces

from regrasp.campaign.spec import TrialSpec
from regrasp.core.trial import TrialResult
from regrasp.envs.base import RegraspEnv
from regrasp.envs.strategy import Action, Observation, Potential, Strategy, camera_observation, camera_space
from regrasp.experiments import registry
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.protocol import Experiment
from regrasp.experiments.spin.config import SpinConfig
from regrasp.experiments.spin.trial import CONTROL_PERIOD_NS, SpinTrial, build_controller, run_trial
from regrasp.plants.spin_disk import SPIN_HAND, SpinDiskPlant

__all__ = ["SpinEnv", "SpinStrategy"]


@lru_cache(maxsize=4)
def _campaign_specs(name: str, config_json: str) -> tuple[TrialSpec, ...]:
    """Every trial of the campaign of a config (its JSON): the learning from
    demonstrations runs once per config in a process, not once per env of a vector."""
    experiment = registry.get(name)
    config = SpinConfig.model_validate_json(config_json)
    return tuple(experiment.sample_specs(config, experiment.expected_trials(config)))


class SpinStrategy(Strategy):
    experiment = "spin"
    env_id = "regrasp/Spin-v0"
    view = (0.0, 0.0, 0.0, 0.9, -70.0, 90.0)

    def specs(self, experiment: Experiment, config: SpinConfig) -> Sequence[TrialSpec]:
        return _campaign_specs(experiment.name, config.model_dump_json())

    def run(self, params: SpinTrial, seed: int, hook: ControlHook) -> TrialResult:
        return run_trial(params, seed, hook=hook)

    def control_period_ns(self, params: SpinTrial) -> int:
        return CONTROL_PERIOD_NS

    def time_limit_ns(self, params: SpinTrial) -> int:
        return int(params.max_duration * 1e9)

    def observation_space(self, params: SpinTrial) -> spaces.Dict:
        return camera_space(4, 1)

    def observation(self, t_ns: int, measurements: tuple[Any, ...]) -> Observation:
        joints, frame = measurements
        seen = None if frame is None else (frame[0], (frame[1],))
        return camera_observation(t_ns, joints, seen, 1)

    def action_space(self, params: SpinTrial) -> spaces.Box:
        limit = SPIN_HAND.torque_limit
        return spaces.Box(-limit, limit, shape=(4,), dtype=np.float64)

    def command(self, action: Action, computed: Any) -> Any:
        return action

    def potential(self, params: SpinTrial, plant: SpinDiskPlant) -> Potential:
        start, target = plant.disk_angle, math.radians(params.target_deg)

        def phi() -> float:
            return -min(1.0, abs(plant.disk_angle - start - target) / target)

        return phi

    def controller(self, params: SpinTrial) -> Any:
        return build_controller(params)

    def expert_command(self, controller: Any, obs: Mapping[str, Any], first: bool) -> Action:
        frame = None
        if int(obs["camera_valid"]):
            frame = (int(obs["camera_frame_ns"]), float(obs["camera"][0]))
        tau, _ = controller.update(int(obs["time_ns"]), np.asarray(obs["joints"], dtype=np.float64), frame)
        return np.asarray(tau, dtype=np.float64)


class SpinEnv(RegraspEnv):
    """The disk spin's environment (:mod:`regrasp.envs.spin`)."""

    strategy = SpinStrategy()
