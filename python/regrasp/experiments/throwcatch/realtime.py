"""The throw and catch on the wall clock (:mod:`regrasp.experiments.realtime_plant`): the
trial's scene, encoders, camera, record and judge as :func:`.trial.run_trial` builds them,
stepped by the plant server, its controller in the host (``regrasp-host --strategy
throwcatch``).

Sample payload: the arm's encoder positions and velocities (6 + 6, their latency and
noise as in the lockstep trial), whether a pose estimate is visible, the newest one
(exposure time in plant time, position, quaternion w x y z); command payload: the motor
torques (6), the jaw target, the phase index, the joint reference (6)
(``crates/host/src/strategy/throwcatch.rs``). The camera is exposed at its own instants
(its random phase included) inside each physics step. The host builds the controller's
arm model from the MJCF tree with the trial's parameters (identified, prior or true).

What differs from the lockstep trial: the command delay line is not modelled (the
transport is the delay); the run ends ``judge.hold_time`` after the first command in the
holding phase came (the lockstep trial: after the planned apex, a millisecond or two
earlier), 200 ms after a safe stop of the host (the lockstep refusal's grace; the drives
hold the last command meanwhile, as after a refused tick), or at 4 s; the plan's
samples are not recorded (the host keeps them), the controller's instants are mapped to
the plant's clock by the host's reported offset."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.lockstep import Recorder
from regrasp.experiments.realtime_plant import SAFE_STOP_GRACE_NS, SensorReleases
from regrasp.experiments.throwcatch.config import ThrowCatchTrial
from regrasp.experiments.throwcatch.judge import judge
from regrasp.experiments.throwcatch.trial import (
    CONTROL_PERIOD_NS,
    JOINTS,
    MAX_DURATION_NS,
    PHASES,
    SERIES,
    _add_controller_series,
    _camera,
    _controller_metrics,
    _encoders,
    _quat_about_y,
    _RawState,
    build_controller,
    controller_model,
    controller_parameters,
    initial_grasp,
    start_joints,
)
from regrasp.plants import vx300s
from regrasp.plants.throw_scene import ObjectBody, ThrowScene

__all__ = ["ThrowCatchRealtime", "realtime_trial"]

Array = npt.NDArray[np.float64]
DOF = len(JOINTS)
_HOLDING = PHASES.index("holding")


class _HostController:
    """The host's report of its controller where the trial's metrics ask the controller
    (``diagnostics()``, ``plan()`` for its figures, ``throw_error()``), its instants on
    the plant's clock."""

    def __init__(self, diagnostics: Mapping[str, Any], plant_minus_host_ns: int) -> None:
        d = dict(diagnostics)
        for name in ("throw_start_ns", "release_ns", "apex_ns", "open_command_ns", "close_command_ns"):
            if int(d.get(name, -1)) >= 0:
                d[name] = int(d[name]) + plant_minus_host_ns
        self._d = d

    def diagnostics(self) -> Mapping[str, Any]:
        return self._d

    def plan(self) -> Mapping[str, Any] | None:
        ratio = self._d.get("plan_max_torque_ratio")
        return None if ratio is None else {"stats": {"max_torque_ratio": ratio}}

    def throw_error(self) -> Mapping[str, float] | None:
        error: Mapping[str, float] | None = self._d.get("throw_error")
        return error


#: Where no host report came (``regrasp plant serve`` alone): instants unknown.
_NO_DIAGNOSTICS = {"throw_start_ns": -1, "apex_ns": -1, "close_command_ns": -1, "saturated_ticks": -1}


