"""Joint encoders: quantised angle readings, optionally with electrical noise."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt


class Encoders:
    """Incremental encoders of ``counts_per_rev`` counts per joint revolution (after the
    gear); a reading is the true angle rounded to the nearest count, plus Gaussian noise
    of ``noise_counts`` counts (0 by default: quantisation only)."""

    def __init__(
        self, counts_per_rev: int = 65536, noise_counts: float = 0.0, rng: np.random.Generator | None = None
    ) -> None:
        if counts_per_rev <= 0:
            raise ValueError(f"counts_per_rev must be > 0, got {counts_per_rev}")
        if not np.isfinite(noise_counts) or noise_counts < 0:
            raise ValueError(f"noise_counts must be finite and >= 0, got {noise_counts}")
        self.resolution = 2 * np.pi / counts_per_rev
        self.noise_counts = noise_counts
        self._rng = rng if rng is not None else np.random.default_rng(0)

    def read(self, true_angles: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        counts = np.round(true_angles / self.resolution)
        if self.noise_counts > 0:
            counts = counts + np.round(self._rng.normal(0.0, self.noise_counts, size=counts.shape))
        return counts * self.resolution
