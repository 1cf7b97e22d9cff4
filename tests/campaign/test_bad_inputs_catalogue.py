"""The catalogue of refused inputs: each bad input below is called, must be refused with
the stated exception and a message naming what was wrong, and docs/bad-inputs.md is
the table of them, generated here. The test fails when the file is stale; rewrite it
with ``REGRASP_WRITE_CATALOGUE=1 pytest tests/campaign/test_bad_inputs_catalogue.py``.
"""

from __future__ import annotations

import math
import os
import pathlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from _fuzz_targets import arm, message_of
from regrasp import _native as N

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "bad-inputs.md"


@dataclass(frozen=True)
class Bad:
    group: str
    call: str  # as a user would write it
    run: Callable[[], Any]
    exception: type[BaseException]
    names: str  # what the message must name


def finger() -> N.PlanarFinger:
    return N.PlanarFinger.paper("left")


def digit() -> N.FiveBarDigit:
    return N.FiveBarDigit([0.015, 0.0], 0.075, 0.015)


def inhand() -> N.InHandController:
    return N.InHandController(N.InHandController.defaults(0.03))


def inhand_defaults(**change: Any) -> dict[str, Any]:
    config = dict(N.InHandController.defaults(0.03))
    config.update(change)
    return config


def scoop_running() -> N.ScoopController:
    c = N.ScoopController(N.ScoopPlan())
    c.update(1_000_000, N.ScoopPlan().approach())
    return c


def throwcatch() -> N.ThrowCatchController:
    return N.ThrowCatchController(arm())


def four_finger(**change: Any) -> N.FourFingerController:
    from _fuzz_targets import four_finger_chains

    config = dict(N.FourFingerController.defaults())
    config.update(change)
    return N.FourFingerController(config, list(four_finger_chains()))


def four_finger_config(**change: Any) -> None:
    """The four-finger config of a pipe of another friction (validated)."""
    from regrasp.experiments.fourfinger.config import FourFingerConfig, ObjectSection

    FourFingerConfig(object=ObjectSection(friction=change["friction"]))


def four_finger_started(**change: Any) -> None:
    """Builds the controller of the four-finger trial (the pipe's friction replaced, the
    paper's h_g fixed, the config's own check bypassed) and resets it at the grasp: the
    controller refuses it too."""
    from regrasp.experiments.fourfinger.config import FourFingerConfig, ObjectSection, RegraspSection
    from regrasp.experiments.fourfinger.trial import FourFingerTrial, build

    config = FourFingerConfig.model_construct(
        object=ObjectSection(friction=change["friction"]), regrasp=RegraspSection(grasp_force=1.5)
    )
    build(FourFingerTrial.of(config, "smooth", (0, 1, 3), (0, 2, 3)), 0)


def unreachable_contact() -> None:
    from regrasp.plants.four_finger_hand import HandParameters, finger_ik

    finger_ik(HandParameters(), 2, np.array([0.3, 0.0, 0.03]))


def loop() -> N.RtLoop:
    return N.RtLoop("sim", {}, {})


def loop_with_task() -> N.RtLoop:
    lp = loop()
    lp.add_task({"name": "a", "period_ns": 1000}, lambda t, p: None)
    return lp


Q6 = [0.0] * 6
ID = [1.0, 0.0, 0.0, 0.0]
POSE = ([0.0, 0.0, 0.0], ID)

