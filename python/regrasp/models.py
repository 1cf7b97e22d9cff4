"""Serial-chain models of arms built from MuJoCo models: kinematics and rigid-body dynamics
in the Rust core.

:func:`chain_from_mjcf` reads a compiled :class:`mujoco.MjModel` and returns a
:class:`SerialChain` from a base body to a tip site. The chain holds the joint axes and
origins, each link's inertial parameters (bodies welded to a link, and subtrees hanging
off the path such as a gripper's fingers, are lumped into it with their own joints held
at ``qpos0``) and each joint's armature, damping and frictionloss.

What the dynamics calls include, compared with MuJoCo:

========================  ======================  ============  ========  ==================
``SerialChain``           MuJoCo                  rigid bodies  armature  damping, friction
========================  ======================  ============  ========  ==================
``rnea(q, qd, qdd)``      ``mj_rne``              yes           no        no
``bias_forces(q, qd)``    ``qfrc_bias``           yes           no        no
``mass_matrix(q)``        ``mj_fullM``            yes           yes       no
``inverse_dynamics``      ``mj_inverse`` [1]_     yes           yes       yes
========================  ======================  ============  ========  ==================

.. [1] Without contacts, limits or frictionloss constraints. MuJoCo's ``frictionloss`` is a
   soft constraint; the chain models it as Coulomb friction ``f tanh(qd / 0.05 rad/s)``.

Frames: positions, rotations and Jacobians are in the model's world frame (the base is
fixed in it); the Jacobian's rows are ``[linear velocity of the tip point; angular
velocity]``, as ``mj_jacSite``'s ``jacp`` over ``jacr``.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt

from regrasp._native import MAX_DOF, ComputedTorque, IkNotConverged, SerialChain

__all__ = [
    "MAX_DOF",
    "ComputedTorque",
    "IkNotConverged",
    "SerialChain",
    "chain_dof_indices",
    "chain_from_mjcf",
    "mjcf_tree",
]

_HINGE_OR_SLIDE = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))


def _names(model: mujoco.MjModel, obj: mujoco.mjtObj, count: int) -> list[str]:
    return [mujoco.mj_id2name(model, obj, i) or "" for i in range(count)]


def chain_from_mjcf(
    model: mujoco.MjModel, base_body: str, tip_site: str, qpos: npt.ArrayLike | None = None
) -> SerialChain:
    """The serial chain of `model` from `base_body` to `tip_site`.

    Every hinge and slide joint of the bodies below `base_body`, down to the body that
    carries `tip_site`, becomes a joint of the chain, in order; ``chain.joint_names`` lists
    them. Joint values are MuJoCo's ``qpos`` for those joints. Subtrees off the path
    (fingers) are welded to their link with their joints held at `qpos` (shape
    ``(model.nq,)``; only off-path hinge and slide entries are read), by default
    ``model.qpos0``.

    Raises ValueError when a body or site does not exist, when the site's body does not
    descend from `base_body`, when the base moves with respect to the world, when a joint
    on the path (or welded onto it) is a ball or free joint, or when the path has no joint
    or more than :data:`MAX_DOF`.
    """
    return SerialChain.from_mjcf(mjcf_tree(model, qpos), base_body, tip_site)


def mjcf_tree(model: mujoco.MjModel, qpos: npt.ArrayLike | None = None) -> dict[str, Any]:
    """The body tree :func:`chain_from_mjcf` builds a chain from (``SerialChain.from_mjcf``'s
    mapping, as JSON-ready lists): every body, joint and site of ``model``, off-path
    joints held at ``qpos`` (default ``model.qpos0``), and gravity. The controller host
    builds its chains from it (``regrasp-host --config``)."""
    if not isinstance(model, mujoco.MjModel):
        raise TypeError(f"model must be a mujoco.MjModel, got {type(model).__name__}")
    nj = model.njnt
    types = model.jnt_type.astype(int)
    hinge_or_slide = np.isin(types, _HINGE_OR_SLIDE)
    qpos0 = np.where(hinge_or_slide, model.qpos0[model.jnt_qposadr], 0.0)
    if qpos is None:
        hold = qpos0
    else:
        held = np.asarray(qpos, dtype=float)
        if held.shape != (model.nq,):
            raise ValueError(f"qpos must have shape ({model.nq},), got {held.shape}")
        hold = np.where(hinge_or_slide, held[model.jnt_qposadr], 0.0)
    dof = model.jnt_dofadr
    body_names = _names(model, mujoco.mjtObj.mjOBJ_BODY, model.nbody)
    bodies = [
        {
            "name": body_names[i],
            "parent": int(model.body_parentid[i]),
            "pos": model.body_pos[i].tolist(),
            "quat": model.body_quat[i].tolist(),
            "ipos": model.body_ipos[i].tolist(),
            "iquat": model.body_iquat[i].tolist(),
            "mass": float(model.body_mass[i]),
            "inertia": model.body_inertia[i].tolist(),
        }
        for i in range(model.nbody)
    ]
    joint_names = _names(model, mujoco.mjtObj.mjOBJ_JOINT, nj)
    joints = [
        {
            "name": joint_names[j],
            "kind": int(types[j]),
            "body": int(model.jnt_bodyid[j]),
            "pos": model.jnt_pos[j].tolist(),
            "axis": model.jnt_axis[j].tolist(),
            "qpos0": float(qpos0[j]),
            "hold": float(hold[j]),
            "range": model.jnt_range[j].tolist() if model.jnt_limited[j] else None,
            "armature": float(model.dof_armature[dof[j]]),
            "damping": float(model.dof_damping[dof[j]]),
            "frictionloss": float(model.dof_frictionloss[dof[j]]),
        }
        for j in range(nj)
    ]
    site_names = _names(model, mujoco.mjtObj.mjOBJ_SITE, model.nsite)
    sites = [
        {
            "name": site_names[k],
            "body": int(model.site_bodyid[k]),
            "pos": model.site_pos[k].tolist(),
            "quat": model.site_quat[k].tolist(),
        }
        for k in range(model.nsite)
    ]
    gravity_off = model.opt.disableflags & int(mujoco.mjtDisableBit.mjDSBL_GRAVITY)
    gravity = [0.0, 0.0, 0.0] if gravity_off else [float(g) for g in model.opt.gravity]
    return {"bodies": bodies, "joints": joints, "sites": sites, "gravity": gravity}


def chain_dof_indices(model: mujoco.MjModel, chain: SerialChain) -> tuple[np.ndarray, np.ndarray]:
    """``(qpos indices, dof indices)`` of the chain's joints in `model`, in chain order."""
    ids = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name) for name in chain.joint_names]
    return model.jnt_qposadr[ids].copy(), model.jnt_dofadr[ids].copy()
