"""``regrasp/Scoop-v0``: the high-speed scoop (:mod:`regrasp.experiments.scoop`).

Observation (``Dict``): ``time_ns`` (loop time, ns) and ``encoders`` (4 motor angles:
thumb m0, m1, finger m0, m1; rad, quantised and noisy, ``encoder_latency_samples``
ticks late). Action (``Box(6)``): the four motor torques (N m, bounded by the trial's
``torque_limit``), then the arm's reference: the carriage height ``arm_z`` (m, from
its start height; bounded by +-ARM_Z_RANGE) and its velocity ``arm_v`` (m/s, +-ARM_V_RANGE),
which the slide's stiff servo tracks. Shaping potential: the card's lowest corner's
height above the table over ``min_lift``, capped at 1, minus 1 (ground truth).

The episode ends when the experiment's controller, run beside the policy on the same
readings, reaches its phase ``done`` or ``missed`` (the trial's rule), or at 1 s.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces

from regrasp._native import ScoopController
from regrasp.core.trial import TrialResult
from regrasp.envs.base import RegraspEnv
from regrasp.envs.strategy import Action, Observation, Potential, Strategy, time_space, vector
from regrasp.experiments.control_hook import ControlHook
from regrasp.experiments.scoop.config import ScoopTrial
from regrasp.experiments.scoop.trial import MAX_DURATION_S, run_trial
from regrasp.plants.scoop_gripper import ScoopGripperPlant

__all__ = ["ARM_V_RANGE", "ARM_Z_RANGE", "ScoopEnv", "ScoopStrategy"]

#: The carriage reference's range (m from the start height): the plant's slide has no
#: stop; the quick campaign's references stay under 0.08 m (and 0.4 m/s).
ARM_Z_RANGE = 0.5
#: The carriage reference velocity's range (m/s).
ARM_V_RANGE = 5.0


class ScoopStrategy(Strategy):
    experiment = "scoop"
    env_id = "regrasp/Scoop-v0"
    view = (0.0, 0.0, 0.03, 0.3, -10.0, 90.0)

    def run(self, params: ScoopTrial, seed: int, hook: ControlHook) -> TrialResult:
        return run_trial(params, seed, hook=hook)

    def control_period_ns(self, params: ScoopTrial) -> int:
        return round(1e9 / params.control_rate)

    def time_limit_ns(self, params: ScoopTrial) -> int:
        return int(MAX_DURATION_S * params.control_rate) * self.control_period_ns(params)

    def observation_space(self, params: ScoopTrial) -> spaces.Dict:
        return spaces.Dict({"time_ns": time_space(), "encoders": vector(4)})

    def observation(self, t_ns: int, measurements: tuple[Any, ...]) -> Observation:
        return {"time_ns": np.array(t_ns, dtype=np.int64), "encoders": np.array(measurements[0], dtype=np.float64)}

    def action_space(self, params: ScoopTrial) -> spaces.Box:
        limit = params.torque_limit
        high = np.array([limit] * 4 + [ARM_Z_RANGE, ARM_V_RANGE])
        return spaces.Box(-high, high, dtype=np.float64)

    def command(self, action: Action, computed: Any) -> Any:
        return action[:4], float(action[4]), float(action[5]), computed[3]

    def potential(self, params: ScoopTrial, plant: ScoopGripperPlant) -> Potential:
        def phi() -> float:
            lowest = float(plant.height_above_table(plant.card_corners()).min())
            return min(1.0, max(0.0, lowest) / params.min_lift) - 1.0

        return phi

    def controller(self, params: ScoopTrial) -> ScoopController:
        return ScoopController(params.plan)

    def expert_command(self, controller: ScoopController, obs: Mapping[str, Any], first: bool) -> Action:
        torque, arm_z, arm_v, _phase = controller.update(int(obs["time_ns"]), np.asarray(obs["encoders"]))
        return np.append(torque, (arm_z, arm_v))


class ScoopEnv(RegraspEnv):
    """The scoop's environment (:mod:`regrasp.envs.scoop`)."""

    strategy = ScoopStrategy()
