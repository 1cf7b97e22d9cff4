"""Force sensors: the one model of a fingertip (or pad) force sensor.

A :class:`ForceSensor` is a bank of ``width`` single-axis force sensors (the normal force
of a fingertip or a jaw pad, N). A reading saturates at ``±range_n``, gets Gaussian
noise of ``noise_std`` N on the signal and is quantised to ``resolution`` N by the
converter; it becomes visible ``latency_ns`` after it was taken. The converter is an
:class:`regrasp.sensors.encoders.Encoder` (``noise_at="signal"``), so the quantisation,
the noise and the latency are those of the encoder model, and a force sensor is read
like one: ``read(t_ns, true_forces)`` at the rate of the task that reads it.

The four-finger and disk-spin controllers read fingertip forces through these; the
judges read the plants' true contact forces.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from regrasp._native import SensorBank
from regrasp.sensors.encoders import Encoder

__all__ = ["ForceSensor"]

Array = npt.NDArray[np.float64]


class ForceSensor:
    """Saturating, noisy, quantised, delayed force readings (module docs).

    Args:
        width: how many sensors.
        resolution: one count of the converter (N, > 0).
        range_n: the reading saturates at ``±range_n`` (N, > 0).
        noise_std: standard deviation of the noise (N, >= 0).
        latency_ns: sample to visibility (>= 0).
        capacity: samples the delay line keeps (see :class:`Encoder`).
        rng: the generator of the noise.
        noise_block: samples whose noise is drawn at once (see :class:`Encoder`).
    """

    def __init__(
        self,
        width: int,
        *,
        resolution: float,
        range_n: float,
        noise_std: float = 0.0,
        latency_ns: int = 0,
        capacity: int = 4,
        rng: np.random.Generator | None = None,
        noise_block: int = 1,
    ) -> None:
        if not np.isfinite(range_n) or range_n <= 0:
            raise ValueError(f"range_n must be finite and > 0 (N), got {range_n}")
        if not np.isfinite(noise_std) or noise_std < 0:
            raise ValueError(f"noise_std must be finite and >= 0 (N), got {noise_std}")
        if not np.isfinite(resolution) or resolution <= 0:
            raise ValueError(f"resolution must be finite and > 0 (N), got {resolution}")
        self.range_n = float(range_n)
        self._converter = Encoder(
            resolution,
            width,
            range=self.range_n,
            noise_std=noise_std / resolution,
            noise_at="signal",
            latency_ns=latency_ns,
            capacity=capacity,
            rng=rng,
            noise_block=noise_block,
        )

    @property
    def resolution(self) -> float | Array:
        """One count of the converter (N)."""
        return self._converter.resolution

    @property
    def bank(self) -> SensorBank:
        """The converter's native bank (a native tick kernel copies it)."""
        return self._converter.bank

    def predrawn_noise(self, samples: int) -> Array | None:
        """The converter's noise of the next ``samples`` readings, for a native tick kernel
        (:meth:`Encoder.predrawn_noise <regrasp.sensors.encoders.Encoder.predrawn_noise>`)."""
        return self._converter.predrawn_noise(samples)

    def read(self, t_ns: int, true_forces: Array) -> Array:
        """Samples ``true_forces`` (N, shape ``(width,)``) at ``t_ns``; returns the newest
        reading visible then."""
        return self._converter.read(t_ns, true_forces)
