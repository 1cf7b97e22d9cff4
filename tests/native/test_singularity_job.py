"""The `regrasp singularity` job: its numbers and its map."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from regrasp import singularity
from regrasp.cli import main
from regrasp.kinematics import PlanarFinger


def test_cli_prints_the_singular_theta2_and_writes_the_map(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["singularity", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "eq. 12 gives 13.11 deg" in out and "prints theta2 = 7.62 deg" in out
    png = tmp_path / "singularity.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000


@pytest.mark.parametrize("side", ["left", "right"])
def test_det_map_changes_sign_at_the_singular_theta2(side: str) -> None:
    f = PlanarFinger.paper(side)
    theta2 = np.linspace(-60.0, 60.0, 2400)  # no sample falls on a root
    for tf in (-70.0, 0.0, 45.0, 90.0):
        row = singularity.det_map(f, theta2, [tf])[0]
        crossings = theta2[:-1][np.sign(row[:-1]) != np.sign(row[1:])]
        assert len(crossings) == 1
        assert crossings[0] == pytest.approx(math.degrees(f.singular_theta2(math.radians(tf))), abs=0.06)


def test_paper_value_is_not_a_root_of_eq_11() -> None:
    d = singularity.paper_discrepancy()
    assert d.paper_matches_l1_deg == pytest.approx(7.62, abs=5e-3)
    assert d.eq12_deg == pytest.approx(13.109, abs=1e-3)
    assert abs(d.det_at_paper_value) > 0.02
