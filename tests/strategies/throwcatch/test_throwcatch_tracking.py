"""Computed-torque tracking (eq. 2) of the real planned throw of the throw-and-catch paper: Algorithm 1's
joint references for the default throw, tracked by the arm alone with the identified,
the true and the CAD-prior model, from quantised one-sample-late encoders; and with the
object in hand (its mass unknown to the controller) in a full trial. Run with ``-s`` to
see the figures."""

from __future__ import annotations

import numpy as np
import pytest

from _throwcatch import identified, trial
from regrasp import identification as idn
from regrasp.experiments.throwcatch.planner import ThrowCatchController, preview
from regrasp.experiments.throwcatch.trial import run_trial
from regrasp.models import ComputedTorque
from regrasp.plants import vx300s

KP = np.full(6, 1600.0)
KD = 2.0 * np.sqrt(KP)


@pytest.fixture(scope="module")
def planned():
    plant = vx300s.Vx300s()
    truth = plant.chain()
    model = truth.with_parameters(np.asarray(identified()["parameters"]))
    prior = truth.with_parameters(np.asarray(identified()["prior_parameters"]))
    # The truth as the 1 ms implicit integrator sees it: damping acts as h * damping of
    # extra inertia per step (what invdiscrete makes mj_inverse account for).
    p = truth.parameters.reshape(6, 13).copy()
    p[:, 10] += plant.timestep * p[:, 11]
    discrete = truth.with_parameters(p.ravel())
    q0 = truth.ik([0.44, 0.0, 0.10], np.eye(3), [0.0, 0.3, 0.9, 0.0, -1.2, 0.0])
    plan = preview(ThrowCatchController(model), q0, [0.44, 0.0, 0.10], [1.0, 0.0, 0.0, 0.0])
    hold = 200
    t = np.arange(len(plan.t) + hold) * 0.001
    pad = lambda a, rest: np.vstack([a, np.repeat(rest[None], hold, axis=0)])
    zero = np.zeros(6)
    reference = idn.JointTrajectory(t, pad(plan.q, plan.q[-1]), pad(plan.qd, zero), pad(plan.qdd, zero))
    return plant, {"identified": model, "true": truth, "true_discrete": discrete, "prior": prior}, reference, plan


def test_tracking_the_planned_throw_with_each_model(planned) -> None:
    plant, models, reference, plan = planned
    peak = np.abs(plan.qd).max(axis=0)
    print(
        f"\nplanned throw: {len(plan.t)} samples, peak joint rates {np.array2string(peak, precision=2)} rad/s, "
        f"planned torque up to {plan.stats['max_torque_ratio']:.2f} of the limits"
    )
    print("model        max |q_d - q| per joint (rad)                                 max     clipped ticks")
    worst = {}
    for name, model in models.items():
        run = idn.track(
            plant, ComputedTorque(model, KP, KD, vx300s.TORQUE_LIMITS), reference, idn.JointEncoders(seed=9)
        )
        err = run.max_error(reference)
        worst[name] = float(err.max())
        print(f"{name:12s} {np.array2string(err, precision=4)}  {err.max():.4f}  {run.saturated.sum()}")
        assert np.all(np.abs(run.torque) <= vx300s.TORQUE_LIMITS + 1e-12)
    # The identified model tracks the real throw as well as the discrete-time truth, and
    # far better than the CAD prior it started from. The MJCF's continuous-time truth
    # misses the integrator's h * damping on the light wrist (its armature is 0, h * 1.18
    # = 1.2e-3 kg m^2), which the identification finds from the data.
    assert worst["true_discrete"] < 0.02
    assert worst["identified"] < 1.5 * worst["true_discrete"] + 0.005
    assert worst["prior"] > 2.0 * worst["identified"]
    assert worst["true"] > 2.0 * worst["true_discrete"]


def test_tracking_with_the_object_in_hand() -> None:
    results = {
        name: run_trial(
            trial(
                1,
                controller=trial(1).controller.model_copy(update={"model": name}),
                model_parameters=None if name.startswith("true") else trial(1).model_parameters,
            ),
            3,
        )
        for name in ("identified", "true", "true_discrete")
    }
    print("\nbox in hand (mass unknown to the controller), same throw and noise:")
    for name, r in results.items():
        errors = {j: r.metrics[f"joint_error_{j}"] for j in vx300s.ARM_JOINTS}
        print(
            f"  {name:10s} max |q_d - q| {r.metrics['max_joint_error']:.4f} rad; per joint "
            + " ".join(f"{j} {e:.4f}" for j, e in errors.items())
        )
    for r in results.values():
        # The unmodelled payload loads the light wrist most; the big joints stay within 0.02 rad.
        e = {j: float(r.metrics[f"joint_error_{j}"]) for j in vx300s.ARM_JOINTS}  # type: ignore[arg-type]
        assert max(e["shoulder"], e["elbow"]) < 0.02
        assert e["wrist_angle"] == max(e.values())
        assert r.metrics["max_joint_error"] < 0.15
