"""The Python face of the rolling-contact kinematics, against a numpy transcription of
the in-hand paper's equations and against the paper's numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import regrasp
from regrasp.kinematics import PlanarFinger
from regrasp.reference import rolling_contact as ref

PAPER = dict(l1=0.0635, l2=0.0365, tip_radius=0.0085, base_offset=0.045)
angles = st.floats(-3.0, 3.0)


def n_of(side: str) -> int:
    return 0 if side == "left" else 1


@pytest.mark.parametrize("side", ["left", "right"])
def test_paper_finger_has_the_papers_parameters(side: str) -> None:
    f = PlanarFinger.paper(side)
    assert (f.l1, f.l2, f.tip_radius, f.base_offset, f.side) == (0.0635, 0.0365, 0.0085, 0.045, side)
    assert f == PlanarFinger(side=side, **PAPER)
    np.testing.assert_allclose(f.base(), [0.0, 0.045 if side == "left" else -0.045])


@settings(max_examples=300, deadline=None)
@given(side=st.sampled_from(["left", "right"]), t1=angles, t2=angles, to=angles)
def test_rolling_matrix_and_det_match_the_equations(side: str, t1: float, t2: float, to: float) -> None:
    f = PlanarFinger.paper(side)
    n = n_of(side)
    a = f.rolling_jacobian(t1, t2, to)
    assert a.shape == (3, 3) and a.dtype == np.float64 and a.flags.c_contiguous
    np.testing.assert_allclose(
        a, ref.rolling_matrix(0.0635, 0.0365, 0.0085, 0.045, n, t1, t2, to), rtol=1e-13, atol=1e-15
    )
    det = ref.rolling_det(0.0635, 0.0365, 0.0085, n, t1, t2, to)
    assert f.rolling_det(t1, t2, to) == pytest.approx(det, rel=1e-12, abs=1e-15)
    assert np.linalg.det(a) == pytest.approx(det, abs=1e-12)
    assert f.theta_f(t1, t2, to) == pytest.approx(ref.theta_f(t1, t2, to, n), abs=1e-15)


@settings(max_examples=300, deadline=None)
@given(
    side=st.sampled_from(["left", "right"]),
    t1=angles,
    t2=angles,
    to=angles,
    center=st.tuples(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2)),
    velocity=st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-30, 30)),
)
def test_rolling_ik_matches_numpy_solve(side, t1, t2, to, center, velocity) -> None:
    f = PlanarFinger.paper(side)
    if abs(f.rolling_det(t1, t2, to)) < 1e-3:
        with pytest.raises(regrasp.SingularConfiguration) if abs(f.rolling_det(t1, t2, to)) < 1e-4 else _no_raise():
            f.rolling_ik(t1, t2, to, center, velocity)
        return
    x = f.rolling_ik(t1, t2, to, center, velocity)
    expected = ref.rolling_ik(
        0.0635, 0.0365, 0.0085, 0.045, n_of(side), t1, t2, to, np.array(center), np.array(velocity)
    )
    np.testing.assert_allclose(x, expected, rtol=1e-9, atol=1e-9 * (1 + np.abs(expected).max()))
    # Rotation in place is eq. 10 with no translation of the centre (eq. 13).
    np.testing.assert_allclose(
        f.rotate_in_place(t1, t2, to, center, velocity[2]),
        f.rolling_ik(t1, t2, to, center, (0.0, 0.0, velocity[2])),
        rtol=1e-15,
    )


class _no_raise:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> bool:
        return False


def test_accepts_numpy_arrays_and_tuples_alike() -> None:
    f = PlanarFinger.paper("right")
    a = f.rolling_ik(0.2, -1.0, 0.1, np.array([0.1, 0.0]), np.array([0.0, 0.0, 20.0]))
    b = f.rolling_ik(0.2, -1.0, 0.1, (0.1, 0.0), [0.0, 0.0, 20.0])
    assert np.array_equal(a, b)


def test_singular_theta2_follows_eq_12_not_the_printed_value() -> None:
    f = PlanarFinger.paper("left")
    t2 = f.singular_theta2(math.radians(90))
    assert math.degrees(t2) == pytest.approx(13.109, abs=1e-3)
    assert t2 == pytest.approx(ref.singular_theta2(0.0365, 0.0085, math.pi / 2), abs=1e-15)
    # The paper's 7.62 deg is atan(r / L1).
    assert math.degrees(math.atan(0.0085 / 0.0635)) == pytest.approx(7.62, abs=5e-3)


@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize("theta_f_deg", [-80, -30, 0, 45, 90])
def test_singular_configuration_raises(side: str, theta_f_deg: float) -> None:
    f = PlanarFinger.paper(side)
    tf = math.radians(theta_f_deg)
    t1 = 0.3
    t2 = f.singular_theta2(tf)
    sign = 1 if side == "left" else -1
    to = tf - t1 - t2 + sign * math.pi / 2
    assert f.theta_f(t1, t2, to) == pytest.approx(tf)
    with pytest.raises(regrasp.SingularConfiguration, match=r"\|det A\|") as info:
        f.rolling_ik(t1, t2, to, (0.1, 0.0), (0.0, 0.0, 1.0))
    assert isinstance(info.value, regrasp.RegraspError)


def test_forward_kinematics_chain() -> None:
    f = PlanarFinger.paper("left")
    t1, t2, to = 0.1, 0.9, 0.05
    j2 = f.joint2(t1, t2)
    tip = f.tip_center(t1, t2)
    np.testing.assert_allclose(j2, [0.0635 * math.cos(t1), 0.045 - 0.0635 * math.sin(t1)])
    np.testing.assert_allclose(tip - j2, [0.0365 * math.cos(t1 + t2), -0.0365 * math.sin(t1 + t2)])
    # The contact point is one tip radius from the centre, along the touched face's inward normal.
    c = f.contact_point(t1, t2, to)
    np.testing.assert_allclose(c - tip, 0.0085 * np.array([math.cos(to - math.pi / 2), math.sin(to - math.pi / 2)]))
    q = f.tip_center_ik(tip)
    np.testing.assert_allclose(q, [t1, t2], atol=1e-12)
    h = 1e-7
    jac = np.column_stack(
        [
            (f.tip_center(t1 + h, t2) - f.tip_center(t1 - h, t2)) / (2 * h),
            (f.tip_center(t1, t2 + h) - f.tip_center(t1, t2 - h)) / (2 * h),
        ]
    )
    np.testing.assert_allclose(f.tip_jacobian(t1, t2), jac, atol=1e-8)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (dict(PAPER, l1=-0.1), "l1 must be > 0, got -0.1"),
        (dict(PAPER, l2=0.0), "l2 must be > 0, got 0"),
        (dict(PAPER, tip_radius=math.nan), "tip_radius must be finite, got NaN"),
        (dict(PAPER, base_offset=-0.01), "base_offset must be >= 0, got -0.01"),
        (dict(PAPER, l1=math.inf), "l1 must be finite, got inf"),
    ],
)
def test_bad_parameters_raise_value_error_naming_them(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=f"^{message}$"):
        PlanarFinger(side="left", **kwargs)


def test_unknown_side_is_named() -> None:
    with pytest.raises(ValueError, match="side must be 'left' or 'right', got \"middle\""):
        PlanarFinger(side="middle", **PAPER)
    with pytest.raises(ValueError, match="side"):
        PlanarFinger.paper("up")


@pytest.mark.parametrize(
    ("args", "exc", "message"),
    [
        ((math.nan, -1.0, 0.1, (0.1, 0.0), (0, 0, 1)), ValueError, "theta1 must be finite, got NaN"),
        ((0.2, -1.0, math.inf, (0.1, 0.0), (0, 0, 1)), ValueError, "theta_obj must be finite, got inf"),
        ((0.2, -1.0, 0.1, (0.1, math.nan), (0, 0, 1)), ValueError, "center.y must be finite, got NaN"),
        ((0.2, -1.0, 0.1, (0.1, 0.0), (0, 0, -math.inf)), ValueError, "velocity.omega must be finite, got -inf"),
        ((0.2, -1.0, 0.1, (0.1, 0.0, 0.0), (0, 0, 1)), ValueError, r"center must have shape \(2,\), got \(3,\)"),
        ((0.2, -1.0, 0.1, (0.1, 0.0), np.zeros((3, 1))), ValueError, r"velocity must have shape \(3,\), got \[3, 1\]"),
        ((0.2, -1.0, 0.1, "ab", (0, 0, 1)), TypeError, "center must be a sequence of 2 floats, got a str"),
        ((0.2, -1.0, 0.1, 5.0, (0, 0, 1)), TypeError, "center must be a sequence of 2 floats, got float"),
        ((0.2, -1.0, 0.1, (0.1, "x"), (0, 0, 1)), TypeError, r"center\[1\] must be a float, got str"),
    ],
)
def test_bad_inputs_raise_with_the_argument_named(args: tuple, exc: type, message: str) -> None:
    with pytest.raises(exc, match=message):
        PlanarFinger.paper("right").rolling_ik(*args)


def test_unreachable_target_is_a_value_error() -> None:
    with pytest.raises(ValueError, match="out of reach"):
        PlanarFinger.paper("left").tip_center_ik((0.5, 0.0))
    with pytest.raises(ValueError, match="elbow must be 'positive' or 'negative'"):
        PlanarFinger.paper("left").tip_center_ik((0.08, 0.0), elbow="up")
