"""Identification of the ViperX model from excitation data, and computed-torque tracking
(the throw-and-catch paper, eq. 2) of a throw-like joint trajectory with the identified and with the true
model. The law reads quantised, one-sample-late encoder readings only; the errors are
judged on the plant's ground truth.

Run with ``-s`` to see the figures."""

from __future__ import annotations

import numpy as np
import pytest

from regrasp import identification as idn
from regrasp.models import ComputedTorque, SerialChain
from regrasp.plants import vx300s

KP = np.full(6, 1600.0)  # natural frequency 40 rad/s
KD = 2.0 * np.sqrt(KP)  # critically damped


def throw_like_trajectory(
    chain: SerialChain,
    *,
    q_mid: np.ndarray,
    duration: float = 0.5,
    speed: float = 2.0,
    hold: float = 0.2,
    dt: float = 0.001,
) -> idn.JointTrajectory:
    """A stand-in for the planner's throw: from rest, shoulder, elbow and wrist swing on a
    minimum-jerk profile whose mid-point (the release) moves the tip straight up at
    `speed` m/s (2 m/s throws an object 0.2 m high), then come back to rest. The joint
    split minimises the damping torques relative to each motor's limit."""
    jp = chain.jacobian(q_mid)[:3]
    idx = [1, 2, 4]
    damping = chain.parameters.reshape(chain.dof, 13)[idx, 11]
    a = jp[[0, 2]][:, idx]  # tip x and z velocity per joint rate
    w_inv = np.diag((vx300s.TORQUE_LIMITS[idx] / damping) ** 2)
    rates = w_inv @ a.T @ np.linalg.solve(a @ w_inv @ a.T, [0.0, 1.0])
    direction = np.zeros(chain.dof)
    direction[idx] = rates
    delta = direction * speed * duration / 1.875  # peak of the quintic's rate is 1.875 / T
    t = np.arange(0.0, duration + 2.0 * hold, dt)
    s = np.clip((t - hold) / duration, 0.0, 1.0)
    pos = 10 * s**3 - 15 * s**4 + 6 * s**5
    vel = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    acc = (60 * s - 180 * s**2 + 120 * s**3) / duration**2
    q0 = q_mid - delta / 2
    return idn.JointTrajectory(t, q0 + np.outer(pos, delta), np.outer(vel, delta), np.outer(acc, delta))


@pytest.fixture(scope="module")
def setup():
    plant = vx300s.Vx300s()
    truth = plant.chain()
    prior = idn.perturbed_prior(truth, seed=1)
    passes = idn.identify_on_plant(plant, prior, passes=2, seed=0)
    reference = idn.excitation_trajectory(
        truth, idn.EXCITATION_CENTER, duration=10.0, base_frequency=0.2, max_speed=3.0, amplitude=0.7, seed=5
    )
    run = idn.track(plant, ComputedTorque(truth, KP, KD, vx300s.TORQUE_LIMITS), reference, idn.JointEncoders(seed=5))
    validation = idn.ExcitationData.from_tracking(run, half_window=30)
    return plant, truth, prior, passes, validation


