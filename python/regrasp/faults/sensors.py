"""Faulty sensors: wrappers that change what a camera or an encoder bank delivers over
the spans of their faults, and leave every other reading as the sensor made it (the
sensor itself runs unchanged, so its noise streams do not shift)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from regrasp.faults.spec import CameraFault, EncoderFault

__all__ = ["FaultyCamera", "FaultyEncoder"]

Array = npt.NDArray[np.float64]
Frame = tuple[int, Array]


class _Camera(Protocol):
    def latest(self, t_ns: int) -> Frame | None: ...


class _Encoder(Protocol):
    def read(self, t_ns: int, true_values: Array) -> Array: ...


class FaultyCamera:
    """``camera`` whose :meth:`latest` frames, when exposed in a fault's span, are
    dropped, frozen or NaN (:class:`~regrasp.faults.spec.CameraFault`); other
    attributes are the camera's."""

    def __init__(self, camera: _Camera, faults: Sequence[CameraFault]) -> None:
        self._camera = camera
        self._faults = tuple(faults)
        self._good: Frame | None = None
        self._faulted: set[int] = set()

    @property
    def frames_faulted(self) -> int:
        """Distinct frames (by exposure instant) the controller was given faulted."""
        return len(self._faulted)

    def latest(self, t_ns: int) -> Frame | None:
        seen = self._camera.latest(t_ns)
        if seen is None:
            return None
        exposed, estimate = seen
        fault = next((f for f in self._faults if f.contains(int(exposed))), None)
        if fault is None:
            self._good = seen
            return seen
        self._faulted.add(int(exposed))
        if fault.kind == "drop":
            return self._good
        if fault.kind == "freeze":
            return None if self._good is None else (exposed, self._good[1].copy())
        return exposed, np.full_like(estimate, np.nan)

    def __getattr__(self, name: str) -> Any:
        return getattr(self._camera, name)


class FaultyEncoder:
    """``encoder`` whose readings in a fault's span get a spike or stay stuck
    (:class:`~regrasp.faults.spec.EncoderFault`); other attributes are the encoder's."""

    def __init__(self, encoder: _Encoder, faults: Sequence[EncoderFault]) -> None:
        self._encoder = encoder
        self._faults = tuple(faults)
        self._stuck: dict[int, float] = {}
        self.readings_faulted = 0
        """Readings changed by a fault."""

    def read(self, t_ns: int, true_values: Array) -> Array:
        reading = self._encoder.read(t_ns, true_values)
        active = [(i, f) for i, f in enumerate(self._faults) if f.contains(t_ns)]
        if not active:
            return reading
        reading = np.array(reading, dtype=float)
        for i, fault in active:
            if fault.channel >= reading.shape[0]:
                raise ValueError(
                    f"faults.encoders[{i}].channel must be < {reading.shape[0]} (the encoder bank's channels), "
                    f"got {fault.channel}"
                )
            if fault.kind == "spike":
                reading[fault.channel] += fault.offset
            else:
                reading[fault.channel] = self._stuck.setdefault(i, float(reading[fault.channel]))
        self.readings_faulted += 1
        return reading

    def __getattr__(self, name: str) -> Any:
        return getattr(self._encoder, name)
