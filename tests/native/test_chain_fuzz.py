"""Fuzz-style bad input across the binding: any non-finite entry, any wrong length, any
non-numeric value gives ValueError or TypeError naming the argument, never a torque."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from regrasp.plants import vx300s

ARM = vx300s.Vx300s().chain()
finite = st.floats(-10.0, 10.0)
entry = st.one_of(finite, st.sampled_from([math.nan, math.inf, -math.inf]))


@settings(max_examples=200, deadline=None)
@given(
    q=st.lists(entry, min_size=6, max_size=6),
    qd=st.lists(entry, min_size=6, max_size=6),
    qdd=st.lists(entry, min_size=6, max_size=6),
)
def test_rnea_gives_a_finite_torque_or_names_the_bad_argument(q, qd, qdd) -> None:
    bad = [name for name, v in (("q", q), ("qd", qd), ("qdd", qdd)) if not np.all(np.isfinite(v))]
    if not bad:
        assert np.all(np.isfinite(ARM.rnea(q, qd, qdd)))
        return
    with pytest.raises(ValueError) as info:
        ARM.rnea(np.array(q), np.array(qd), np.array(qdd))
    message = str(info.value)
    assert message.startswith(f"{bad[0]}[") and "must be finite" in message


@settings(max_examples=100, deadline=None)
@given(n=st.integers(0, 12).filter(lambda n: n != 6), as_array=st.booleans())
def test_wrong_lengths_name_expected_and_actual(n: int, as_array: bool) -> None:
    value = np.zeros(n) if as_array else [0.0] * n
    with pytest.raises(ValueError, match=rf"^q must have shape \(6,\), got \({n},\)$"):
        ARM.mass_matrix(value)


@pytest.mark.parametrize("value", [None, 3.0, {"a": 1}, ["a"] * 6, np.array(["x"] * 6)])
def test_non_numeric_input_is_a_type_error(value) -> None:
    with pytest.raises(TypeError, match=r"^q"):
        ARM.gravity_forces(value)


def test_integer_and_float32_arrays_are_accepted() -> None:
    q = np.array([0, 1, 0, 0, 0, 0])
    np.testing.assert_array_equal(ARM.gravity_forces(q), ARM.gravity_forces(q.astype(float)))
    np.testing.assert_allclose(ARM.gravity_forces(q.astype(np.float32)), ARM.gravity_forces(q.astype(float)))
