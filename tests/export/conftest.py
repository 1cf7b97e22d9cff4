"""Stored runs of every experiment for the export tests: each experiment's small campaign
(its quick one, smaller where that is slow) on development seed 150, run once per session.

The throw-and-catch run is made on one worker (in this process) with the pose camera's
``latest`` watched, so that a test can compare the dataset's rebuilt camera observation
with what the controller was given at each tick.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from _export_runs import CONFIGS, SEED, StoredRuns

from regrasp.experiments import registry
from regrasp.experiments.lockstep import python_tick
from regrasp.experiments.protocol import CampaignOptions


@pytest.fixture(scope="session")
def camera_seen() -> dict[int, list[tuple[int, Any]]]:
    """What the throw-and-catch controller got from the camera at each tick, by the
    camera's order of creation (one camera per trial, in index order on one worker)."""
    return {}


@pytest.fixture(scope="session")
def stored_run(tmp_path_factory: pytest.TempPathFactory, camera_seen: dict[int, list[tuple[int, Any]]]) -> StoredRuns:
    """``stored_run(name)``: the run directory of ``name``'s small campaign (made on first use)."""
    made: dict[str, Path] = {}

    def make(name: str) -> Path:
        if name not in made:
            experiment = registry.get(name)
            config, _ = experiment.load_config(None, {**CONFIGS[name], "seed": SEED})
            out = tmp_path_factory.mktemp(f"run-{name}")
            if name == "throwcatch":
                with _watching_the_camera(camera_seen):
                    experiment.execute(config, out, CampaignOptions(workers=1, progress=False))
            else:
                experiment.execute(config, out, CampaignOptions(workers=2, progress=False))
            made[name] = out
        return made[name]

    return make


class _watching_the_camera:
    def __init__(self, seen: dict[int, list[tuple[int, Any]]]) -> None:
        from regrasp.sensors.pose_camera import PoseCamera

        self._class = PoseCamera
        self._real = PoseCamera.latest
        self._seen = seen
        self._python_tick = python_tick()

    def __enter__(self) -> None:
        real, seen = self._real, self._seen

        def latest(camera: Any, t_ns: int) -> Any:
            out = real(camera, t_ns)
            if not hasattr(camera, "_export_test_order"):
                camera._export_test_order = len(seen)
                seen[camera._export_test_order] = []
            seen[camera._export_test_order].append((t_ns, None if out is None else np.asarray(out[1][:3]).copy()))
            return out

        self._class.latest = latest  # type: ignore[method-assign]
        # The native tick reads the camera's delay line in Rust, out of this watch: the
        # throws run the Python tick instead (bit-identical to it, tests/native).
        self._python_tick.__enter__()

    def __exit__(self, *_: object) -> None:
        self._class.latest = self._real  # type: ignore[method-assign]
        self._python_tick.__exit__(None, None, None)