CATALOGUE: list[Bad] = [
    # --- planar finger ---
    Bad(
        "finger",
        "PlanarFinger(-0.06, 0.04, 0.008, 0.045, 'left')",
        lambda: N.PlanarFinger(-0.06, 0.04, 0.008, 0.045, "left"),
        ValueError,
        "l1",
    ),
    Bad(
        "finger",
        "PlanarFinger(0.06, 0.04, 0.008, 0.045, 'up')",
        lambda: N.PlanarFinger(0.06, 0.04, 0.008, 0.045, "up"),
        ValueError,
        "side",
    ),
    Bad(
        "finger",
        "PlanarFinger(nan, 0.04, 0.008, 0.045, 'left')",
        lambda: N.PlanarFinger(math.nan, 0.04, 0.008, 0.045, "left"),
        ValueError,
        "l1",
    ),
    Bad(
        "finger", "PlanarFinger.paper('left').joint2('a', 0.0)", lambda: finger().joint2("a", 0.0), TypeError, "theta1"
    ),  # type: ignore[arg-type]
    Bad("finger", "finger.tip_center(0.0, inf)", lambda: finger().tip_center(0.0, math.inf), ValueError, "theta2"),
    Bad(
        "finger",
        "finger.tip_center(1e308, 1e308)",
        lambda: finger().tip_center(1e308, 1e308),
        ValueError,
        "theta1 must be within",
    ),
    Bad(
        "finger",
        "finger.theta_f(0.0, 1e308, 1e308)",
        lambda: finger().theta_f(0.0, 1e308, 1e308),
        ValueError,
        "theta2 must be within",
    ),
    Bad(
        "finger",
        "finger.tip_center_ik([1.0, 0.0])",
        lambda: finger().tip_center_ik([1.0, 0.0]),
        ValueError,
        "out of reach",
    ),
    Bad(
        "finger",
        "finger.tip_center_ik([0.08, 0.0], elbow='up')",
        lambda: finger().tip_center_ik([0.08, 0.0], elbow="up"),
        ValueError,
        "elbow",
    ),  # type: ignore[arg-type]
    Bad(
        "finger",
        "finger.rolling_ik(0, 0, 0, center=[0, 0, 0], velocity=[0, 0, 1])",
        lambda: finger().rolling_ik(0, 0, 0, [0, 0, 0], [0, 0, 1]),
        ValueError,
        "center",
    ),
    Bad(
        "finger",
        "finger.rolling_ik(0, 0, 0, center=np.zeros((2, 2)), velocity=[0, 0, 1])",
        lambda: finger().rolling_ik(0, 0, 0, np.zeros((2, 2)), [0, 0, 1]),
        ValueError,
        "center",
    ),
    Bad(
        "finger",
        "finger.rolling_ik(0, 0, 0, center='ab', velocity=[0, 0, 1])",
        lambda: finger().rolling_ik(0, 0, 0, "ab", [0, 0, 1]),
        TypeError,
        "center",
    ),
    Bad(
        "finger",
        "finger.rolling_ik(0, 0, 0, center=[0, 0], velocity=[0, nan, 1])",
        lambda: finger().rolling_ik(0, 0, 0, [0, 0], [0, math.nan, 1]),
        ValueError,
        "velocity",
    ),
    Bad(
        "finger",
        "finger.rolling_ik(0, 0, 0, center=[0, 0], velocity=np.array([1j, 0, 1]))",
        lambda: finger().rolling_ik(0, 0, 0, [0, 0], np.array([1j, 0, 1])),
        TypeError,
        "velocity",
    ),
    Bad(
        "finger",
        "finger.rotate_in_place(0.0, 4.95, -1.11, center=(1e8, 1e300), omega=-1e300)",
        lambda: finger().rotate_in_place(0.0, 4.95, -1.11, center=(1e8, 1e300), omega=-1e300),
        ValueError,
        "object twist",
    ),
    Bad(
        "finger",
        "finger.rolling_ik(0.3, 0.9, 0, center=[0, 0], velocity=[1.7e308, -1.7e308, 0])",
        lambda: finger().rolling_ik(0.3, 0.9, 0.0, [0.0, 0.0], [1.7e308, -1.7e308, 0.0]),
        ValueError,
        "overflows",
    ),
    Bad(
        "finger",
        "finger.rotate_in_place(theta2 at the singularity)",
        lambda: finger().rotate_in_place(
            0.0,
            finger().singular_theta2(math.pi / 2),
            math.pi / 2 - finger().singular_theta2(math.pi / 2) + math.pi / 2,
            [0.01, 0.0],
            1.0,
        ),
        N.SingularConfiguration,
        "singular",
    ),
    # --- five-bar digit ---
    Bad("five-bar", "digit.tip(nan, 1.0)", lambda: digit().tip(math.nan, 1.0), ValueError, "theta0"),
    Bad("five-bar", "digit.tip_jacobian(1.0, inf)", lambda: digit().tip_jacobian(1.0, math.inf), ValueError, "theta1"),
    Bad(
        "five-bar",
        "FiveBarDigit([0, 0], 0.075, nan)",
        lambda: N.FiveBarDigit([0, 0], 0.075, math.nan),
        ValueError,
        "tip length",
    ),
    Bad(
        "five-bar",
        "digit.tip_ik([1.0, 0.0], 'positive')",
        lambda: digit().tip_ik([1.0, 0.0], "positive"),
        ValueError,
        "out of reach",
    ),
    # --- serial chain and dynamics ---
    Bad(
        "chain",
        "arm.rnea([nan, 0, 0, 0, 0, 0], qd, qdd)",
        lambda: arm().rnea([math.nan, 0, 0, 0, 0, 0], Q6, Q6),
        ValueError,
        "q[0]",
    ),
    Bad(
        "chain",
        "arm.mass_matrix(np.zeros(5))",
        lambda: arm().mass_matrix(np.zeros(5)),
        ValueError,
        "q must have shape (6,)",
    ),
    Bad("chain", "arm.gravity_forces(None)", lambda: arm().gravity_forces(None), TypeError, "q"),  # type: ignore[arg-type]
    Bad(
        "chain",
        "arm.bias_forces(q, [0, 0, 0, 0, 0, 1e300])",
        lambda: arm().bias_forces(Q6, [0, 0, 0, 0, 0, 1e300]),
        ValueError,
        "bias forces",
    ),
    Bad(
        "chain",
        "arm.jacobian_dot_qdot(q, [0, 0, 0, 0, 0, 1e300])",
        lambda: arm().jacobian_dot_qdot(Q6, [0, 0, 0, 0, 0, 1e300]),
        ValueError,
        "jacobian_dot_qdot",
    ),
    Bad("chain", "arm.ik([10, 0, 0])", lambda: arm().ik([10.0, 0.0, 0.0]), N.IkNotConverged, "did not converge"),
    Bad(
        "chain", "arm.ik([0, 0, 1.7e308])", lambda: arm().ik([0.0, 0.0, 1.7e308]), N.IkNotConverged, "did not converge"
    ),
    Bad(
        "chain",
        "arm.ik(p, max_iterations=2**64)",
        lambda: arm().ik([0.3, 0.0, 0.3], max_iterations=2**64),
        ValueError,
        "max_iterations",
    ),
    Bad(
        "chain",
        "SerialChain.from_mjcf(tree, 'base_link', 'nope')",
        lambda: N.SerialChain.from_mjcf(_tree(), "base_link", "nope"),
        ValueError,
        "site",
    ),
    Bad(
        "chain",
        "SerialChain.from_mjcf(None, 'base_link', 'pinch')",
        lambda: N.SerialChain.from_mjcf(None, "base_link", "pinch"),
        ValueError,
        "config field",
    ),  # type: ignore[arg-type]
    Bad(
        "chain",
        "ComputedTorque(arm, kp, kd, [-1] * 6)",
        lambda: N.ComputedTorque(arm(), [1.0] * 6, [1.0] * 6, [-1.0] * 6),
        ValueError,
        "torque_limit",
    ),
    Bad(
        "chain",
        "ComputedTorque(...).update(q, [0]*5 + [1e300], ...)",
        lambda: N.ComputedTorque(arm(), [400.0] * 6, [40.0] * 6, [35.0] * 6).update(
            Q6, [0, 0, 0, 0, 0, 1e300], Q6, Q6, Q6
        ),
        ValueError,
        "overflows",
    ),
    # --- in-hand controller ---
    Bad(
        "in-hand",
        "InHandController.defaults(nan)",
        lambda: N.InHandController.defaults(math.nan),
        ValueError,
        "object_size",
    ),
    Bad(
        "in-hand",
        "InHandController({..., 'omega': 'fast'})",
        lambda: N.InHandController(inhand_defaults(omega="fast")),
        ValueError,
        "config field omega",
    ),
    Bad(
        "in-hand",
        "InHandController({..., 'no_such_field': 1})",
        lambda: N.InHandController(inhand_defaults(no_such_field=1)),
        ValueError,
        "no_such_field",
    ),
    Bad(
        "in-hand",
        "InHandController({..., 'release_theta_f': 2.0})",
        lambda: N.InHandController(inhand_defaults(release_theta_f=2.0)),
        ValueError,
        "release_theta_f",
    ),
    Bad(
        "in-hand",
        "controller.update(0, [0, 0, 0, nan])",
        lambda: inhand().update(0, [0.0, 0.0, 0.0, math.nan]),
        ValueError,
        "measurement right.theta2",
    ),
    Bad(
        "in-hand",
        "controller.update(2**64, q)",
        lambda: inhand().update(2**64, [0.5, 1.0, -0.5, -1.0]),
        ValueError,
        "t_ns",
    ),
    Bad(
        "in-hand",
        "controller.update(t, q) twice at the same t",
        lambda: [
            inhand_same := inhand(),
            inhand_same.update(5, [0.5, 1.0, -0.5, -1.0]),
            inhand_same.update(5, [0.5, 1.0, -0.5, -1.0]),
        ],
        ValueError,
        "update time must increase",
    ),
    # A jump such as [0, 2.3e305, 0, 1.4] then zeros is no longer refused: it implies a joint
    # rate beyond max_joint_rate and is held on the prediction (crates/control/tests/
    # controller_properties.rs), so its velocity estimate cannot overflow.
    Bad(
        "in-hand",
        "InHandController({..., 'max_joint_rate': 0.0})",
        lambda: N.InHandController(inhand_defaults(max_joint_rate=0.0)),
        ValueError,
        "max_joint_rate",
    ),
    # --- throw and catch ---
    Bad(
        "throw-catch",
        "ThrowCatchController(arm, {'kp': [1.0]})",
        lambda: N.ThrowCatchController(arm(), {"kp": [1.0]}),
        ValueError,
        "kp",
    ),
    Bad("throw-catch", "ThrowCatchController('arm')", lambda: N.ThrowCatchController("arm"), TypeError, "model"),  # type: ignore[arg-type]
    Bad(
        "throw-catch",
        "controller.update(0, q, [0]*5 + [1e300])",
        lambda: throwcatch().update(0, Q6, [0, 0, 0, 0, 0, 1e300]),
        ValueError,
        "overflows",
    ),
    Bad(
        "throw-catch",
        "controller.update(0, q, qd, camera=(0, [0, 0, 0], [2, 0, 0, 0]))",
        lambda: throwcatch().update(0, Q6, Q6, camera=(0, [0, 0, 0], [2.0, 0, 0, 0])),
        ValueError,
        "camera quaternion",
    ),
    Bad(
        "throw-catch",
        "controller.preview(q, [0, 0, 1.7e308], [1, 0, 0, 0])",
        lambda: throwcatch().preview(Q6, [0.0, 0.0, 1.7e308], [1.0, 0.0, 0.0, 0.0]),
        ValueError,
        "object start position",
    ),
    Bad(
        "throw-catch",
        "throw_error(pose, pose, pose, pose, jaw_axis=[0, 0, 0])",
        lambda: N.throw_error(POSE, POSE, POSE, POSE, jaw_axis=[0.0, 0.0, 0.0]),
        ValueError,
        "jaw axis",
    ),
    Bad(
        "throw-catch",
        "refine_residual((0, 0), (0, 0, 0))",
        lambda: N.refine_residual((0.0, 0.0), (0.0, 0.0, 0.0)),
        ValueError,
        "residual",
    ),  # type: ignore[arg-type]
    # --- scoop ---
    Bad("scoop", "ScoopPlan({'alpha': 3.0})", lambda: N.ScoopPlan({"alpha": 3.0}), ValueError, "alpha"),
    Bad(
        "scoop",
        "ScoopPlan({'torque_limit': -1.0})",
        lambda: N.ScoopPlan({"torque_limit": -1.0}),
        ValueError,
        "torque_limit",
    ),
    Bad(
        "scoop",
        "scoop.update(t, [0, 0, 0, nan])",
        lambda: scoop_running().update(2_000_000, [0.0, 0.0, 0.0, math.nan]),
        ValueError,
        "encoder position[3]",
    ),
    Bad(
        "scoop",
        "scoop.update(t + 1, [1e300, 0, 0, 0])",
        lambda: scoop_running().update(1_000_001, [1e300, 0.0, 0.0, 0.0]),
        ValueError,
        "joint velocity",
    ),
    Bad(
        "scoop",
        "scoop.update(t_before, encoders)",
        lambda: scoop_running().update(0, N.ScoopPlan().approach()),
        ValueError,
        "must increase",
    ),
    # --- real-time loop ---
    Bad("rtloop", "RtLoop('realtime', {}, {})", lambda: N.RtLoop("realtime", {}, {}), ValueError, "mode"),
    Bad(
        "rtloop",
        "RtLoop('sim', {'max_tasks': -1}, {})",
        lambda: N.RtLoop("sim", {"max_tasks": -1}, {}),
        ValueError,
        "max_tasks",
    ),
    Bad(
        "rtloop",
        "loop.add_task({'name': 'a'}, f)",
        lambda: loop().add_task({"name": "a"}, lambda t, p: None),
        ValueError,
        "rate_hz and period_ns",
    ),
    Bad(
        "rtloop",
        "loop.add_task({'name': 'a', 'period_ns': 1000}, f) twice",
        lambda: loop_with_task().add_task({"name": "a", "period_ns": 1000}, lambda t, p: None),
        ValueError,
        "task names must be unique",
    ),
    Bad(
        "rtloop",
        "loop.add_task({'name': 'a', 'period_ns': 1000, 'policy': 'retry'}, f)",
        lambda: loop().add_task({"name": "a", "period_ns": 1000, "policy": "retry"}, lambda t, p: None),
        ValueError,
        "policy",
    ),
    Bad("rtloop", "loop.run(-1)", lambda: loop_with_task().run(-1), ValueError, "duration_ns"),
    Bad("rtloop", "DelayLine(0, 0, 4)", lambda: N.DelayLine(0, 0, 4), ValueError, "width"),
    Bad("rtloop", "DelayLine(0, 2**40, 2**40)", lambda: N.DelayLine(0, 2**40, 2**40), ValueError, "width * capacity"),
    Bad("rtloop", "DelayLine(2**64, 2, 4)", lambda: N.DelayLine(2**64, 2, 4), ValueError, "latency_ns"),
    Bad(
        "rtloop",
        "DelayLine(1000, 2, 4, limit_ns=500)",
        lambda: N.DelayLine(1000, 2, 4, limit_ns=500),
        ValueError,
        "limit_ns",
    ),
    Bad(
        "rtloop",
        "DelayLine(0, 3, 4).push(0, [1.0, nan, 0.0])",
        lambda: N.DelayLine(0, 3, 4).push(0, [1.0, math.nan, 0.0]),
        ValueError,
        "values",
    ),
    Bad(
        "rtloop",
        "rtloop_reference_loop(1000, 2, None)",
        lambda: N.rtloop_reference_loop(1000, 2, None),
        ValueError,
        "config field",
    ),  # type: ignore[arg-type]
    Bad(
        "rtloop",
        "rtloop_reference_loop(1000, 2**62, {})",
        lambda: N.rtloop_reference_loop(1000, 2**62, {}),
        ValueError,
        "count",
    ),
    Bad(
        "fourfinger",
        'FourFingerController({"t0": 8.0, "tf": 6.0}, chains)',
        lambda: four_finger(t0=8.0, tf=6.0),
        ValueError,
        "regrasp.tf must be > regrasp.t0",
    ),
    Bad(
        "fourfinger",
        'FourFingerController({"grasp_force": -1.0}, chains)',
        lambda: four_finger(grasp_force=-1.0),
        ValueError,
        "regrasp.grasp_force",
    ),
    Bad(
        "fourfinger",
        "FourFingerConfig(object=ObjectSection(friction=0.3)) (no grasping force holds its grasps)",
        lambda: four_finger_config(friction=0.3),
        ValueError,
        "no grasping force holds the grasp {1,2,3}: finger 2",
    ),
    Bad(
        "fourfinger",
        "a trial regrasping {1,2,4} -> {1,3,4} on a pipe of friction 0.3 at h_g = 1.5 N, past the config's check "
        "(outside the friction cone at the start)",
        lambda: four_finger_started(friction=0.3),
        ValueError,
        "friction cone",
    ),
    Bad(
        "fourfinger",
        "finger_ik(HandParameters(), 2, [0.3, 0.0, 0.03])",
        lambda: unreachable_contact(),
        ValueError,
        "unreachable",
    ),
    Bad(
        "fourfinger",
        "ThreeContactGrasp([[0, 0, 0], [0.01, 0, 0], [0.02, 0, 0]])",
        lambda: N.ThreeContactGrasp([[0, 0, 0], [0.01, 0, 0], [0.02, 0, 0]]),
        ValueError,
        "degenerate grasp",
    ),
]


