"""Datasets in a standard layout, written and read with pyarrow (no LeRobot, no torch).

* :mod:`.lerobot`: LeRobot's ``LeRobotDataset`` layout, codebase version v3.0 (Parquet
  frames, ``meta/info.json``, ``meta/episodes``, ``meta/stats.json``, ``meta/tasks.parquet``,
  MP4 videos): :class:`~regrasp.datasets.lerobot.DatasetWriter` and
  :func:`~regrasp.datasets.lerobot.open_dataset`;
* :mod:`.video`: MP4 files of rendered frames (imageio-ffmpeg) and their pixel statistics.

A bottom-layer package: it imports nothing else of regrasp, so that every layer above
(an experiment's demonstrations, the run export of :mod:`regrasp.export`) can use it.
The page ``docs/datasets.md`` describes the layout and where it simplifies LeRobot's.
"""

from regrasp.datasets.lerobot import (
    CODEBASE_VERSION,
    Dataset,
    DatasetError,
    DatasetWriter,
    Feature,
    open_dataset,
)

__all__ = ["CODEBASE_VERSION", "Dataset", "DatasetError", "DatasetWriter", "Feature", "open_dataset"]
