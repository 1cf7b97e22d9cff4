"""The in-hand regrasp on the wall clock (:mod:`regrasp.experiments.realtime_plant`): the
trial's plant, encoders and camera as :func:`.trial.run_trial` builds them, stepped by
the plant server, its controller in the host (``regrasp-host --strategy inhand``).

Sample payload: the encoder readings (4), whether a camera estimate is visible, and the
newest one (exposure time in plant time, x, y, theta); command payload: the torques (4),
the controller's phase index, its references (4) (``crates/host/src/strategy/inhand.rs``).
The lockstep trial's command delay line is not modelled here: the transport is the delay.
A safe stop of the host zeroes the torques (the drives' rest)."""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.inhand import sensing
from regrasp.experiments.inhand.config import InHandTrial
from regrasp.experiments.inhand.result import SERIES, judged
from regrasp.experiments.inhand.trial import _fill_truth, build_plant
from regrasp.experiments.lockstep import Recorder
from regrasp.sensors.image_moments import ImageMoments

__all__ = ["InHandRealtime", "realtime_trial"]

Array = npt.NDArray[np.float64]


#: The controller's counters where no host report came (``regrasp plant serve`` alone):
#: phase times NaN (-1), counts -1.
_NO_DIAGNOSTICS = {
    "phase_start_ns": {p: -1 for p in ("grasping", "rotating", "releasing", "catching", "holding", "fault")},
    "release_theta_obj": float("nan"),
    "singular_ticks": -1,
}


class _HostDiagnostics:
    """The host's report of its controller, where the judge's record asks the
    controller (``diagnostics()``)."""

    def __init__(self, diagnostics: Mapping[str, Any]) -> None:
        self._diagnostics = diagnostics

    def diagnostics(self) -> Mapping[str, Any]:
        return self._diagnostics


class InHandRealtime:
    """One in-hand trial for the plant server (:class:`~regrasp.experiments.realtime_plant.RealtimeTrial`)."""

    period_ns = sensing.CONTROL_PERIOD_NS

    def __init__(self, trial: InHandTrial, seed: int) -> None:
        if trial.engine != "mujoco":
            raise ValueError(f"engine must be 'mujoco' on the wall clock, got {trial.engine!r}")
        self.trial = trial
        plant_rng, camera_rng, encoder_rng = trial_rngs(seed, 3)
        self.plant, (x0, y0, self.th0) = build_plant(trial, plant_rng)
        self.plant.place((x0, y0), self.th0, trial.setting.cog_x + trial.setting.grasp_offset)
        self.encoders = sensing.joint_encoders(trial, encoder_rng)
        self.renderer = ImageMoments(self.plant.model, self.plant.data) if trial.camera.mode == "image" else None
        self.camera = sensing.camera(trial, camera_rng, self.plant.hand.tip_radius, self.renderer)
        self._expose = sensing.exposure(self.camera, self.plant, self.plant.fingers)
        self.grasp_ns = int(round(trial.controller.grasp_duration * 1e9))
        total_ns = self.grasp_ns + int(round(trial.duration * 1e9))
        self.steps = total_ns // self.period_ns + 1
        self.recorder = Recorder(SERIES, self.steps)
        self._qpos = np.empty((self.steps, self.plant.model.nq))
        self._qvel = np.empty((self.steps, self.plant.model.nv))
        self._estimate: tuple[int, float, float, float] | None = None
        # The camera's release instants: rtloop's floor(j * 1e9 / fps) (an exact rational rate).
        self._frame_ns = Fraction(10**9) / Fraction(str(trial.camera.fps))
        self._next_frame = 0
        self._expose_due(0)

    def _expose_due(self, t_ns: int) -> None:
        """Exposes every frame due at or before ``t_ns`` (the plant is at ``t_ns``)."""
        while int(self._next_frame * self._frame_ns) <= t_ns:
            self._expose(int(self._next_frame * self._frame_ns))
            self._next_frame += 1

    def native_config(self) -> Mapping[str, Any]:
        return self.trial.native_controller_config(self.trial.object.size)

    def apply(self, command: Array | None, safe_stop: bool) -> None:
        self.plant.set_torque(np.zeros(4) if safe_stop or command is None else command[:4])

    def measure(self, k: int, t_ns: int, payload: Array) -> None:
        payload[:4] = self.encoders.read(t_ns, self.plant.joint_positions())
        self._estimate = sensing.estimate_of(self.camera.latest(t_ns))
        if self._estimate is None:
            payload[4:9] = (0.0, 0.0, np.nan, np.nan, np.nan)
        else:
            payload[4:9] = (1.0, *self._estimate)

    def record(self, k: int, t_ns: int, command: Array | None) -> None:
        self._qpos[k] = self.plant.data.qpos
        self._qvel[k] = self.plant.data.qvel
        row = self.recorder.rows[k]
        row[0] = (t_ns - self.grasp_ns) * 1e-9
        row[self.recorder.columns("tau_left1", 4)] = np.zeros(4) if command is None else command[:4]
        seen = self._estimate[1:] if self._estimate is not None else (np.nan,) * 3
        phase = np.nan if command is None else command[4]
        row[self.recorder.columns("phase", 7)] = (phase, *self.plant.finger_forces_pair(), *seen, np.nan)

    def advance(self, t_ns: int, t_next_ns: int) -> None:
        while (frame := int(self._next_frame * self._frame_ns)) <= t_next_ns:
            self.plant.advance(frame)
            self._expose_due(frame)
        self.plant.advance(t_next_ns)

    def finished(self) -> bool:
        return False  # the in-hand trial runs its full duration

    def result(self, steps: int, host: Mapping[str, Any]) -> TrialResult:
        if self.renderer is not None:
            self.renderer.close()
        _fill_truth(self.recorder, self.plant, self._qpos[:steps], self._qvel[:steps], self.th0)
        series = self.recorder.series(steps)
        controller = _HostDiagnostics(host.get("diagnostics") or _NO_DIAGNOSTICS)
        return judged(series, self.trial, controller, self.grasp_ns, self.camera)  # type: ignore[arg-type]


def realtime_trial(trial: InHandTrial, seed: int) -> InHandRealtime:
    """The plug-in's :class:`~regrasp.experiments.realtime_plant.RealtimeSupport` trial."""
    return InHandRealtime(trial, seed)
