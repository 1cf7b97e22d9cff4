"""The Rust serial chain against MuJoCo itself: forward kinematics, mj_jacSite, mj_jacDot,
mj_rne (with and without qdd), mj_fullM and mj_inverse, to 1e-9 relative, on the ViperX
arm and on 100 randomly generated chains."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from _chains import mujoco_oracle, random_chain_xml, relative_error
from regrasp.models import chain_dof_indices, chain_from_mjcf
from regrasp.plants import vx300s

TOL = 1e-9


def check_against_mujoco(
    model: mujoco.MjModel, chain, rng: np.random.Generator, site: str, states: int, rest: np.ndarray | None = None
) -> float:
    worst = 0.0
    n = chain.dof
    for _ in range(states):
        q = rng.uniform(-np.pi, np.pi, n)
        qd = rng.uniform(-3.0, 3.0, n)
        qdd = rng.uniform(-10.0, 10.0, n)
        o = mujoco_oracle(model, chain, q, qd, qdd, site, rest)
        pos, rot = chain.forward_kinematics(q)
        errors = {
            "tip position": relative_error(pos, o.tip_pos),
            "tip rotation": relative_error(rot, o.tip_rot),
            "rnea vs mj_rne": relative_error(chain.rnea(q, qd, qdd), o.rne),
            "bias vs mj_rne(flg_acc=0)": relative_error(chain.bias_forces(q, qd), o.bias),
            "mass matrix vs mj_fullM": relative_error(chain.mass_matrix(q), o.mass),
            "jacobian vs mj_jacSite": relative_error(chain.jacobian(q), o.jac),
            "J̇q̇ vs mj_jacDot": relative_error(chain.jacobian_dot_qdot(q, qd), o.jac_dot_qdot),
        }
        for what, err in errors.items():
            assert err <= TOL, f"{what}: relative error {err:.2e} at q={q}"
        worst = max(worst, *errors.values())
    return worst


def test_arm_agrees_with_mujoco() -> None:
    model = vx300s.load_model()
    chain = chain_from_mjcf(model, vx300s.BASE_BODY, vx300s.TIP_SITE)
    assert chain.joint_names == list(vx300s.ARM_JOINTS)
    worst = check_against_mujoco(model, chain, np.random.default_rng(1), vx300s.TIP_SITE, states=50)
    print(f"ViperX (fingers at qpos0): worst relative error {worst:.1e}")
    # The plant's chain welds the fingers where the jaws are; MuJoCo with the jaws there.
    plant = vx300s.Vx300s()
    for opening in (vx300s.GRIPPER_OPEN, vx300s.GRIPPER_CLOSED):
        rest = model.qpos0.copy()
        rest[plant.finger_qpos], rest[plant.finger_qpos + 1] = opening, -opening
        worst = check_against_mujoco(model, plant.chain(opening), np.random.default_rng(2), vx300s.TIP_SITE, 20, rest)
        print(f"ViperX (jaws at {opening} m): worst relative error {worst:.1e}")
    with pytest.raises(ValueError, match=r"qpos must have shape \(8,\), got \(3,\)"):
        chain_from_mjcf(model, vx300s.BASE_BODY, vx300s.TIP_SITE, np.zeros(3))


def test_one_hundred_random_chains_agree_with_mujoco() -> None:
    rng = np.random.default_rng(2026)
    worst = 0.0
    for i in range(100):
        n = int(rng.integers(1, 9))
        xml = random_chain_xml(rng, n)
        model = mujoco.MjModel.from_xml_string(xml)
        chain = chain_from_mjcf(model, "base", "tip")
        assert chain.dof == n, f"chain {i}"
        worst = max(worst, check_against_mujoco(model, chain, rng, "tip", states=3))
    print(f"100 random chains: worst relative error {worst:.1e}")


def test_inverse_dynamics_matches_mj_inverse_on_the_arm() -> None:
    # Constraints off (mj_inverse would add limit and frictionloss forces) and the
    # continuous-time inverse (invdiscrete would fold in the implicit damping).
    model = vx300s.load_model()
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    model.opt.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_INVDISCRETE)
    model.dof_frictionloss[:] = 0.0
    chain = chain_from_mjcf(model, vx300s.BASE_BODY, vx300s.TIP_SITE)
    qpos_i, dof_i = chain_dof_indices(model, chain)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(3)
    for _ in range(20):
        q, qd, qdd = rng.uniform(-1, 1, 6), rng.uniform(-3, 3, 6), rng.uniform(-10, 10, 6)
        data.qpos[:] = model.qpos0
        data.qpos[qpos_i] = q
        data.qvel[:] = 0.0
        data.qvel[dof_i] = qd
        data.qacc[:] = 0.0
        data.qacc[dof_i] = qdd
        mujoco.mj_inverse(model, data)
        err = relative_error(chain.inverse_dynamics(q, qd, qdd), data.qfrc_inverse[dof_i])
        assert err <= TOL, err


def test_jacobian_and_jdot_match_finite_differences_on_the_arm() -> None:
    chain = vx300s.Vx300s().chain()
    rng = np.random.default_rng(4)
    h = 1e-6
    for _ in range(10):
        q, qd = rng.uniform(-1, 1, 6), rng.uniform(-2, 2, 6)
        p1, r1 = chain.forward_kinematics(q + h * qd)
        p0, r0 = chain.forward_kinematics(q - h * qd)
        v = (p1 - p0) / (2 * h)
        dr = (r1 - r0) / (2 * h)
        _, r = chain.forward_kinematics(q)
        w_hat = dr @ r.T
        w = np.array([w_hat[2, 1], w_hat[0, 2], w_hat[1, 0]])
        np.testing.assert_allclose(chain.jacobian(q) @ qd, np.concatenate([v, w]), atol=1e-7)
        jd = (chain.jacobian(q + h * qd) @ qd - chain.jacobian(q - h * qd) @ qd) / (2 * h)
        np.testing.assert_allclose(chain.jacobian_dot_qdot(q, qd), jd, atol=1e-6)


def test_ik_reaches_poses_of_the_arm() -> None:
    chain = vx300s.Vx300s().chain()
    rng = np.random.default_rng(5)
    ranges = chain.joint_ranges
    for _ in range(20):
        q = rng.uniform(np.maximum(ranges[:, 0], -1.2), np.minimum(ranges[:, 1], 1.2))
        pos, rot = chain.forward_kinematics(q)
        q0 = q + rng.uniform(-0.2, 0.2, 6)
        sol = chain.ik(pos, rot, q0)
        p, r = chain.forward_kinematics(sol)
        assert np.linalg.norm(p - pos) < 1e-9 and np.linalg.norm(r - rot) < 1e-8
        assert np.all(sol >= ranges[:, 0]) and np.all(sol <= ranges[:, 1])
        sol_p = chain.ik(pos, None, q0)
        assert np.linalg.norm(chain.forward_kinematics(sol_p)[0] - pos) < 1e-9


@pytest.mark.parametrize("n", [1, 8])
def test_regressor_times_parameters_is_inverse_dynamics(n: int) -> None:
    rng = np.random.default_rng(n)
    chain = chain_from_mjcf(mujoco.MjModel.from_xml_string(random_chain_xml(rng, n)), "base", "tip")
    q, qd, qdd = rng.normal(size=(3, n))
    y = chain.regressor(q, qd, qdd)
    assert y.shape == (n, 13 * n)
    np.testing.assert_allclose(y @ chain.parameters, chain.inverse_dynamics(q, qd, qdd), rtol=1e-10, atol=1e-12)
    assert len(chain.parameter_names) == 13 * n
    same = chain.with_parameters(chain.parameters)
    np.testing.assert_array_equal(same.rnea(q, qd, qdd), chain.rnea(q, qd, qdd))
