"""A second, independent oracle where Pinocchio is installed (the ``bench`` extra): its
rnea and crba on a model built directly from the MJCF figures (see benches/rnea.py)."""

from __future__ import annotations

import pathlib
import sys

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "benches"))

from regrasp.models import chain_from_mjcf  # noqa: E402
from regrasp.plants import vx300s  # noqa: E402
from rnea import pinocchio_arm  # noqa: E402


def test_arm_agrees_with_pinocchio() -> None:
    model = vx300s.load_model()
    chain = chain_from_mjcf(model, vx300s.BASE_BODY, vx300s.TIP_SITE)
    pm = pinocchio_arm(model, chain.joint_names)
    pd = pm.createData()
    armature = np.diag(chain.parameters.reshape(6, 13)[:, 10])
    rng = np.random.default_rng(11)
    for _ in range(20):
        q, qd, qdd = rng.uniform(-2, 2, (3, 6))
        np.testing.assert_allclose(chain.rnea(q, qd, qdd), pin.rnea(pm, pd, q, qd, qdd), rtol=0, atol=1e-9)
        m = np.triu(pin.crba(pm, pd, q))
        m = m + np.triu(m, 1).T
        np.testing.assert_allclose(chain.mass_matrix(q) - armature, m, rtol=0, atol=1e-9)