def _tree() -> dict[str, Any]:
    from _fuzz_targets import arm_tree

    return arm_tree()[0]


def refusal(bad: Bad) -> tuple[str, str]:
    """The exception's name and its message (with pyo3's note of the argument)."""
    with pytest.raises(bad.exception) as info:
        bad.run()
    message = message_of(info.value)
    assert bad.names in message, f"{bad.call}: {message!r} does not name {bad.names!r}"
    return type(info.value).__name__, message


def render() -> str:
    lines = [
        "# Bad inputs and the messages they get",
        "",
        "Generated by `tests/campaign/test_bad_inputs_catalogue.py` (each row is called there and must",
        "be refused as shown); rewrite with `REGRASP_WRITE_CATALOGUE=1 pytest",
        "tests/campaign/test_bad_inputs_catalogue.py`. Bad input raises `ValueError` or `TypeError`,",
        "a reason of regrasp's own a `regrasp.RegraspError` subclass; pyo3 adds a note",
        "`while processing '<argument>'` when the argument could not be converted.",
        "`arm` is the ViperX 300 s chain, `finger` `PlanarFinger.paper('left')`, `digit` a",
        "five-bar digit of the scoop gripper.",
        "",
    ]
    group = None
    for bad in CATALOGUE:
        if bad.group != group:
            group = bad.group
            lines += [f"## {group}", "", "| call | exception | message |", "| --- | --- | --- |"]
        name, message = refusal(bad)
        cell = message.replace("|", "\\|").replace("\n", " ")
        lines.append(f"| `{bad.call}` | {name} | {cell} |")
        if bad is CATALOGUE[-1] or CATALOGUE[CATALOGUE.index(bad) + 1].group != group:
            lines.append("")
    return "\n".join(lines)


@pytest.mark.parametrize("bad", CATALOGUE, ids=[b.call[:60] for b in CATALOGUE])
def test_each_bad_input_is_refused_naming_what_is_wrong(bad: Bad) -> None:
    refusal(bad)


def test_the_catalogue_has_at_least_40_distinct_bad_inputs() -> None:
    assert len({b.call for b in CATALOGUE}) == len(CATALOGUE) >= 40


def test_docs_bad_inputs_md_is_the_generated_catalogue() -> None:
    text = render()
    if os.environ.get("REGRASP_WRITE_CATALOGUE"):
        DOC.parent.mkdir(exist_ok=True)
        DOC.write_text(text)
    assert DOC.read_text() == text, "docs/bad-inputs.md is stale: rewrite it with REGRASP_WRITE_CATALOGUE=1"