class ThrowCatchRealtime:
    """One throw for the plant server (:class:`~regrasp.experiments.realtime_plant.RealtimeTrial`)."""

    period_ns = CONTROL_PERIOD_NS

    def __init__(self, trial: ThrowCatchTrial, seed: int) -> None:
        self.trial = trial
        grasp_rng, camera_rng, encoder_rng = trial_rngs(seed, 3)
        o, moved = trial.object, trial.plant
        k = moved.size_scale
        size = (o.size[0] * k, o.size[1] * k, o.size[2] * k)
        self.scene = ThrowScene(ObjectBody(size, o.mass * moved.mass_scale, o.friction * moved.friction_scale))
        q0 = start_joints(self.scene, trial)
        self.grasp0 = initial_grasp(trial, grasp_rng)
        gx, gz, gpitch = self.grasp0
        self.scene.place(q0, (np.array([gx, 0.0, gz]), _quat_about_y(gpitch)))
        self.encoders = _encoders(trial, encoder_rng)
        self.camera = _camera(trial, camera_rng)
        self._frames = SensorReleases(trial.camera.fps, self.camera.offset_ns)
        self.steps = MAX_DURATION_NS // CONTROL_PERIOD_NS + 1
        self.recorder = Recorder(SERIES, self.steps)
        self.raw = _RawState(self.steps, self.scene)
        self._arm_q, self._arm_qd = self.scene.arm_slices()
        self._hold_ns = int(round(trial.judge.hold_time * 1e9))
        self._stop_ns = MAX_DURATION_NS
        self._t_ns = 0
        self._command: Array | None = None
        self._expose_due(0)

    def native_config(self) -> Mapping[str, Any]:
        parameters = controller_parameters(self.trial)
        chain = {
            **vx300s.Vx300s().chain_tree(),
            "parameters": None if parameters is None else parameters.tolist(),
        }
        controller = build_controller(self.trial, controller_model(self.trial))
        return {"chain": chain, "controller": dict(controller.config())}

    def _expose_due(self, t_ns: int) -> None:
        """Exposes every frame due at or before ``t_ns`` (the scene is at ``t_ns``)."""
        while self._frames.next_ns() <= t_ns:
            t = self._frames.take()
            p, q = self.scene.object_pose()
            v, w = self.scene.object_velocity()
            self.camera.expose(t, np.concatenate((p, q)), np.concatenate((v, w)))

    def apply(self, command: Array | None, safe_stop: bool) -> None:
        if safe_stop:
            # The drives hold the last command (the lockstep refusal's rule); the trial ends soon.
            self._stop_ns = min(self._stop_ns, self._t_ns + SAFE_STOP_GRACE_NS)
            return
        if command is None:
            return  # the drives hold what they were given at placing
        self._command = command
        self.scene.set_controls(command[:DOF], float(command[DOF]))
        if int(command[DOF + 1]) == _HOLDING:
            self._stop_ns = min(self._stop_ns, self._t_ns + self._hold_ns)

    def measure(self, k: int, t_ns: int, payload: Array) -> None:
        self._t_ns = t_ns
        d = self.scene.data
        reading = self.encoders.read(t_ns, np.concatenate((d.qpos[self._arm_q], d.qvel[self._arm_qd])))
        payload[: 2 * DOF] = reading
        seen = self.camera.latest(t_ns)
        if seen is None:
            payload[2 * DOF : 2 * DOF + 9] = (0.0, 0.0, *([math.nan] * 7))
        else:
            payload[2 * DOF : 2 * DOF + 9] = (1.0, float(seen[0]), *seen[1][:7])

    def record(self, k: int, t_ns: int, command: Array | None) -> None:
        d, rec = self.scene.data, self.recorder
        row = rec.rows[k]
        row[0] = t_ns * 1e-9
        row[1] = math.nan if self._command is None else self._command[DOF + 1]
        row[2] = float(d.ctrl[self.scene.gripper_actuator])
        row[rec.columns("q_ref_" + JOINTS[0], DOF)] = (
            math.nan if self._command is None else self._command[DOF + 2 : 2 * DOF + 2]
        )
        row[rec.columns("torque_" + JOINTS[0], DOF)] = d.ctrl[self.scene.motor_index]
        self.raw.record(k, d)

    def advance(self, t_ns: int, t_next_ns: int) -> None:
        while (frame := self._frames.next_ns()) <= t_next_ns:
            self.scene.advance(frame)
            self._expose_due(frame)
        self.scene.advance(t_next_ns)

    def finished(self) -> bool:
        return self._t_ns >= self._stop_ns

    def result(self, steps: int, host: Mapping[str, Any]) -> TrialResult:
        trial = self.trial
        self.raw.fill(self.recorder, steps)
        series: dict[str, np.ndarray] = self.recorder.series(steps)
        controller = _HostController(
            host.get("diagnostics") or _NO_DIAGNOSTICS, int(host.get("plant_minus_host_ns") or 0)
        )
        # The plan's samples stay in the host: the figures' plan series are not recorded.
        _add_controller_series(series, controller, self.camera, trial.model_copy(update={"record_plan": False}))  # type: ignore[arg-type]
        verdict = judge(series, trial)
        gx, gz, gpitch = self.grasp0
        metrics = {
            **verdict.metrics(),
            **_controller_metrics(series, controller, trial),  # type: ignore[arg-type]
            "grasp0_x": gx,
            "grasp0_z": gz,
            "grasp0_pitch_deg": math.degrees(gpitch),
            "fault": str(host.get("controller_error") or ""),
        }
        key = {"object": trial.object.name, "model": trial.controller.model}
        return TrialResult(key=key, success=verdict.success, metrics=metrics, failure=verdict.failure, series=series)


def realtime_trial(trial: ThrowCatchTrial, seed: int) -> ThrowCatchRealtime:
    """The plug-in's :class:`~regrasp.experiments.realtime_plant.RealtimeSupport` trial."""
    return ThrowCatchRealtime(trial, seed)
