"""Every stored run as a standard dataset (``regrasp export RUN_DIR``).

* ``--format lerobot`` (:func:`~regrasp.export.lerobot.export_lerobot`): a LeRobot
  dataset in the ``LeRobotDataset`` v3.0 layout, one episode per trial that recorded
  series, one frame per control tick;
* ``--format parquet`` (:func:`~regrasp.export.parquet.export_parquet`): ``trials.parquet``
  and each trial's series as Parquet;
* ``--video``: a rendered MP4 per episode (:mod:`regrasp.export.render`).

:mod:`.features` declares, per experiment, which series are the controller's
observation, its action, its own state and the ground truth. The package sits above
:mod:`regrasp.experiments` in the import layers (it reads runs of every registered
experiment); the format itself is :mod:`regrasp.datasets`, at the bottom.
"""

from regrasp.export.common import ExportOptions, ExportReport
from regrasp.export.features import FEATURES, DatasetFeatures, features_of
from regrasp.export.lerobot import export_lerobot
from regrasp.export.parquet import export_parquet
from regrasp.export.run import ExportError, StoredRun, open_run

__all__ = [
    "FEATURES",
    "DatasetFeatures",
    "ExportError",
    "ExportOptions",
    "ExportReport",
    "StoredRun",
    "export_lerobot",
    "export_parquet",
    "features_of",
    "open_run",
]
