"""The disk spin on the wall clock (:mod:`regrasp.experiments.realtime_plant`): the trial's
plant, encoders, camera and judge as :func:`.trial.run_trial` builds them, stepped by the
plant server, its controller (the learned spin or the gaiting baseline) in the host
(``regrasp-host --strategy spin``, the method named in its config).

Sample payload: the four joint encoders, whether a camera frame is visible, the newest
one (exposure time in plant time, the tag's angle); command payload: the torques (4), the
phase index, the joint reference (4) (``crates/host/src/strategy/spin.rs``). The camera
is exposed at its own instants (``fps`` from 0, as the lockstep loop's sensor task)
inside each physics step.

What differs from the lockstep trial: the run ends ``hold_time`` after the first command
in the hold phase came (one transport delay after the lockstep trial's rule), or 200 ms
after a safe stop of the host (the torques zero meanwhile: the drives at rest), or at
``max_duration``."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
import numpy.typing as npt

from regrasp import _native
from regrasp.core.seeds import trial_rngs
from regrasp.core.trial import TrialResult
from regrasp.experiments.lockstep import Recorder
from regrasp.experiments.realtime_plant import SAFE_STOP_GRACE_NS, SensorReleases
from regrasp.experiments.spin.config import SpinTrial
from regrasp.experiments.spin.demonstrations import ENCODER_COUNTS
from regrasp.experiments.spin.judge import judge
from regrasp.experiments.spin.trial import (
    CONTROL_PERIOD_NS,
    SERIES,
    DiskTagEstimator,
    _disk,
    _plant_hand,
    _tangential_forces,
    build_controller,
)
from regrasp.plants.spin_disk import CONTACT_WIDTH, SpinDiskPlant
from regrasp.sensors.encoders import Encoder, counts_resolution
from regrasp.sensors.pose_camera import PoseCamera

__all__ = ["SpinRealtime", "realtime_trial"]

Array = npt.NDArray[np.float64]


class SpinRealtime:
    """One spin (or gaiting) trial for the plant server
    (:class:`~regrasp.experiments.realtime_plant.RealtimeTrial`)."""

    period_ns = CONTROL_PERIOD_NS

    def __init__(self, params: SpinTrial, seed: int) -> None:
        self.params = params
        r_plant, r_angle, r_encoder, r_camera = trial_rngs(seed, 4)
        self.friction = float(r_plant.uniform(*params.friction))
        self.damping = float(r_plant.uniform(*params.bearing_damping))
        self.phi0 = math.radians(float(r_angle.uniform(*params.initial_angle_deg)))
        self.plant = SpinDiskPlant(hand=_plant_hand(params), disk=_disk(params, self.friction, self.damping))
        self.hand = _native.SpinHand()
        clearance = float(params.controller.get("open_clearance", 0.012))
        self.plant.place(self.hand.pose(self.hand.contact_radius + clearance, 0.0), self.phi0)
        self.encoders = Encoder(
            counts_resolution(ENCODER_COUNTS), 4, noise_std=params.encoder_noise_counts, rng=r_encoder
        )
        self.camera = PoseCamera(
            DiskTagEstimator(math.radians(params.camera_noise_deg), r_camera),
            fps=params.fps,
            latency_ns=int(round(params.latency * 1e9)),
        )
        self._frames = SensorReleases(params.fps)
        self.steps = int(params.max_duration * 1e9 / CONTROL_PERIOD_NS) + 2
        self.recorder = Recorder(SERIES, self.steps)
        self.contacts = np.full((self.steps, CONTACT_WIDTH), np.nan) if params.record else None
        self.tips = np.full((self.steps, 2, 2), np.nan) if params.record else None
        self._hold = type(build_controller(params)).PHASES.index("hold")
        self._stop_ns = self.steps * CONTROL_PERIOD_NS
        self._t_ns = 0
        self._command: Array | None = None
        self._reading = np.zeros(4)
        self._frame_angle = math.nan
        self._expose_due(0)

    def native_config(self) -> Mapping[str, Any]:
        return {"method": self.params.method, "controller": dict(self.params.controller)}

    def _expose_due(self, t_ns: int) -> None:
        while self._frames.next_ns() <= t_ns:
            self.camera.expose(self._frames.take(), np.array([self.plant.disk_angle]))

    def apply(self, command: Array | None, safe_stop: bool) -> None:
        if safe_stop:
            self.plant.set_torques(np.zeros(4))
            self._command = None
            self._stop_ns = min(self._stop_ns, self._t_ns + SAFE_STOP_GRACE_NS)
            return
        if command is None:
            return
        self._command = command
        self.plant.set_torques(command[:4])
        if int(command[4]) == self._hold:
            self._stop_ns = min(self._stop_ns, self._t_ns + int(round(self.params.hold_time * 1e9)))

    def measure(self, k: int, t_ns: int, payload: Array) -> None:
        self._t_ns = t_ns
        self._reading = self.encoders.read(t_ns, self.plant.joint_positions)
        payload[:4] = self._reading
        seen = self.camera.latest(t_ns)
        self._frame_angle = float(seen[1][0]) if seen is not None else math.nan
        payload[4:7] = (0.0, 0.0, math.nan) if seen is None else (1.0, float(seen[0]), self._frame_angle)

    def record(self, k: int, t_ns: int, command: Array | None) -> None:
        rec, plant = self.recorder, self.plant
        row = rec.rows[k]
        row[0] = t_ns * 1e-9
        row[1] = math.nan if self._command is None else self._command[4]
        row[2] = math.degrees(plant.disk_angle - self.phi0)
        row[3] = plant.disk_rate
        row[rec.columns("q0", 4)] = plant.joint_positions
        row[rec.columns("tau0", 4)] = np.zeros(4) if self._command is None else self._command[:4]
        row[rec.columns("enc0", 4)] = self._reading
        row[rec.column("camera_angle")] = self._frame_angle
        if self.contacts is not None and self.tips is not None:
            self.contacts[k] = plant.contact_sensors()
            self.tips[k] = plant.tip_centers()

    def advance(self, t_ns: int, t_next_ns: int) -> None:
        t = t_ns
        while (frame := self._frames.next_ns()) <= t_next_ns:
            self.plant.advance(t, frame)
            t = frame
            self._expose_due(frame)
        self.plant.advance(t, t_next_ns)

    def finished(self) -> bool:
        return self._t_ns >= self._stop_ns

    def result(self, steps: int, host: Mapping[str, Any]) -> TrialResult:
        params = self.params
        series = self.recorder.series(steps)
        if self.contacts is not None and self.tips is not None:
            series.update(_tangential_forces(self.hand, self.contacts[:steps], self.tips[:steps]))
        verdict = judge(
            series["t"],
            np.radians(series["disk_deg"]),
            series["disk_rate"],
            self.plant.touching(),
            math.radians(params.target_deg),
            math.radians(params.tolerance_deg),
        )
        diagnostics = host.get("diagnostics") or {}
        catch_time = diagnostics.get("catch_time")  # s of the host's clock: mapped to the plant's
        offset_s = int(host.get("plant_minus_host_ns") or 0) * 1e-9
        metrics: dict[str, bool | int | float | str] = {
            **verdict.metrics(),
            "friction": self.friction,
            "bearing_damping": self.damping,
            "initial_angle_deg": math.degrees(self.phi0),
            "steps": int(diagnostics.get("steps", -1)),
            "catch_time": math.nan if catch_time is None else float(catch_time) + offset_s,
        }
        return TrialResult(
            key={"method": params.method, "target_deg": params.target_deg},
            success=verdict.success,
            metrics=metrics,
            failure=verdict.failure,
            series=series if params.record else {},
        )


def realtime_trial(params: SpinTrial, seed: int) -> SpinRealtime:
    """The plug-in's :class:`~regrasp.experiments.realtime_plant.RealtimeSupport` trial."""
    return SpinRealtime(params, seed)
