"""Bad input to the serial chain: unsupported joints, bodies off the path, NaN states and
wrong shapes give clear errors, never a torque."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

import regrasp
from regrasp.models import ComputedTorque, IkNotConverged, chain_from_mjcf
from regrasp.plants import vx300s

ARM = """
<mujoco><worldbody>
  <body name="base">
    <body name="a"><joint name="ja" type="{kind}"/><geom size="0.05" pos="0.1 0 0"/>
      <body name="b" pos="0.2 0 0"><joint name="jb" axis="0 1 0"/><geom size="0.05" pos="0.1 0 0"/>
        <site name="tip" pos="0.2 0 0"/>
      </body>
    </body>
  </body>
  <body name="elsewhere" pos="1 0 0"><geom size="0.05"/><site name="far"/></body>
</worldbody></mujoco>
"""


def model(kind: str = "hinge") -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(ARM.format(kind=kind))


@pytest.fixture(scope="module")
def arm():
    return vx300s.Vx300s().chain()


def test_unsupported_joint_is_named() -> None:
    with pytest.raises(
        ValueError, match=r'joint "ja" of body "a" is a ball joint; a serial chain supports hinge and slide'
    ):
        chain_from_mjcf(model("ball"), "base", "tip")


def test_body_not_on_the_path_is_named() -> None:
    with pytest.raises(
        ValueError, match=r'tip site "far" is on body "elsewhere", which is not a descendant of base body "base"'
    ):
        chain_from_mjcf(model(), "base", "far")
    with pytest.raises(ValueError, match=r'base body "b" is not fixed to the world: body "b" above it has joint "jb"'):
        chain_from_mjcf(model(), "b", "tip")
    with pytest.raises(ValueError, match=r'no body named "nope"'):
        chain_from_mjcf(model(), "nope", "tip")
    with pytest.raises(ValueError, match=r'no site named "nope"'):
        chain_from_mjcf(model(), "base", "nope")
    with pytest.raises(TypeError, match="mujoco.MjModel"):
        chain_from_mjcf("model.xml", "base", "tip")  # type: ignore[arg-type]


@pytest.mark.parametrize("method", ["rnea", "inverse_dynamics", "regressor"])
@pytest.mark.parametrize("arg", [0, 1, 2])
def test_nan_state_is_an_error_naming_the_argument(arm, method: str, arg: int) -> None:
    values = [np.zeros(6), np.zeros(6), np.zeros(6)]
    values[arg][3] = math.nan
    name = ["q", "qd", "qdd"][arg]
    with pytest.raises(ValueError, match=rf"^{name}\[3\] must be finite, got NaN$"):
        getattr(arm, method)(*values)


def test_other_calls_refuse_nan(arm) -> None:
    bad = [0.0, 0.0, math.inf, 0.0, 0.0, 0.0]
    for call in (arm.mass_matrix, arm.jacobian, arm.gravity_forces, arm.forward_kinematics):
        with pytest.raises(ValueError, match=r"^q\[2\] must be finite, got inf$"):
            call(bad)
    with pytest.raises(ValueError, match=r"^qd\[2\] must be finite"):
        arm.jacobian_dot_qdot(np.zeros(6), bad)
    with pytest.raises(ValueError, match=r"^target_pos\[0\] must be finite"):
        arm.ik([math.nan, 0.0, 0.0])


def test_wrong_shapes_give_expected_and_actual(arm) -> None:
    with pytest.raises(ValueError, match=r"^q must have shape \(6,\), got \(5,\)$"):
        arm.rnea(np.zeros(5), np.zeros(6), np.zeros(6))
    with pytest.raises(ValueError, match=r"^qdd must have shape \(6,\), got \[2, 3\]$"):
        arm.rnea(np.zeros(6), np.zeros(6), np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"^qd must have shape \(6,\), got \(7,\)$"):
        arm.bias_forces([0.0] * 6, [0.0] * 7)
    with pytest.raises(TypeError, match=r"^q must be a sequence of 6 floats, got a str$"):
        arm.mass_matrix("abcdef")
    with pytest.raises(ValueError, match=r"^target_rot must have shape \(3, 3\), got \[2, 2\]$"):
        arm.ik([0.3, 0.0, 0.3], np.eye(2))
    with pytest.raises(ValueError, match=r"^parameters must have shape \(78,\), got \(3,\)$"):
        arm.with_parameters(np.zeros(3))


def test_unreachable_ik_target_raises(arm) -> None:
    with pytest.raises(IkNotConverged, match="did not converge") as info:
        arm.ik([3.0, 0.0, 0.0], max_iterations=50)
    assert isinstance(info.value, regrasp.RegraspError)
    with pytest.raises(ValueError, match=r"^damping must be finite and > 0, got -1$"):
        arm.ik([0.3, 0.0, 0.3], damping=-1.0)


def test_computed_torque_refuses_nan_and_bad_gains(arm) -> None:
    law = ComputedTorque(arm, kp=[100.0] * 6, kd=[20.0] * 6, torque_limit=vx300s.TORQUE_LIMITS)
    z = np.zeros(6)
    with pytest.raises(ValueError, match=r"^qd_des\[0\] must be finite, got NaN$"):
        law.update(z, z, z, [math.nan, 0, 0, 0, 0, 0], z)
    with pytest.raises(ValueError, match=r"^kp must be >= 0, got -1$"):
        ComputedTorque(arm, kp=[-1.0] * 6, kd=[20.0] * 6, torque_limit=vx300s.TORQUE_LIMITS)
    with pytest.raises(ValueError, match=r"^torque_limit must have shape \(6,\), got \(2,\)$"):
        ComputedTorque(arm, kp=[1.0] * 6, kd=[1.0] * 6, torque_limit=[1.0, 2.0])
