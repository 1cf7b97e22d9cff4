"""``regrasp/InHand-v0``: the in-hand regrasp (:mod:`regrasp.experiments.inhand`).

Observation (``Dict``): ``time_ns`` (loop time, ns; 0 is the start of grasping),
``joints`` (4: left theta1, theta2, right theta1, theta2; rad, the encoders' readings:
quantised, noisy, one period late), the newest visible camera estimate of the cube:
``camera`` (x, y (m), theta (rad)), ``camera_frame_ns`` (its exposure time, ns; -1 before
the first) and ``camera_valid`` (0 or 1). Action (``Box(4)``): the joint torques (N m),
bounded by ``controller.torque_limit`` (the motors' range). Shaping potential: minus the
cube's turn's distance from 90 deg, over 90 deg (the judge's angle, ground truth).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces

from regrasp._native import InHandController
from regrasp.core.trial import TrialResult
from regrasp.envs.base import RegraspEnv
from regrasp.envs.strategy import Action, Observation, Potential, Strategy, camera_observation, camera_space
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.inhand.trial import CONTROL_PERIOD_NS, run_trial
from regrasp.plants.two_finger_hand import TwoFingerHandPlant

__all__ = ["InHandEnv", "InHandStrategy"]


class InHandStrategy(Strategy):
    experiment = "inhand"
    env_id = "regrasp/InHand-v0"
    fixed_length = True
    view = (0.08, 0.0, 0.02, 0.32, -60.0, 180.0)  # the campaign's video's

    def run(self, params: InHandTrial, seed: int, hook: ControlHook) -> TrialResult:
        return run_trial(params, seed, hook=hook)

    def control_period_ns(self, params: InHandTrial) -> int:
        return CONTROL_PERIOD_NS

    def time_limit_ns(self, params: InHandTrial) -> int:
        grasp_ns = int(round(params.controller.grasp_duration * 1e9))
        return grasp_ns + int(round(params.duration * 1e9)) + 1

    def observation_space(self, params: InHandTrial) -> spaces.Dict:
        return camera_space(4, 3)

    def observation(self, t_ns: int, measurements: tuple[Any, ...]) -> Observation:
        joints, estimate = measurements
        seen = None if estimate is None else (estimate[0], estimate[1:])
        return camera_observation(t_ns, joints, seen, 3)

    def action_space(self, params: InHandTrial) -> spaces.Box:
        limit = params.controller.torque_limit
        return spaces.Box(-limit, limit, shape=(4,), dtype=np.float64)

    def command(self, action: Action, computed: Any) -> Any:
        return action

    def potential(self, params: InHandTrial, plant: TwoFingerHandPlant) -> Potential:
        start = plant.cube_pose()[3]
        theta = [start]

        def phi() -> float:
            yaw = plant.cube_pose()[3]
            theta[0] += (yaw - theta[0] + math.pi) % (2 * math.pi) - math.pi  # unwrapped, as the judge's
            turned = math.degrees(theta[0] - start)
            return -min(1.0, abs(turned - 90.0) / 90.0)

        return phi

    def controller(self, params: InHandTrial) -> InHandController:
        return InHandController(params.native_controller_config(params.object.size))  # type: ignore[arg-type]

    def expert_command(self, controller: InHandController, obs: Mapping[str, Any], first: bool) -> Action:
        t_ns, joints = int(obs["time_ns"]), np.asarray(obs["joints"], dtype=np.float64)
        if first:
            controller.reset(t_ns, joints)
        camera = None
        if int(obs["camera_valid"]):
            c = obs["camera"]
            camera = (int(obs["camera_frame_ns"]), float(c[0]), float(c[1]), float(c[2]))
        return controller.update(t_ns, joints, camera)


class InHandEnv(RegraspEnv):
    """The in-hand regrasp's environment (:mod:`regrasp.envs.inhand`)."""

    strategy = InHandStrategy()
