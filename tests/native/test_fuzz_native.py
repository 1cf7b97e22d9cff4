"""The fuzz suite of the binding: every public entry point of ``regrasp._native`` under
generated arguments (see tests/_fuzz_targets.py for the strategies and the oracle).

The quick profile (``REGRASP_FUZZ_PROFILE=quick``, the default) keeps the whole suite
well under a minute; benches/fuzz.py runs the long one.
"""

from __future__ import annotations

import faulthandler
import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from _fuzz_targets import TARGETS, Call, FuzzFailure, call_sequence, entry_points, judge, run_sequence
from regrasp import _native as N

settings.register_profile(
    "quick", max_examples=15, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True
)
settings.register_profile("long", max_examples=2000, deadline=None, suppress_health_check=list(HealthCheck))
settings.load_profile(os.environ.get("REGRASP_FUZZ_PROFILE", "quick"))

# A hang is a failure too: a call that takes a minute dumps the stacks and ends the run.
HANG_SECONDS = 60


def test_every_entry_point_has_a_fuzz_strategy() -> None:
    missing = sorted(set(entry_points()) - set(TARGETS))
    stale = sorted(set(TARGETS) - set(entry_points()))
    assert not missing, f"entry points of regrasp._native without a fuzz strategy: {missing}"
    assert not stale, f"fuzz strategies of entry points that no longer exist: {stale}"


@pytest.mark.parametrize("entry", sorted(TARGETS))
def test_entry_point_under_generated_arguments(entry: str) -> None:
    @given(calls=call_sequence(entry))
    def fuzz(calls: list[Call]) -> None:
        faulthandler.dump_traceback_later(HANG_SECONDS, exit=True)
        try:
            run_sequence(calls)
        finally:
            faulthandler.cancel_dump_traceback_later()

    fuzz()


# ---- regressions: what the fuzzing found, kept ------------------------------------------------


def test_rotate_in_place_with_a_huge_centre_and_rate_is_refused_not_nan() -> None:
    finger = N.PlanarFinger.paper("left")
    with pytest.raises(ValueError, match=r"^object twist V\.x overflows to -inf"):
        finger.rotate_in_place(0.0, 4.95, -1.11, center=(1e8, 1e300), omega=-1e300)


def test_rolling_ik_with_an_overflowing_solution_is_refused() -> None:
    finger = N.PlanarFinger.paper("left")
    with pytest.raises(ValueError, match=r"overflows to"):
        finger.rolling_ik(0.3, 0.9, 0.0, [0.0, 0.0], [1.7e308, -1.7e308, 0.0])


# ---- the oracle itself can fail -----------------------------------------------------------------


def test_the_oracle_flags_non_finite_output_and_unnamed_or_undocumented_errors() -> None:
    with pytest.raises(FuzzFailure, match="non-finite"):
        judge(Call("x", lambda: np.array([1.0, np.nan])))
    with pytest.raises(FuzzFailure, match="names none"):
        judge(Call("x", lambda a: float("x" + a), ("y",), names=("theta1",)))
    with pytest.raises(FuzzFailure, match="RuntimeError"):
        judge(Call("x", lambda: (_ for _ in ()).throw(RuntimeError("boom"))))
    with pytest.raises(FuzzFailure, match="wrong shape"):
        judge(Call("x", lambda: np.zeros(3), shape=lambda out: out.shape == (2,)))
    assert judge(Call("x", lambda: np.zeros(2), shape=lambda out: out.shape == (2,))) is not None


def test_angles_beyond_2_53_rad_are_refused_before_their_differences_overflow() -> None:
    # The long profile's find: theta2 - theta_f overflowed to -inf inside det A -> NaN.
    finger = N.PlanarFinger.paper("left")
    with pytest.raises(ValueError, match=r"^theta1 must be within \+-2\^53 rad"):
        finger.rolling_det(1.7976931348623157e308, -1e300, 1e300)
    assert math.isfinite(finger.rolling_det(2.0**53, -(2.0**53), 2.0**53))


def test_refine_residual_refuses_a_nan_residual() -> None:
    # The long profile's find: NaN in the residual survived the clamp.
    with pytest.raises(ValueError, match=r"residual\.pitch must be finite"):
        N.refine_residual((0.0, 0.0, math.nan), (0.0, 0.0, 0.0))


def test_a_far_throw_start_is_refused_by_the_argument_s_name() -> None:
    # Open finding: a start 1.7e308 m up overflowed the throw quintics and the error named
    # the planner's internal "target_pos[2]"; the start must be in the gripper.
    from _fuzz_targets import arm

    chain = arm()
    controller = N.ThrowCatchController(chain)
    q0 = np.zeros(chain.dof)
    for position in ([0.0, 0.0, 1.7e308], [1e300, 0.0, 0.0]):
        with pytest.raises(ValueError, match=r"^object start position must be within 1 m of the end effector"):
            controller.preview(q0, position, [1.0, 0.0, 0.0, 0.0])


def test_a_refused_encoder_jump_leaves_the_scoop_velocity_estimate_as_it_was() -> None:
    # Open finding: a 1e300 rad jump in 1 ns was refused, yet the estimate kept inf.
    controller = N.ScoopController(N.ScoopPlan())
    controller.update(0, [0.0, 0.0, 0.0, 0.0])
    controller.update(1_000_000, [1e-3, 0.0, 0.0, 0.0])
    before = controller.velocity_estimate()
    assert before[0] > 0.0
    with pytest.raises(ValueError, match=r"joint velocity\[0\] must be finite"):
        controller.update(1_000_001, [1e300, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(controller.velocity_estimate(), before)
    # After the refusal it runs as a controller that never saw the glitch.
    clean = N.ScoopController(N.ScoopPlan())
    clean_torque = [clean.update(t, [q, 0.0, 0.0, 0.0])[0] for t, q in ((0, 0.0), (1_000_000, 1e-3), (2_000_000, 2e-3))]
    torque = controller.update(2_000_000, [2e-3, 0.0, 0.0, 0.0])[0]
    np.testing.assert_array_equal(controller.velocity_estimate(), clean.velocity_estimate())
    np.testing.assert_array_equal(torque, clean_torque[-1])


def test_complex_matrices_are_refused_not_cast() -> None:
    # numpy's cast to float drops the imaginary part with only a ComplexWarning; the
    # fuzz suite found the (3, 3) matrix arguments of the grasp mechanics doing so.
    directions = np.eye(3) * (1 + 1j)
    with pytest.raises(TypeError, match="directions must hold real numbers"):
        N.grasp_decompose_along(np.ones(3), directions)
    with pytest.raises(TypeError, match="points must hold real numbers"):
        N.ThreeContactGrasp(np.eye(3).astype(complex))
