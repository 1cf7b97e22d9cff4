"""Encoders: the one model of every joint (or motor) encoder of the project.

An :class:`Encoder` is a bank of ``width`` encoders, each measuring an angle or a velocity
(as servo drives report it), with a resolution of its own. It is sampled when it is read: ``read(t_ns,
truth)`` takes a sample of the true values at loop time ``t_ns`` and returns the newest
sample that is visible at ``t_ns``, so its rate is the rate of the task that reads it
(the control task, in every trial).

A sample is quantised to ``resolution`` (rad, or rad/s, per count), with Gaussian noise
of ``noise_std`` counts that enters at one of two places:

* ``noise_at="counts"``: the true value is rounded to a whole count, then a whole number
  of counts (the rounded noise) is added: count jitter of a digital encoder. The noise is
  drawn only when ``noise_std > 0``.
* ``noise_at="signal"``: the noise is added to the true value, in counts, before it is
  rounded: noise on the signal a drive digitises. It is drawn on every sample, whatever
  ``noise_std``, so that the random stream does not depend on the noise level.

A sample saturates at ``±range`` first (the converter's span; none by default). It
becomes visible ``latency_ns`` after it was taken (an :class:`regrasp.rtloop.DelayLine`);
until the first one is, ``read`` returns the first sample (a drive reports its last
value, and has none older).

The arithmetic runs natively, one call a sample (:class:`regrasp._native.SensorBank`,
numpy's arithmetic bit for bit); the noise is drawn here, from the encoder's numpy
generator, so the random stream is the generator's.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import numpy.typing as npt

from regrasp._native import SensorBank

__all__ = ["Encoder", "NoiseAt", "counts_resolution"]

Array = npt.NDArray[np.float64]
NoiseAt = Literal["counts", "signal"]


def counts_resolution(counts_per_rev: int) -> float:
    """The angle of one count (rad) of an encoder of ``counts_per_rev`` counts per turn."""
    if isinstance(counts_per_rev, bool) or not isinstance(counts_per_rev, (int, np.integer)) or counts_per_rev <= 0:
        raise ValueError(f"counts_per_rev must be an int > 0, got {counts_per_rev!r}")
    return float(2 * np.pi / counts_per_rev)


class Encoder:
    """A bank of ``width`` quantising encoders with noise and latency (module docs).

    Args:
        resolution: the value of one count (> 0): one for all, or one per encoder.
        width: how many encoders (values per sample).
        range: a sample saturates at ``±range`` (> 0; infinite for none).
        noise_std: standard deviation of the noise, in counts (>= 0).
        noise_at: where the noise enters, ``"counts"`` or ``"signal"``.
        latency_ns: how long after it is taken a sample becomes visible (>= 0).
        capacity: samples the delay line keeps (enough for ``latency_ns`` at the rate the
            encoder is read, plus one); ignored without latency.
        rng: the generator of the noise.
        noise_block: the noise of this many samples is drawn at once (>= 1): the same
            numbers as one draw a sample when the generator serves this encoder alone,
            in fewer calls; with a shared generator, the others' draws would interleave
            differently.
    """

    def __init__(
        self,
        resolution: float | Array,
        width: int,
        *,
        range: float = math.inf,
        noise_std: float = 0.0,
        noise_at: NoiseAt = "counts",
        latency_ns: int = 0,
        capacity: int = 4,
        rng: np.random.Generator | None = None,
        noise_block: int = 1,
    ) -> None:
        if width < 1:
            raise ValueError(f"width must be >= 1, got {width}")
        steps = np.asarray(resolution, dtype=float)
        if steps.shape not in ((), (width,)) or not np.all(np.isfinite(steps)) or np.any(steps <= 0):
            raise ValueError(f"resolution must be finite and > 0, one or {width} of them, got {resolution}")
        if math.isnan(range) or range <= 0:
            raise ValueError(f"range must be > 0 (inf for none), got {range}")
        if not np.isfinite(noise_std) or noise_std < 0:
            raise ValueError(f"noise_std must be finite and >= 0 (counts), got {noise_std}")
        if noise_at not in ("counts", "signal"):
            raise ValueError(f"noise_at must be 'counts' or 'signal', got {noise_at!r}")
        if isinstance(latency_ns, bool) or not isinstance(latency_ns, (int, np.integer)) or latency_ns < 0:
            raise ValueError(f"latency_ns must be an int >= 0 (ns), got {latency_ns!r}")
        if capacity < 1:
            raise ValueError(f"capacity must be >= 1, got {capacity}")
        if isinstance(noise_block, bool) or not isinstance(noise_block, (int, np.integer)) or noise_block < 1:
            raise ValueError(f"noise_block must be an int >= 1, got {noise_block!r}")
        self.resolution: float | Array = float(steps) if steps.ndim == 0 else steps.copy()
        self.width = int(width)
        self.noise_std = float(noise_std)
        self.noise_at: NoiseAt = noise_at
        self.latency_ns = int(latency_ns)
        self._rng = rng if rng is not None else np.random.default_rng(0)
        self.range = float(range)
        self._shape = (self.width,)
        self._bank = SensorBank(
            np.broadcast_to(steps, self._shape).tolist(),
            range=self.range,
            noise_at=noise_at,
            latency_ns=self.latency_ns,
            capacity=int(capacity),
        )
        # The noise is drawn on every sample at the signal, only with noise at the counts.
        self._draws = noise_at == "signal" or self.noise_std > 0
        self._block = int(noise_block)
        self._drawn: Array = np.empty((0, self.width))
        self._next = 0

    def _noise(self) -> Array | None:
        if not self._draws:
            return None
        if self._block == 1:
            return self._rng.normal(0.0, self.noise_std, self._shape)
        if self._next == len(self._drawn):
            self._drawn, self._next = self._rng.normal(0.0, self.noise_std, (self._block, self.width)), 0
        self._next += 1
        noise: Array = self._drawn[self._next - 1]
        return noise

    def sample(self, true_values: Array) -> Array:
        """One quantised, noisy sample of ``true_values`` (shape ``(width,)``), not delayed."""
        return self._bank.sample(true_values, self._noise())

    @property
    def bank(self) -> SensorBank:
        """The native bank of the arithmetic (a native tick kernel copies it)."""
        return self._bank

    def predrawn_noise(self, samples: int) -> Array | None:
        """The noise of the next ``samples`` samples (samples, width), for a native tick
        kernel that samples in this encoder's place (None when the encoder draws none):
        the rows of its block not yet used, then the rest drawn now, the numbers the
        samples would draw, when the generator serves this encoder alone (see
        ``noise_block``). The encoder hands them over: it reads none of them itself."""
        if not self._draws:
            return None
        held = self._drawn[self._next : self._next + samples]
        self._drawn, self._next = np.empty((0, self.width)), 0
        fresh = self._rng.normal(0.0, self.noise_std, (samples - len(held), self.width))
        noise: Array = np.concatenate([held, fresh]) if len(held) else fresh
        return noise

    def read(self, t_ns: int, true_values: Array) -> Array:
        """Samples ``true_values`` at ``t_ns`` and returns the newest sample visible then."""
        if self._draws:
            return self._bank.read(t_ns, true_values, self._noise())
        return self._bank.read(t_ns, true_values)