def test_identification_error(setup) -> None:
    _, truth, prior, passes, validation = setup
    rows = [("prior (CAD, ±20 %)", prior)] + [(f"identified, pass {i + 1}", r.model) for i, r in enumerate(passes)]
    rows.insert(-1, ("linear LS only, pass 2", truth.with_parameters(passes[-1].linear_parameters)))
    print("\nmodel                    torque error per joint (relative RMS)       H error  g error")
    errors = {}
    for name, model in rows:
        e = idn.identification_error(truth, model, validation)
        errors[name] = e
        print(f"{name:24s} {np.array2string(e.torque, precision=3)}  {e.mass_matrix:6.3f}  {e.gravity:6.3f}")
    final = errors[rows[-1][0]]
    prior_e = errors[rows[0][0]]
    print(
        f"regressor rank {passes[-1].rank} of {13 * truth.dof}, {passes[-1].samples} samples; "
        f"fit residual RMS {np.array2string(passes[-1].residual_rms, precision=3)} N m"
    )
    # The fit must explain fresh data far better than the prior, and get H close.
    assert np.all(final.torque < 0.1), final
    assert np.all(final.torque < 0.5 * prior_e.torque)
    assert final.mass_matrix < 0.15 and final.mass_matrix < prior_e.mass_matrix
    assert final.gravity < 0.06
    # The identified model is not the truth: H̃, C̃, g̃ differ from it.
    assert final.mass_matrix > 1e-3 and np.all(final.torque > 1e-4)
    # Physically consistent: H̃ positive definite all over the workspace (the linear fit
    # alone gives no such guarantee).
    rng = np.random.default_rng(0)
    linear = truth.with_parameters(passes[-1].linear_parameters)
    worst = min(np.linalg.eigvalsh(passes[-1].model.mass_matrix(q)).min() for q in rng.uniform(-1.5, 1.5, (300, 6)))
    worst_linear = min(np.linalg.eigvalsh(linear.mass_matrix(q)).min() for q in rng.uniform(-1.5, 1.5, (300, 6)))
    print(
        f"smallest eigenvalue of H̃ over 300 configurations: {worst:.2e} (consistent fit), {worst_linear:.2e} (linear fit)"
    )
    assert worst > 0


def test_computed_torque_tracking_on_a_throw(setup) -> None:
    plant, truth, prior, passes, _ = setup
    reference = throw_like_trajectory(truth, q_mid=np.array([0.0, -0.2, 0.4, 0.0, -0.2, 0.0]))
    tip_speed = max(float((truth.jacobian(q)[:3] @ qd)[2]) for q, qd in zip(reference.q, reference.qd))
    print(f"\nthrow-like trajectory: peak tip speed {tip_speed:.2f} m/s up, {reference.t[-1]:.1f} s")
    print("model        max |q_des - q| per joint (rad)                          max    clipped ticks")
    worst = {}
    for name, model in [("true", truth), ("identified", passes[-1].model), ("prior", prior)]:
        run = idn.track(
            plant, ComputedTorque(model, KP, KD, vx300s.TORQUE_LIMITS), reference, idn.JointEncoders(seed=9)
        )
        err = run.max_error(reference)
        worst[name] = float(err.max())
        print(f"{name:12s} {np.array2string(err, precision=4)}  {err.max():.4f}  {run.saturated.sum()}")
        assert np.all(np.abs(run.torque) <= vx300s.TORQUE_LIMITS + 1e-12)
    assert abs(tip_speed - 2.0) < 1e-6
    assert worst["true"] < 0.04
    assert worst["identified"] < 0.05
    assert worst["prior"] > worst["identified"]


def test_identification_is_deterministic() -> None:
    plant = vx300s.Vx300s()
    prior = idn.perturbed_prior(plant.chain(), seed=1)
    a = idn.identify_on_plant(plant, prior, passes=1, duration=3.0, seed=2)[-1].parameters
    b = idn.identify_on_plant(vx300s.Vx300s(), prior, passes=1, duration=3.0, seed=2)[-1].parameters
    np.testing.assert_array_equal(a, b)


def test_prior_is_a_consistent_rigid_body_model() -> None:
    truth = vx300s.Vx300s().chain()
    prior = idn.perturbed_prior(truth, relative_error=0.2, seed=3)
    p, t = prior.parameters.reshape(6, 13), truth.parameters.reshape(6, 13)
    ratio = p[:, 0] / t[:, 0]
    assert np.all((ratio >= 0.8) & (ratio <= 1.2)) and np.any(np.abs(ratio - 1) > 0.01)
    assert np.all(p[:, 10:] == 0.0)  # no armature, damping or friction known a priori
    for row in p:
        com = row[1:4] / row[0]
        i_c = idn._symmetric(row[4:10]) - row[0] * idn._parallel_axis(com)
        assert np.all(np.linalg.eigvalsh(i_c) > 0)
    rng = np.random.default_rng(0)
    for q in rng.uniform(-1, 1, (20, 6)):
        assert np.all(np.linalg.eigvalsh(prior.mass_matrix(q)) > 0)
