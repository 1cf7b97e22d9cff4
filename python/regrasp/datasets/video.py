"""MP4 files of rendered frames (imageio with its ffmpeg binary, imageio-ffmpeg) and the
pixel statistics a dataset's ``meta/stats.json`` gives of a video feature.

:class:`VideoWriter` takes (height, width, 3) uint8 frames one at a time (a video of a
few tens of thousands of frames never sits in memory) and returns the frame count and the
statistics of a sample of its frames on :meth:`VideoWriter.close`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = ["CODEC", "PIX_FMT", "VideoStats", "VideoWriter", "aggregate_video_stats", "count_frames"]

CODEC = "h264"
PIX_FMT = "yuv420p"
STATS_SAMPLES = 100
"""At most this many frames of a video, evenly spread, give its pixel statistics (LeRobot
samples about as many)."""
_QUANTILES = (0.01, 0.10, 0.50, 0.90, 0.99)
_QUANTILE_KEYS = tuple(f"q{round(q * 100):02d}" for q in _QUANTILES)


@dataclass(frozen=True)
class VideoStats:
    """A written video: its frame count and its per-channel statistics (``min``, ``max``,
    ``mean``, ``std``, quantiles; each of shape (3, 1, 1), pixels scaled to [0, 1]; and
    ``count``, the frames), as LeRobot gives an image feature's."""

    frames: int
    height: int
    width: int
    stats: dict[str, npt.NDArray[np.float64]]


class VideoWriter:
    """An MP4 at ``path`` played at ``fps``, fed frame by frame (:meth:`append`).
    ``expected`` (the episode's frame count) spreads the statistics' sample over it."""

    def __init__(self, path: Path | str, fps: float, *, expected: int | None = None) -> None:
        import imageio.v2 as imageio

        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._writer = imageio.get_writer(
            self.path,
            fps=fps,
            codec="libx264",
            pixelformat=PIX_FMT,
            quality=7,
            macro_block_size=8,
            ffmpeg_log_level="error",
        )
        self._every = max(1, (expected or STATS_SAMPLES) // STATS_SAMPLES)
        self._sample: list[npt.NDArray[np.uint8]] = []
        self.frames = 0
        self._shape: tuple[int, ...] | None = None

    def append(self, frame: npt.NDArray[np.uint8]) -> None:
        if frame.ndim != 3 or frame.shape[2] != 3:
            raise ValueError(f"a frame is (height, width, 3), got {frame.shape}")
        if self._shape is None:
            self._shape = frame.shape
        elif frame.shape != self._shape:
            raise ValueError(f"every frame of a video has one size: {self._shape}, then {frame.shape}")
        self._writer.append_data(frame)
        if self.frames % self._every == 0 and len(self._sample) < STATS_SAMPLES:
            # Every other pixel: LeRobot also downsamples the frames it takes statistics of.
            self._sample.append(frame[::2, ::2].copy())
        self.frames += 1

    def close(self) -> VideoStats:
        self._writer.close()
        if self._shape is None:
            raise ValueError(f"{self.path}: a video needs at least one frame")
        pixels = np.concatenate([f.reshape(-1, 3) for f in self._sample]).astype(np.float64) / 255.0
        stats = {
            "min": pixels.min(axis=0),
            "max": pixels.max(axis=0),
            "mean": pixels.mean(axis=0),
            "std": pixels.std(axis=0),
        }
        for key, q in zip(_QUANTILE_KEYS, np.quantile(pixels, _QUANTILES, axis=0)):
            stats[key] = q
        shaped = {k: np.asarray(v).reshape(3, 1, 1) for k, v in stats.items()}
        shaped["count"] = np.array([self.frames], dtype=np.float64)
        return VideoStats(self.frames, int(self._shape[0]), int(self._shape[1]), shaped)

    def abort(self) -> None:
        """Closes and deletes the file (a video that will not be part of the dataset)."""
        try:
            self._writer.close()
        finally:
            self.path.unlink(missing_ok=True)


def aggregate_video_stats(parts: Sequence[VideoStats]) -> dict[str, npt.NDArray[np.float64]]:
    """The statistics of several videos from each one's (frame-weighted mean and
    pooled variance; extremes of the extremes; quantiles as the frame-weighted mean of
    each video's, as LeRobot aggregates them)."""
    weights = np.array([p.frames for p in parts], dtype=np.float64)
    total = weights.sum()
    w = (weights / total)[:, None, None, None]
    means = np.stack([p.stats["mean"] for p in parts])
    stds = np.stack([p.stats["std"] for p in parts])
    mean = (w * means).sum(axis=0)
    variance = (w * (stds**2 + (means - mean) ** 2)).sum(axis=0)
    out = {
        "min": np.min(np.stack([p.stats["min"] for p in parts]), axis=0),
        "max": np.max(np.stack([p.stats["max"] for p in parts]), axis=0),
        "mean": mean,
        "std": np.sqrt(variance),
        "count": np.array([total]),
    }
    for key in _QUANTILE_KEYS:
        out[key] = (w * np.stack([p.stats[key] for p in parts])).sum(axis=0)
    return out


def count_frames(path: Path | str) -> int:
    """The frames of an MP4, decoded one by one (imageio)."""
    import imageio.v2 as imageio

    reader: Any = imageio.get_reader(path)
    try:
        count = 0
        for _ in reader:
            count += 1
        return count
    finally:
        reader.close()
