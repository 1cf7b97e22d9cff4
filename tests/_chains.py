"""Shared helpers of the chain tests: random MJCF serial chains and the MuJoCo oracle."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from regrasp.models import SerialChain, chain_dof_indices


def _quat(rng: np.random.Generator) -> str:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return " ".join(f"{x:.17g}" for x in q)


def _vec(v: np.ndarray) -> str:
    return " ".join(f"{x:.17g}" for x in v)


def _inertial(rng: np.random.Generator) -> str:
    a, b = rng.uniform(0.01, 0.1, size=2)
    c = rng.uniform(abs(a - b) + 1e-3, a + b)  # triangle inequality of principal moments
    return (
        f'<inertial pos="{_vec(rng.uniform(-0.1, 0.1, 3))}" quat="{_quat(rng)}" '
        f'mass="{rng.uniform(0.1, 2.0):.17g}" diaginertia="{a:.17g} {b:.17g} {c:.17g}"/>'
    )


def _joint(rng: np.random.Generator, name: str) -> str:
    axis = rng.normal(size=3)
    kind = "slide" if rng.random() < 0.3 else "hinge"
    return (
        f'<joint name="{name}" type="{kind}" axis="{_vec(axis)}" pos="{_vec(rng.uniform(-0.1, 0.1, 3))}" '
        f'ref="{rng.uniform(-0.5, 0.5):.17g}" armature="{rng.uniform(0, 0.1):.17g}" '
        f'damping="{rng.uniform(0, 2):.17g}"/>'
    )


def random_chain_xml(rng: np.random.Generator, n_joints: int) -> str:
    """An MJCF serial chain of `n_joints` hinge/slide joints with random offsets, axes,
    anchors, references and inertias; some bodies carry two joints, some none, and some
    have an off-path child (with a joint of its own) that the chain must lump in."""
    g = rng.normal(size=3)
    g *= 9.81 / np.linalg.norm(g)
    parts = [
        f'<mujoco><compiler angle="radian"/><option gravity="{_vec(g)}"/><worldbody>',
        f'<body name="base" pos="{_vec(rng.uniform(-0.5, 0.5, 3))}" quat="{_quat(rng)}">',
        _inertial(rng),
    ]
    depth = 1
    placed = 0
    k = 0
    while placed < n_joints:
        parts.append(f'<body name="b{k}" pos="{_vec(rng.uniform(-0.3, 0.3, 3))}" quat="{_quat(rng)}">')
        parts.append(_inertial(rng))
        depth += 1
        r = rng.random()
        joints_here = 0 if (r < 0.1 and placed > 0) else (2 if r > 0.9 and n_joints - placed >= 2 else 1)
        for _ in range(joints_here):
            parts.append(_joint(rng, f"j{placed}"))
            placed += 1
        if rng.random() < 0.3:
            parts.append(
                f'<body name="side{k}" pos="{_vec(rng.uniform(-0.2, 0.2, 3))}" quat="{_quat(rng)}">'
                f"{_inertial(rng)}{_joint(rng, f'side_j{k}')}</body>"
            )
        k += 1
    parts.append(f'<site name="tip" pos="{_vec(rng.uniform(-0.2, 0.2, 3))}" quat="{_quat(rng)}"/>')
    parts.append("</body>" * depth)
    parts.append("</worldbody></mujoco>")
    return "".join(parts)


@dataclass
class Oracle:
    """MuJoCo's answers at one state of the chain's joints (all other joints at qpos0,
    at rest)."""

    tip_pos: np.ndarray
    tip_rot: np.ndarray
    rne: np.ndarray
    bias: np.ndarray
    mass: np.ndarray
    jac: np.ndarray
    jac_dot_qdot: np.ndarray


def mujoco_oracle(
    model: mujoco.MjModel,
    chain: SerialChain,
    q: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    site: str,
    rest: np.ndarray | None = None,
) -> Oracle:
    """`rest` is the qpos of the joints off the chain (default qpos0)."""
    data = mujoco.MjData(model)
    qpos_i, dof_i = chain_dof_indices(model, chain)
    data.qpos[:] = model.qpos0 if rest is None else rest
    data.qpos[qpos_i] = q
    data.qvel[:] = 0.0
    data.qvel[dof_i] = qd
    mujoco.mj_forward(model, data)
    data.qacc[:] = 0.0
    data.qacc[dof_i] = qdd
    rne = np.zeros(model.nv)
    mujoco.mj_rne(model, data, 1, rne)
    bias = np.zeros(model.nv)
    mujoco.mj_rne(model, data, 0, bias)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, site)
    jacp = np.zeros((3, model.nv))
    jacr = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, jacr, sid)
    jdp = np.zeros((3, model.nv))
    jdr = np.zeros((3, model.nv))
    mujoco.mj_jacDot(model, data, jdp, jdr, data.site_xpos[sid], int(model.site_bodyid[sid]))
    return Oracle(
        tip_pos=data.site_xpos[sid].copy(),
        tip_rot=data.site_xmat[sid].reshape(3, 3).copy(),
        rne=rne[dof_i],
        bias=bias[dof_i],
        mass=full[np.ix_(dof_i, dof_i)],
        jac=np.vstack([jacp, jacr])[:, dof_i],
        jac_dot_qdot=np.concatenate([jdp @ data.qvel, jdr @ data.qvel]),
    )


def relative_error(actual: np.ndarray, expected: np.ndarray) -> float:
    """max |actual - expected| over max |expected| (or 1 where that is below 1)."""
    return float(np.max(np.abs(actual - expected)) / max(1.0, float(np.max(np.abs(expected)))))
