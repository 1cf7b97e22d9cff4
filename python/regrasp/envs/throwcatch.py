"""``regrasp/ThrowCatch-v0``: the throw and catch (:mod:`regrasp.experiments.throwcatch`).

Observation (``Dict``): ``time_ns`` (loop time, ns), ``joints`` (6, rad) and
``joint_velocities`` (6, rad/s) (the servos' encoders: quantised, noisy, one period
late), the newest visible camera estimate of the object: ``camera`` (position x, y, z
(m), then orientation w, x, y, z), ``camera_frame_ns`` (exposure time, ns; -1 before the
first) and ``camera_valid`` (0 or 1). Action (``Box(7)``): the six motor torques (N m,
bounded by the arm's torque limits) and the jaw target (m, between closed and open).
Shaping potential: minus the distance from the object's centre to the pinch point over
0.2 m (ground truth).

Trials: the experiment's main stage (``ThrowCatchPlugin.sample_specs``: evaluation throws
with randomised grasps, the arm's true model, no residual), ``evaluation_trials`` per
object; the refined campaign's throws come from its stages (pass them as ``trials``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from regrasp._native import ThrowCatchController
from regrasp.campaign.spec import TrialSpec
from regrasp.core.trial import TrialResult
from regrasp.envs.base import RegraspEnv
from regrasp.envs.strategy import Action, Observation, Potential, Strategy, camera_observation, camera_space, vector
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.protocol import Experiment
from regrasp.experiments.throwcatch.config import ThrowCatchConfig, ThrowCatchTrial
from regrasp.experiments.throwcatch.trial import (
    CONTROL_PERIOD_NS,
    MAX_DURATION_NS,
    build_controller,
    controller_model,
    run_trial,
)
from regrasp.plants import vx300s
from regrasp.plants.throw_scene import ThrowScene

__all__ = ["ThrowCatchEnv", "ThrowCatchStrategy"]

REACH = 0.2


class ThrowCatchStrategy(Strategy):
    experiment = "throwcatch"
    env_id = "regrasp/ThrowCatch-v0"
    view = (0.35, 0.0, 0.35, 1.0, -15.0, 90.0)

    def specs(self, experiment: Experiment, config: ThrowCatchConfig) -> Sequence[TrialSpec]:
        return experiment.sample_specs(config, config.evaluation_trials * len(config.objects))

    def run(self, params: ThrowCatchTrial, seed: int, hook: ControlHook) -> TrialResult:
        return run_trial(params, seed, hook=hook)

    def control_period_ns(self, params: ThrowCatchTrial) -> int:
        return CONTROL_PERIOD_NS

    def time_limit_ns(self, params: ThrowCatchTrial) -> int:
        return MAX_DURATION_NS

    def observation_space(self, params: ThrowCatchTrial) -> spaces.Dict:
        return camera_space(6, 7, joint_velocities=vector(6))

    def observation(self, t_ns: int, measurements: tuple[Any, ...]) -> Observation:
        q, qd, estimate = measurements
        seen = None if estimate is None else (estimate[0], np.concatenate((estimate[1], estimate[2])))
        return camera_observation(t_ns, q, seen, 7, joint_velocities=np.array(qd, dtype=np.float64))

    def action_space(self, params: ThrowCatchTrial) -> spaces.Box:
        limits = np.asarray(vx300s.TORQUE_LIMITS, dtype=np.float64)
        jaw = sorted((vx300s.GRIPPER_CLOSED, vx300s.GRIPPER_OPEN))
        return spaces.Box(np.append(-limits, jaw[0]), np.append(limits, jaw[1]), dtype=np.float64)

    def command(self, action: Action, computed: Any) -> Any:
        return action[:6], float(action[6])

    def potential(self, params: ThrowCatchTrial, plant: ThrowScene) -> Potential:
        def phi() -> float:
            position, _ = plant.object_pose()
            pinch, _ = plant.pinch_pose()
            return -min(1.0, float(np.linalg.norm(position - pinch)) / REACH)

        return phi

    def controller(self, params: ThrowCatchTrial) -> ThrowCatchController:
        return build_controller(params, controller_model(params))

    def expert_command(self, controller: ThrowCatchController, obs: Mapping[str, Any], first: bool) -> Action:
        t_ns = int(obs["time_ns"])
        q, qd = np.asarray(obs["joints"], dtype=np.float64), np.asarray(obs["joint_velocities"], dtype=np.float64)
        camera = None
        if int(obs["camera_valid"]):
            c = np.asarray(obs["camera"], dtype=np.float64)
            camera = (int(obs["camera_frame_ns"]), c[:3], c[3:7])
        if first:
            controller.reset(t_ns, q)
        torque, gripper = controller.update(t_ns, q, qd, camera)
        return np.append(torque, gripper)


class ThrowCatchEnv(RegraspEnv):
    """The throw and catch's environment (:mod:`regrasp.envs.throwcatch`)."""

    strategy = ThrowCatchStrategy()
