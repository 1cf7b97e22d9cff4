"""The four-finger hand on the wall clock (:mod:`regrasp.experiments.realtime_plant`): the
trial's plant, encoders, F/T sensors, record and judge as :func:`.trial.run_trial` builds
them (:func:`.trial.build`), stepped by the plant server every 2 ms (two 1 ms physics
steps, the fixture released at ``release_time``), its controller in the host
(``regrasp-host --strategy fourfinger --period-us 2000``).

Its messages are the one longer layout of the transport, 26 f64 (256 bytes): the sample
carries the 13 joint encoders and the four F/T sensors' force channels (4 x 3: 25
values, one more than the default 24), the command the 13 torques, the phase index and
the 12 grasping parameters (reference and measured) the record keeps
(``crates/host/src/strategy/fourfinger.rs``). The host builds the four fingertip chains
from the hand's MJCF tree and takes the controller's config in force (the nominal pipe).

What differs from the lockstep trial: the command acts when it arrives (the transport is
the delay); a safe stop of the host zeroes the torques (the drives at rest) for the rest
of the trial, which the judge counts as stopped, as the lockstep loop's safe stop."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.core.trial import TrialResult
from regrasp.experiments.fourfinger import judge
from regrasp.experiments.fourfinger.config import FourFingerTrial
from regrasp.experiments.fourfinger.trial import CONTROL_PERIOD_NS, PHYSICS_STEP_NS, RAW, build, series_of
from regrasp.experiments.lockstep import Recorder
from regrasp.models import mjcf_tree
from regrasp.plants.four_finger_hand import FINGER_NAMES, TRUTH_WIDTH

__all__ = ["FourFingerRealtime", "realtime_trial"]

Array = npt.NDArray[np.float64]
JOINTS = 13


class FourFingerRealtime:
    """One four-finger trial for the plant server
    (:class:`~regrasp.experiments.realtime_plant.RealtimeTrial`)."""

    period_ns = CONTROL_PERIOD_NS

    def __init__(self, p: FourFingerTrial, seed: int) -> None:
        self.p, self.seed = p, seed
        self.b = build(p, seed)
        self.plant = self.b.plant
        self.steps = int(round(p.duration * 1e9 / CONTROL_PERIOD_NS))
        self.recorder = Recorder(RAW, self.steps)
        self._release_ns = round(p.config.release_time * 1e9)
        self._strength = p.config.plant.actuator_scale
        self._command: Array | None = None
        self._stopped = False
        self._joints = np.zeros(JOINTS)
        self._tip = np.zeros(12)
        rec = self.recorder
        self._c = {
            "pipe": rec.columns("pipe_qpos0", 7),
            "truth": rec.columns("truth0", TRUTH_WIDTH),
            "q": rec.columns("q0", JOINTS),
            "h": rec.columns("href0_0", 12),
            "ft": rec.columns("ft0_x", 12),
            "tau": rec.columns("tau0", JOINTS),
        }

    def native_config(self) -> Mapping[str, Any]:
        return {
            "tree": mjcf_tree(self.plant.model),
            "base_body": "world",
            "tips": [f"{name}_ft" for name in FINGER_NAMES],
            "controller": dict(self.b.controller.config()),
        }

    def apply(self, command: Array | None, safe_stop: bool) -> None:
        if safe_stop:
            self._stopped = True
            self._command = None
            self.plant.command(np.zeros(JOINTS))
            return
        if command is None or self._stopped:
            return
        self._command = command
        torque = command[:JOINTS]
        self.plant.command(torque if self._strength == 1.0 else torque * self._strength)

    def measure(self, k: int, t_ns: int, payload: Array) -> None:
        data = self.plant.data
        self._joints = self.b.encoders.read(t_ns, data.qpos[self.plant.joint_slice])
        self._tip = self.b.forces.read(t_ns, data.sensordata[self.plant.force_slice]).ravel()
        payload[:JOINTS] = self._joints
        payload[JOINTS : JOINTS + 12] = self._tip
        payload[JOINTS + 12 :] = 0.0

    def record(self, k: int, t_ns: int, command: Array | None) -> None:
        data, c, plant = self.plant.data, self._c, self.plant
        row = self.recorder.rows[k]
        row[c["pipe"]] = data.qpos[plant.pipe_qpos : plant.pipe_qpos + 7]
        row[c["truth"]] = data.sensordata[plant.truth_index]
        row[c["q"]] = self._joints
        row[c["h"]] = np.nan if self._command is None else self._command[JOINTS + 1 : JOINTS + 13]
        row[c["ft"]] = self._tip
        row[c["tau"]] = 0.0 if self._command is None else self._command[:JOINTS]

    def advance(self, t_ns: int, t_next_ns: int) -> None:
        if t_ns < self._release_ns <= t_next_ns:
            self.plant.release()
        steps = (t_next_ns - t_ns) // PHYSICS_STEP_NS
        if steps:
            self.plant.advance(steps)

    def finished(self) -> bool:
        return False  # the trial runs its duration

    def result(self, steps: int, host: Mapping[str, Any]) -> TrialResult:
        p = self.p
        series = series_of(p, self.recorder.rows[:steps])
        stopped = self._stopped or host.get("stop") == "fault"
        verdict = judge.verdict(p, series, stopped=stopped)
        key = {
            "kind": "lift" if p.lift else "regrasp",
            "from": "".join(str(f + 1) for f in p.initial),
            "to": "".join(str(f + 1) for f in p.final),
            "mode": p.mode,
            "randomised": p.randomise,
            "seed": self.seed,
        }
        metrics = {
            "mass": self.b.mass,
            "friction": self.b.friction,
            "grasp_force_n": p.config.grasp_force,
            **verdict.metrics(),
        }
        return TrialResult(key=key, success=verdict.success, metrics=metrics, failure=verdict.failure, series=series)


def realtime_trial(p: FourFingerTrial, seed: int) -> FourFingerRealtime:
    """The plug-in's :class:`~regrasp.experiments.realtime_plant.RealtimeSupport` trial."""
    return FourFingerRealtime(p, seed)
