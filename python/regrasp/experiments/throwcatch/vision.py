"""Asynchronous vision feedback between throws ("Dynamic Regrasping with Asynchronous
Vision Feedback using a Minimalist Robotic System", section III-C).

The controller measures, per throw, the object's start pose (the mean of a few frames
while it rests in the gripper) and its apex pose (the frame exposed nearest the planned
apex), and computes ``e_throw`` from them (``ThrowCatchController.throw_error``). Between
throws the residual policy moves the aim of the next throw by a fraction of the error in
x, z and the rotation about y (``regrasp._native.refine_residual``, in Rust with the
controller). This module strings the iterations together.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from regrasp._native import refine_residual
from regrasp.experiments.throwcatch.config import RefinementSection

Residual = tuple[float, float, float]
ZERO: Residual = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class VisionError:
    """The correctable part of ``e_throw``: x and z (m) and pitch (rad) in the throw frame."""

    x: float
    z: float
    pitch: float

    @property
    def seen(self) -> bool:
        """Whether the camera gave both poses (a throw that faulted has no apex frame)."""
        return all(math.isfinite(v) for v in (self.x, self.z, self.pitch))

    @classmethod
    def from_metrics(cls, metrics: Mapping[str, object]) -> VisionError:
        """From a trial's metrics; a trial that raised stores no vision error (empty
        fields), which reads as unseen, so the residual stays as it was."""
        return cls(*(_metric(metrics, k) for k in ("vision_ex", "vision_ez", "vision_epitch")))


def _metric(metrics: Mapping[str, object], key: str) -> float:
    value = metrics.get(key, "")
    return math.nan if value in ("", None) else float(value)  # type: ignore[arg-type]


def next_residual(residual: Residual, error: VisionError, spec: RefinementSection) -> Residual:
    """The residual of the next throw: unchanged when the camera missed the apex."""
    if not error.seen:
        return residual
    return refine_residual(
        residual,
        (error.x, error.z, error.pitch),
        gain=spec.gain,
        max_translation=spec.max_translation,
        max_pitch=math.radians(spec.max_pitch_deg),
    )


def residuals(errors: Iterable[VisionError], spec: RefinementSection, start: Residual = ZERO) -> list[Residual]:
    """The residual of every throw of a refinement from its measured errors: element k is
    what throw k aimed with; the last is the policy after the final update."""
    out = [start]
    for e in errors:
        out.append(next_residual(out[-1], e, spec))
    return out
