"""Joint encoders: absolute angle sensors sampled at a fixed rate, quantised to their
resolution, with white noise and a latency of whole samples.

The default is a 14-bit magnetic encoder (2 pi / 16384 = 0.38 mrad per count) read at
1 kHz with one count of noise, the kind a direct-drive joint carries on its motor shaft.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

__all__ = ["EncoderSpec", "JointEncoders"]

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class EncoderSpec:
    """resolution_bits: counts per turn are 2**resolution_bits; noise_counts: standard
    deviation of the white noise in counts; rate: samples per second; latency_samples:
    how many samples old a reading is when the controller gets it."""

    resolution_bits: int = 14
    noise_counts: float = 1.0
    rate: float = 1000.0
    latency_samples: int = 0

    def __post_init__(self) -> None:
        if not 1 <= self.resolution_bits <= 32:
            raise ValueError(f"resolution_bits must be in [1, 32], got {self.resolution_bits}")
        if not (math.isfinite(self.noise_counts) and self.noise_counts >= 0):
            raise ValueError(f"noise_counts must be finite and >= 0, got {self.noise_counts}")
        if not (math.isfinite(self.rate) and self.rate > 0):
            raise ValueError(f"rate must be finite and > 0 Hz, got {self.rate}")
        if self.latency_samples < 0:
            raise ValueError(f"latency_samples must be >= 0, got {self.latency_samples}")

    @property
    def count(self) -> float:
        """One count (rad)."""
        return 2.0 * math.pi / float(2**self.resolution_bits)


class JointEncoders:
    """`n` encoders with one spec, drawing their noise from `rng`."""

    def __init__(self, spec: EncoderSpec, n: int, rng: np.random.Generator) -> None:
        self.spec = spec
        self.n = n
        self._rng = rng
        self._queue: deque[Array] = deque()

    def reset(self) -> None:
        self._queue.clear()

    def read(self, true_angles: Array) -> Array:
        """The reading the controller gets now, given the true angles (n,) now: noise is
        added, the sum quantised to whole counts, and the result delayed by the latency
        (the first readings repeat the first sample)."""
        true_angles = np.asarray(true_angles, dtype=float)
        if true_angles.shape != (self.n,):
            raise ValueError(f"true_angles must have shape ({self.n},), got {true_angles.shape}")
        count = self.spec.count
        noisy = true_angles + self._rng.normal(0.0, self.spec.noise_counts * count, self.n)
        sample = np.round(noisy / count) * count
        self._queue.append(sample)
        while len(self._queue) > self.spec.latency_samples + 1:
            self._queue.popleft()
        return self._queue[0].copy()
