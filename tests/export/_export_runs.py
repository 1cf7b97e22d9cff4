"""The small campaigns the export tests export (see ``conftest.py``, which runs them)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

SEED = 150
# Small campaigns: every trial of the in-hand, scoop and four-finger quick campaigns
# records series; the spin's second trial records none (only a target's first does).
CONFIGS: dict[str, dict[str, Any]] = {
    "inhand": {"repetitions": 1},
    "scoop": {"trials": 1, "map_trials": 0},
    "fourfinger": {"repetitions": 1},
    "throwcatch": {
        "evaluation_trials": 1,
        "baseline_trials": 0,
        "tracking_check": False,
        "refinement": {"iterations": 1},
    },
    "spin": {"trials": 2, "targets_deg": [90.0], "gaiting": False},
}
NAMES = list(CONFIGS)

StoredRuns = Callable[[str], Path]
