"""Times inverse dynamics of the 6-DoF ViperX arm from Python, side by side in one run:
``SerialChain.rnea`` (regrasp), ``mujoco.mj_rne`` and Pinocchio's ``rnea`` (PyPI ``pin``,
the ``bench`` extra), each model built from the same MJCF figures, and checked against
each other before timing.

    pip install -e ".[bench]"
    cargo bench -p regrasp-control --bench rnea    # optional: adds rust_ns
    python benches/rnea.py

MuJoCo's ``mj_rne`` needs the kinematics of the state first, so ``mujoco_py_ns`` times
what a call from a state costs (write qpos/qvel/qacc, ``mj_kinematics``, ``mj_comPos``,
``mj_comVel``, ``mj_rne``); ``mujoco_rne_only_ns`` times ``mj_rne`` alone on kinematics
already computed. regrasp and Pinocchio compute everything from (q, qd, qdd) in the call.

The last line printed is one JSON object: rust_ns (criterion's median, when the cargo
bench has run), regrasp_py_ns, mujoco_py_ns, mujoco_rne_only_ns, pin_py_ns, noop_ns and
the ratios pin_over_regrasp and mujoco_over_regrasp.
"""

from __future__ import annotations

import json
import pathlib
import sys

import mujoco
import numpy as np
import pinocchio as pin

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import regrasp._native as native
from _timing import criterion_median_ns, interleaved_median_ns
from regrasp.models import chain_dof_indices, chain_from_mjcf
from regrasp.plants import vx300s


def _se3(model: mujoco.MjModel, pos: np.ndarray, quat: np.ndarray) -> pin.SE3:
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat)
    return pin.SE3(rot.reshape(3, 3), np.asarray(pos, dtype=float))


def _inertia(model: mujoco.MjModel, body: int) -> pin.Inertia:
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.body_iquat[body])
    r = rot.reshape(3, 3)
    return pin.Inertia(
        float(model.body_mass[body]), model.body_ipos[body].copy(), r @ np.diag(model.body_inertia[body]) @ r.T
    )


def pinocchio_arm(model: mujoco.MjModel, joints: list[str]) -> pin.Model:
    """A Pinocchio model of the chain of `joints` (hinges with their anchors at the body
    origin, as in the ViperX), the bodies hanging off the last one welded to it at qpos0."""
    pm = pin.Model()
    pm.gravity = pin.Motion(np.array(model.opt.gravity, dtype=float), np.zeros(3))
    parent = 0
    bodies = []
    for name in joints:
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        b = int(model.jnt_bodyid[j])
        assert np.allclose(model.jnt_pos[j], 0.0) and model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
        placement = _se3(model, model.body_pos[b], model.body_quat[b])
        joint = pin.JointModelRevoluteUnaligned(model.jnt_axis[j].copy())
        parent = pm.addJoint(parent, joint, placement, name)
        pm.appendBodyToJoint(parent, _inertia(model, b), pin.SE3.Identity())
        bodies.append(b)
    last = bodies[-1]
    for child in range(model.nbody):
        if model.body_parentid[child] == last:
            pm.appendBodyToJoint(
                parent, _inertia(model, child), _se3(model, model.body_pos[child], model.body_quat[child])
            )
    return pm


def main() -> None:
    model = vx300s.load_model()
    chain = chain_from_mjcf(model, vx300s.BASE_BODY, vx300s.TIP_SITE)
    qpos_i, dof_i = chain_dof_indices(model, chain)
    data = mujoco.MjData(model)
    pm = pinocchio_arm(model, chain.joint_names)
    pd = pm.createData()

    q = np.array([0.1, -0.5, 0.7, 0.2, -0.3, 0.4])
    qd = np.array([0.5, -1.0, 1.5, 0.3, -2.0, 1.0])
    qdd = np.array([2.0, -3.0, 4.0, 1.0, -5.0, 6.0])
    out = np.zeros(model.nv)

    def mujoco_call() -> np.ndarray:
        data.qpos[qpos_i] = q
        data.qvel[dof_i] = qd
        data.qacc[dof_i] = qdd
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_comVel(model, data)
        mujoco.mj_rne(model, data, 1, out)
        return out

    def mujoco_rne_only() -> None:
        mujoco.mj_rne(model, data, 1, out)

    ours = chain.rnea(q, qd, qdd)
    theirs_mj = mujoco_call()[dof_i].copy()
    theirs_pin = pin.rnea(pm, pd, q, qd, qdd).copy()
    for name, other in [("mj_rne", theirs_mj), ("pin.rnea", theirs_pin)]:
        err = np.max(np.abs(ours - other)) / max(1.0, np.max(np.abs(other)))
        if err > 1e-9:
            raise SystemExit(f"regrasp rnea disagrees with {name}: relative error {err:.2e}")

    times = interleaved_median_ns(
        {
            "regrasp": lambda: chain.rnea(q, qd, qdd),
            "mujoco": mujoco_call,
            "mujoco_rne_only": mujoco_rne_only,
            "pin": lambda: pin.rnea(pm, pd, q, qd, qdd),
            "noop": native.noop,
        },
        number=5_000,
    )
    result = {
        "rust_ns": criterion_median_ns("rnea"),
        "regrasp_py_ns": round(times["regrasp"], 1),
        "mujoco_py_ns": round(times["mujoco"], 1),
        "mujoco_rne_only_ns": round(times["mujoco_rne_only"], 1),
        "pin_py_ns": round(times["pin"], 1),
        "noop_ns": round(times["noop"], 1),
        "pin_over_regrasp": round(times["pin"] / times["regrasp"], 2),
        "mujoco_over_regrasp": round(times["mujoco"] / times["regrasp"], 2),
    }
    print("the three agree to 1e-9 relative at the timed state")
    print(f"regrasp chain.rnea          {result['regrasp_py_ns']:9.1f} ns")
    print(f"pinocchio pin.rnea          {result['pin_py_ns']:9.1f} ns   pin / regrasp {result['pin_over_regrasp']:.2f}")
    print(
        f"mujoco state + mj_rne       {result['mujoco_py_ns']:9.1f} ns   mujoco / regrasp {result['mujoco_over_regrasp']:.2f}"
    )
    print(f"mujoco mj_rne alone         {result['mujoco_rne_only_ns']:9.1f} ns")
    print(f"no-op pyo3 call             {result['noop_ns']:9.1f} ns")
    if result["rust_ns"] is not None:
        print(f"Rust rnea (criterion)       {result['rust_ns']:9.1f} ns")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
