"""``regrasp/FourFinger-v0``: the four-finger regrasp and lift (:mod:`regrasp.experiments.fourfinger`).

Observation (``Dict``): ``time_ns`` (loop time, ns; one tick is 2 ms), ``joints`` (13:
the thumb's 4, then index, middle, ring with 3 each; rad, the encoders' readings) and
``tip_forces`` (4 x 3: each fingertip F/T sensor's force, N, in its sensor frame; noisy,
quantised, saturating at ``force_range``: the space's bounds, ``force_latency_ms`` late). Action (``Box(13)``): the joint
torques (N m), bounded by the hand's torque limit. Shaping potential: minus the pipe's
distance from its reference (its start position carried by the lift's minimum-jerk
reference; the start itself for a regrasp) over 10 mm (ground truth).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces

from regrasp._native import FourFingerController
from regrasp.core.trial import TrialResult
from regrasp.envs.base import RegraspEnv
from regrasp.envs.strategy import Action, Observation, Potential, Strategy, time_space, vector
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.fourfinger.config import FourFingerTrial
from regrasp.experiments.fourfinger.reference import reference_position
from regrasp.experiments.fourfinger.trial import CONTROL_PERIOD_NS, build_controller, run_trial
from regrasp.plants.four_finger_hand import FourFingerPlant, HandParameters, PipeParameters, build_model

__all__ = ["FourFingerEnv", "FourFingerStrategy"]

SCALE = 0.01  # m


class FourFingerStrategy(Strategy):
    experiment = "fourfinger"
    env_id = "regrasp/FourFinger-v0"
    fixed_length = True
    view = (0.0, 0.0, 0.1, 0.45, -25.0, 135.0)

    def run(self, params: FourFingerTrial, seed: int, hook: ControlHook) -> TrialResult:
        return run_trial(params, seed, hook=hook)

    def control_period_ns(self, params: FourFingerTrial) -> int:
        return CONTROL_PERIOD_NS

    def time_limit_ns(self, params: FourFingerTrial) -> int:
        return int(round(params.duration * 1e9 / CONTROL_PERIOD_NS)) * CONTROL_PERIOD_NS

    def observation_space(self, params: FourFingerTrial) -> spaces.Dict:
        span = params.config.sensors.force_range  # the sensors saturate there
        forces = spaces.Box(-span, span, shape=(4, 3), dtype=np.float64)
        return spaces.Dict({"time_ns": time_space(), "joints": vector(13), "tip_forces": forces})

    def observation(self, t_ns: int, measurements: tuple[Any, ...]) -> Observation:
        joints, tips = measurements
        return {
            "time_ns": np.array(t_ns, dtype=np.int64),
            "joints": np.array(joints, dtype=np.float64),
            "tip_forces": np.array(tips, dtype=np.float64).reshape(4, 3),
        }

    def action_space(self, params: FourFingerTrial) -> spaces.Box:
        limit = HandParameters().torque_limit
        return spaces.Box(-limit, limit, shape=(13,), dtype=np.float64)

    def command(self, action: Action, computed: Any) -> Any:
        return action

    def potential(self, params: FourFingerTrial, plant: FourFingerPlant) -> Potential:
        start, _ = plant.pipe_pose()

        def phi() -> float:
            position, _ = plant.pipe_pose()
            error = position - start - reference_position(params, plant.time)
            return -min(1.0, float(np.linalg.norm(error)) / SCALE)

        return phi

    def controller(self, params: FourFingerTrial) -> FourFingerController:
        """The trial's controller on the nominal pipe's model (the fingers' chains do not
        depend on the pipe)."""
        o, hand = params.config.object, HandParameters()
        pipe = PipeParameters(mass=o.mass, diameter=o.diameter, length=o.length, friction=o.friction)
        return build_controller(params, build_model(hand, pipe), hand)

    def expert_command(self, controller: FourFingerController, obs: Mapping[str, Any], first: bool) -> Action:
        t_ns = int(obs["time_ns"])
        joints, tips = np.asarray(obs["joints"], dtype=np.float64), np.asarray(obs["tip_forces"], dtype=np.float64)
        if first:
            controller.reset(t_ns, joints, tips)
        return controller.update(t_ns, joints, tips)


class FourFingerEnv(RegraspEnv):
    """The four-finger regrasp's environment (:mod:`regrasp.envs.fourfinger`)."""

    strategy = FourFingerStrategy()
