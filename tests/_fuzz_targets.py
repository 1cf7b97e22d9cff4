"""Fuzz strategies for every public entry point of ``regrasp._native`` and the oracle
that judges each call (shared by tests/native/test_fuzz_native.py and benches/fuzz.py).

An entry point is a module function, a class's constructor (``Class.__new__``), or a
public method, property, classmethod or staticmethod (``Class.name``).
:func:`entry_points` lists them from the module itself, so that a new one without a
strategy in :data:`TARGETS` fails the suite instead of being skipped.

The oracle (:func:`judge`): a call returns finite values (of the documented shape where
one is documented) or raises ``ValueError``, ``TypeError`` or a ``RegraspError``
subclass whose message (with its notes) names the argument or the quantity at fault.
Anything else -- ``pyo3_runtime.PanicException`` (a ``BaseException``), another
exception type, a NaN or infinity in the output -- is a :class:`FuzzFailure`.
Stateful objects (controllers, loops, delay lines) are driven by a random sequence of
calls, each judged, so that calls come in every order (update before reset, after a
fault, ...).
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from hypothesis import strategies as st

import regrasp
from regrasp import _native as N

DOCUMENTED = (ValueError, TypeError, regrasp.RegraspError)

# Infinite values an output may hold by documentation: the scoop's effort threshold is
# +inf when the effort trigger is off.
DOCUMENTED_INFINITIES = frozenset({"effort_threshold"})


class FuzzFailure(AssertionError):
    """A call broke the oracle: what was called, with what, and what came back."""


# ---- the module's entry points ---------------------------------------------------------


def entry_points() -> list[str]:
    """Every public function, constructor, method and property of ``regrasp._native``."""
    names: list[str] = []
    for name in N.__all__:
        obj = getattr(N, name)
        if inspect.isclass(obj):
            if issubclass(obj, BaseException):
                continue
            if "__new__" in vars(obj):
                names.append(f"{name}.__new__")
            names.extend(f"{name}.{m}" for m in sorted(dir(obj)) if not m.startswith("_"))
            names.extend(f"{name}.{m}" for m in ("__len__",) if m in vars(obj))
        elif callable(obj):
            names.append(name)
    return names


# ---- values: plausible, extreme and wrong ----------------------------------------------

EXTREME_FLOATS = [
    0.0,
    -0.0,
    math.nan,
    math.inf,
    -math.inf,
    1e300,
    -1e300,
    5e-324,
    -5e-324,
    2.2250738585072014e-308,
    1e-310,
    1.7976931348623157e308,
]
WRONG_SCALARS: list[object] = [None, "1.0", "", [1.0], (1.0,), {}, 1 + 2j, b"x", object(), np.array([1.0, 2.0])]
WRONG_INTS: list[object] = [1.5, math.nan, math.inf, None, "3", [1], 2**64, 2**63, -(2**63) - 1, 10**30, -1]


def floats(lo: float = -5.0, hi: float = 5.0) -> st.SearchStrategy[Any]:
    """Mostly plausible floats, then extremes, any float, and wrong types."""
    plausible = st.floats(lo, hi)
    return st.one_of(
        plausible,
        plausible,
        plausible,
        st.sampled_from(EXTREME_FLOATS),
        st.floats(allow_nan=True, allow_infinity=True),
        st.integers(-5, 5),
        st.sampled_from(WRONG_SCALARS),
    )


def ints(lo: int = 0, hi: int = 10**9) -> st.SearchStrategy[Any]:
    """Mostly plausible integers (ns, counts), then out-of-range ones and wrong types."""
    plausible = st.integers(lo, hi)
    return st.one_of(plausible, plausible, plausible, st.sampled_from(WRONG_INTS), st.integers(), st.just(np.int64(3)))


def _arrays(n: int, element: st.SearchStrategy[float]) -> st.SearchStrategy[Any]:
    def make(values: list[float], kind: int) -> object:
        a = np.array(values, dtype=float)
        if kind == 0:
            return a
        if kind == 1:  # non-contiguous view of the same values
            b = np.empty(2 * len(values))
            b[::2] = a
            return b[::2]
        if kind == 2:
            with np.errstate(over="ignore"):  # 1e300 becomes inf in float32, as meant
                return a.astype(np.float32)
        if kind == 3:
            return np.asfortranarray(a)
        if kind == 4:
            return a.tolist()
        return tuple(values)

    return st.builds(make, st.lists(element, min_size=n, max_size=n), st.integers(0, 5))


WRONG_VECTORS: list[object] = [
    None,
    "abc",
    1.0,
    np.zeros(0),
    [],
    np.zeros((2, 3)),
    np.zeros((1, 1, 1)),
    np.array(["a", "b", "c"]),
    np.array([1 + 1j, 2, 3]),
    np.array([object(), object()], dtype=object),
    np.array([True, False, True]),
    {"x": 1.0},
    [None, None, None],
    ["1", "2", "3"],
    [[1.0], [2.0]],
]


def vectors(n: int, lo: float = -2.0, hi: float = 2.0) -> st.SearchStrategy[Any]:
    """Length-`n` float vectors as lists, tuples, arrays of several dtypes and layouts
    (finite, then with NaN, infinities, subnormals, 1e300), wrong lengths and types."""
    plausible = _arrays(n, st.floats(lo, hi))
    wild = _arrays(n, st.one_of(st.floats(lo, hi), st.sampled_from(EXTREME_FLOATS)))
    wrong_length = st.integers(0, 9).filter(lambda k: k != n).flatmap(lambda k: _arrays(k, st.floats(lo, hi)))
    ints_vector = st.lists(st.integers(-3, 3), min_size=n, max_size=n).map(lambda v: np.array(v, dtype=np.int64))
    return st.one_of(plausible, plausible, plausible, wild, wrong_length, ints_vector, st.sampled_from(WRONG_VECTORS))


def choices(options: list[str]) -> st.SearchStrategy[Any]:
    return st.one_of(st.sampled_from(options), st.sampled_from(["", "LEFT", "up", 0, None]), st.text(max_size=4))


def mappings(defaults: Mapping[str, Any]) -> st.SearchStrategy[Any]:
    """A config mapping: the defaults with a few fields changed to any value (nested
    fields included), removed, or joined by an unknown field; or not a mapping."""

    @st.composite
    def mutated(draw: st.DrawFn) -> object:
        config = _deep_copy(defaults)
        for _ in range(draw(st.integers(0, 3))):
            paths = _paths(config)
            if not paths:
                break
            path = draw(st.sampled_from(paths))
            parent = config
            for key in path[:-1]:
                parent = parent[key]
            action = draw(st.integers(0, 5))
            if action == 0:
                del parent[path[-1]]
            elif action == 1:
                parent["no_such_field"] = 1.0
            else:
                parent[path[-1]] = draw(_replacement(parent[path[-1]]))
        return config

    # Names of three letters or more: "d" or "kp" would match almost any message.
    KNOWN_FIELDS.update(k for path in _paths(_deep_copy(defaults)) for k in path if len(k) >= 3)
    wrong: list[object] = [None, [], "config", 3.0, [("kp", 1.0)]]
    return st.one_of(mutated(), mutated(), mutated(), st.sampled_from(wrong))


# Every field name of the config mappings fuzzed: a refusal may name a field the drawn
# mapping left out ("object_size must be finite and > 0, got NaN").
KNOWN_FIELDS: set[str] = set()


def _deep_copy(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {k: _deep_copy(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_deep_copy(v) for v in value]
    return value


def _paths(config: dict[str, Any], prefix: tuple[str, ...] = ()) -> list[tuple[str, ...]]:
    out: list[tuple[str, ...]] = []
    for k, v in config.items():
        out.append((*prefix, k))
        if isinstance(v, dict):
            out.extend(_paths(v, (*prefix, k)))
    return out


def _replacement(old: Any) -> st.SearchStrategy[Any]:
    if isinstance(old, bool):
        return st.one_of(st.booleans(), st.sampled_from([0, "yes", None]))
    if isinstance(old, int):
        return ints(0, 10**8)
    if isinstance(old, float):
        scaled = st.floats(-10 * abs(old) - 1, 10 * abs(old) + 1) if math.isfinite(old) else st.floats(0, 10)
        return st.one_of(scaled, floats())
    if isinstance(old, str):
        return st.one_of(st.text(max_size=6), st.just(3))
    if isinstance(old, list):
        return st.one_of(vectors(len(old), -10.0, 10.0).map(lambda v: v.tolist() if isinstance(v, np.ndarray) else v))
    return st.sampled_from(WRONG_SCALARS)


# ---- the fixtures every strategy builds on -----------------------------------------------


@lru_cache(maxsize=1)
def arm_tree() -> tuple[dict[str, Any], str, str]:
    """The MJCF tree mapping of the ViperX 300 s arm, as ``chain_from_mjcf`` builds it."""
    from regrasp import models
    from regrasp.plants import vx300s

    captured: dict[str, Any] = {}

    class _Capture:
        @staticmethod
        def from_mjcf(tree: dict[str, Any], base: str, tip: str) -> Any:
            captured.update(tree=tree, base=base, tip=tip)
            return N.SerialChain.from_mjcf(tree, base, tip)

    real = models.SerialChain
    models.SerialChain = _Capture  # type: ignore[misc,assignment]
    try:
        vx300s.Vx300s().chain()
    finally:
        models.SerialChain = real  # type: ignore[misc]
    return captured["tree"], captured["base"], captured["tip"]


@lru_cache(maxsize=1)
def arm() -> N.SerialChain:
    tree, base, tip = arm_tree()
    return N.SerialChain.from_mjcf(tree, base, tip)


def finger() -> N.PlanarFinger:
    return N.PlanarFinger.paper("left")


def digit() -> N.FiveBarDigit:
    return N.FiveBarDigit([0.015, 0.0], 0.075, 0.015)


def computed_torque() -> N.ComputedTorque:
    dof = arm().dof
    return N.ComputedTorque(arm(), [400.0] * dof, [40.0] * dof, [35.0] * dof)


def inhand() -> N.InHandController:
    return N.InHandController(N.InHandController.defaults(0.03))


def throwcatch() -> N.ThrowCatchController:
    return N.ThrowCatchController(arm())


def scoop() -> N.ScoopController:
    return N.ScoopController(N.ScoopPlan())


@lru_cache(maxsize=1)
def four_finger_chains() -> tuple[N.SerialChain, ...]:
    from regrasp.models import chain_from_mjcf
    from regrasp.plants.four_finger_hand import FINGER_NAMES, build_model

    model = build_model()
    return tuple(chain_from_mjcf(model, "world", f"{name}_ft") for name in FINGER_NAMES)


def four_finger() -> N.FourFingerController:
    return N.FourFingerController(N.FourFingerController.defaults(), list(four_finger_chains()))


def three_contact_grasp() -> N.ThreeContactGrasp:
    return N.ThreeContactGrasp([[0.035, 0.0, 0.0], [-0.03, 0.02, 0.0], [-0.03, -0.02, 0.01]])


def spin_controller() -> N.SpinController:
    return N.SpinController(N.SpinController.defaults())


def _mujoco_pair() -> tuple[Any, Any]:
    import mujoco

    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>"
    )
    return model, mujoco.MjData(model)


def mj_stepper() -> N.MjStepper:
    from regrasp.plants.physics import native_stepper

    model, data = _mujoco_pair()
    return native_stepper(model, data, 1_000_000)


def tick_kernel() -> N.TickKernel:
    views = [np.zeros(4), np.zeros(3)]
    return N.TickKernel(views, [(0, 0)], sensor_bank1(), None, [(1, 0)], 0, [(0, 1)], 0, 8, spin_controller())


def sensor_bank1() -> N.SensorBank:
    return N.SensorBank([0.01], range=4.0, noise_at="signal", latency_ns=0, capacity=4)


def delay_line() -> N.DelayLine:
    return N.DelayLine(1000, 3, 4, limit_ns=5000)


def sensor_bank() -> N.SensorBank:
    return N.SensorBank([0.01, 0.02, 0.5], range=4.0, noise_at="signal", latency_ns=1000, capacity=4)


def rapier_plant() -> N.RapierInHandPlant:
    plant = N.RapierInHandPlant(0.045, 0.05)
    plant.place([0.086, 0.0], 0.0, 0.086)
    return plant


def _callback(result: object) -> Callable[[int, int], object]:
    def callback(t_ns: int, period_ns: int) -> object:
        if isinstance(result, type) and issubclass(result, BaseException):
            raise result("raised by the fuzzed callback")
        return result

    return callback


def rt_loop() -> N.RtLoop:
    loop = N.RtLoop("sim", {}, {})
    loop.add_task({"name": "a", "period_ns": 1000}, _callback(1.0))
    return loop


# ---- what a call is, and the oracle --------------------------------------------------------


@dataclass
class Call:
    """One call: `target` is the object (None for a module function or a constructor),
    `name` the attribute, `args`/`kwargs` its arguments, `names` the words a refusal's
    message may use to name what was wrong, `shape` the documented output shape."""

    entry: str
    fn: Callable[..., Any]
    args: tuple[Any, ...] = ()
    kwargs: dict[str, Any] = field(default_factory=dict)
    names: tuple[str, ...] = ()
    shape: Callable[[Any], bool] | None = None
    is_property: bool = False

    def __repr__(self) -> str:
        args = ", ".join([*map(_short, self.args), *(f"{k}={_short(v)}" for k, v in self.kwargs.items())])
        return f"{self.entry}({args})"


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) < 300 else text[:300] + "..."


def message_of(error: BaseException) -> str:
    """An exception's message with its notes (pyo3 notes the argument it was converting)."""
    return " ".join([str(error), *getattr(error, "__notes__", [])])


def judge(call: Call) -> Any:
    """Runs `call` and applies the oracle; returns the result, or None after a
    documented refusal; raises FuzzFailure on anything else."""
    try:
        out = call.fn() if call.is_property else call.fn(*call.args, **call.kwargs)
    except N.StopLoop:
        return None
    except DOCUMENTED as e:
        text = message_of(e)
        if not text.strip():
            raise FuzzFailure(f"{call!r} raised {type(e).__name__} with an empty message") from e
        # A RegraspError is a reason of regrasp's own; an overflow names the derived
        # quantity that overflowed ("rnea[2] overflows to"); the rest name an argument.
        named = any(n in text for n in (*call.names, *KNOWN_FIELDS))
        unnamed = not named and " overflows to " not in text
        if not isinstance(e, regrasp.RegraspError) and call.names and unnamed:
            raise FuzzFailure(f"{call!r} raised {type(e).__name__}({text!r}), which names none of {call.names}") from e
        return None
    except BaseException as e:  # PanicException derives from BaseException
        if isinstance(e, KeyboardInterrupt):
            raise
        raise FuzzFailure(f"{call!r} raised {type(e).__module__}.{type(e).__name__}: {message_of(e)}") from e
    bad = list(non_finite(out))
    if bad:
        raise FuzzFailure(f"{call!r} returned non-finite values at {bad}: {_short(out)}")
    if call.shape is not None and not call.shape(out):
        raise FuzzFailure(f"{call!r} returned an output of the wrong shape: {_short(out)}")
    return out


def non_finite(value: Any, path: str = "") -> Iterator[str]:
    """The paths of every NaN or infinity in a result (floats, arrays, containers)."""
    if isinstance(value, bool) or value is None or isinstance(value, (int, str)):
        return
    if isinstance(value, float):
        if not math.isfinite(value):
            yield path or "."
    elif isinstance(value, np.ndarray):
        if value.dtype.kind in "fc" and not np.all(np.isfinite(value)):
            yield path or "."
    elif isinstance(value, Mapping):
        for k, v in value.items():
            if k in DOCUMENTED_INFINITIES and isinstance(v, float) and v == math.inf:
                continue
            yield from non_finite(v, f"{path}.{k}")
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            yield from non_finite(v, f"{path}[{i}]")


def arrays_of(*shapes: tuple[int, ...]) -> Callable[[Any], bool]:
    """A result that is one float array of `shapes[0]`, or a tuple of arrays of `shapes`."""

    def check(out: Any) -> bool:
        parts = (out,) if len(shapes) == 1 else out
        return len(parts) == len(shapes) and all(
            isinstance(p, np.ndarray) and p.shape == s for p, s in zip(parts, shapes, strict=True)
        )

    return check


# ---- the strategies, entry by entry ----------------------------------------------------------

# An entry's strategy draws a Call given the object it is called on (or None).
Maker = Callable[[st.DrawFn, Any], Call]
TARGETS: dict[str, Maker] = {}
# Classes whose methods are called on one object in a random sequence.
FACTORIES: dict[str, Callable[[], Any]] = {
    "PlanarFinger": finger,
    "FiveBarDigit": digit,
    "SerialChain": arm,
    "ComputedTorque": computed_torque,
    "InHandController": inhand,
    "ThrowCatchController": throwcatch,
    "ScoopPlan": N.ScoopPlan,
    "ScoopController": scoop,
    "DelayLine": delay_line,
    "SensorBank": sensor_bank,
    "MjStepper": mj_stepper,
    "TickKernel": tick_kernel,
    "FourFingerController": four_finger,
    "ThreeContactGrasp": three_contact_grasp,
    "RtLoop": rt_loop,
    "RapierInHandPlant": rapier_plant,
    "SpinHand": N.SpinHand,
    "SpinController": spin_controller,
    "GaitingController": N.GaitingController,
}


def method(entry: str, *arg_specs: tuple[str, st.SearchStrategy[Any]], shape: Any = None, **kw_specs: Any) -> None:
    """Registers `entry` (``Class.method``) called with the drawn positional arguments
    (named as in the stub) and keyword arguments (each drawn or left out)."""
    cls_name, attr = entry.split(".")

    def make(draw: st.DrawFn, obj: Any) -> Call:
        args = tuple(draw(s) for _, s in arg_specs)
        kwargs = {k: draw(s) for k, s in kw_specs.items() if draw(st.booleans())}
        fn = getattr(obj if obj is not None else getattr(N, cls_name), attr)
        names = tuple(n for n, _ in arg_specs) + tuple(kw_specs) + field_names(args, kwargs)
        return Call(entry, fn, args, kwargs, names + EXTRA_NAMES.get(entry, ()), shape)

    TARGETS[entry] = make


def prop(entry: str, shape: Any = None) -> None:
    """Registers a property (or an argument-free method) of a class."""
    cls_name, attr = entry.split(".")

    def make(draw: st.DrawFn, obj: Any) -> Call:
        raw = inspect.getattr_static(getattr(N, cls_name), attr)
        if inspect.isdatadescriptor(raw) and not callable(raw):
            return Call(entry, lambda: getattr(obj, attr), is_property=True, shape=shape)
        return Call(entry, getattr(obj if obj is not None else getattr(N, cls_name), attr), shape=shape)

    TARGETS[entry] = make


def function(entry: str, *arg_specs: tuple[str, st.SearchStrategy[Any]], **kw_specs: Any) -> None:
    def make(draw: st.DrawFn, obj: Any) -> Call:
        args = tuple(draw(s) for _, s in arg_specs)
        kwargs = {k: draw(s) for k, s in kw_specs.items() if draw(st.booleans())}
        names = tuple(n for n, _ in arg_specs) + tuple(kw_specs) + field_names(args, kwargs)
        return Call(entry, getattr(N, entry), args, kwargs, names + EXTRA_NAMES.get(entry, ()))

    TARGETS[entry] = make


def field_names(args: tuple[Any, ...], kwargs: dict[str, Any]) -> tuple[str, ...]:
    """The field names of the config mappings among the arguments: a refusal of a
    config names the field (``release_theta_f must be ...``)."""
    out: list[str] = []

    def walk(value: Any) -> None:
        if isinstance(value, Mapping):
            for k, v in value.items():
                if isinstance(k, str) and k != "no_such_field":
                    out.append(k)
                walk(v)

    for value in (*args, *kwargs.values()):
        walk(value)
    return tuple(out)


# Quantities a refusal may name besides the arguments: the fields of a config mapping
# (its message says "config field ..."), the parts of a vector, derived quantities.
EXTRA_NAMES: dict[str, tuple[str, ...]] = {
    "PlanarFinger.rolling_ik": ("object twist", "theta1_dot", "theta2_dot", "sigma"),
    "PlanarFinger.rotate_in_place": ("object twist", "theta1_dot", "theta2_dot", "sigma"),
    "PlanarFinger.__new__": ("singular_tolerance", "l1", "l2"),
    # Checks of derived quantities, each naming it.
    "InHandController.reset": ("target", "measurement"),
    "InHandController.update": ("target", "camera", "measurement", "time"),
    "ThrowCatchController.reset": ("time",),
    "ScoopController.update": ("encoder", "time", "joint velocity"),
    "RtLoop.add_task": ("rate_hz", "period_ns"),
    # A push the line cannot hold names the capacity it was built with.
    "DelayLine.push": ("capacity",),
    # The bank's delay line refuses a sample time that goes back, or an overflow.
    "SensorBank.read": ("t_sample_ns", "capacity"),
    "rtloop_reference_loop": ("config field",),
    "throw_error": ("jaw axis", "quaternion", "position"),
    "FiveBarDigit.tip_ik": ("motor", "tip target", "linkage"),
    "ScoopPlan.__new__": ("tip length", "config field"),
    "FiveBarDigit.__new__": ("tip length", "spread", "joint limits", "joint stops"),
    "SerialChain.from_mjcf": ("body", "site", "joint", "model description", "config field"),
    "ThrowCatchController.update": ("unclipped torque", "camera", "time"),
    "ComputedTorque.update": ("unclipped torque",),
    "ComputedTorque.command": ("unclipped torque",),
    # What the fuzzed callbacks raise comes back as it was raised.
    "RtLoop.run": ("fuzzed callback", "not callable", "callback"),
    # The rapier scene names its parameters by their place in the scene ("cube.size").
    "RapierInHandPlant.__new__": ("cube.size", "cube.mass", "hand.", "contact.", "substep"),
    "RapierInHandPlant.place": ("cube", "grasp", "tip", "finger", "theta"),
    "RapierInHandPlant.set_torque": ("torque.",),
    # The grasp mechanics name the quantity they refuse.
    "ThreeContactGrasp.__new__": ("contact position", "degenerate grasp"),
    "ThreeContactGrasp.manipulating_forces": ("manipulating weight", "resultant T", "J_oᵀ B_m", "manipulating forces"),
    "ThreeContactGrasp.decompose": ("manipulating weight", "contact forces", "[B_g B_m]", "parameters"),
    "grasp_friction_angle": ("contact force", "contact normal"),
    "grasp_decompose_along": ("fingertip force", "inter-contact direction", "[e_14 e_13 e_12]", "eq. 22 components"),
    "FourFingerController.__new__": (
        "finger",
        "regrasp.",
        "object",
        "chain",
        "lift_",
        "switch_time",
        "approach_",
        "contact_force_threshold",
    ),
    "FourFingerController.reset": (
        "friction cone",
        "degenerate grasp",
        "measurement",
        "finger",
        "[B_g B_m]",
        "[e_14 e_13 e_12]",
        "eq. 22",
        "q[",
    ),
    "FourFingerController.update": (
        "friction cone",
        "degenerate grasp",
        "measurement",
        "finger",
        "[B_g B_m]",
        "J_oᵀ B_m",
        "time",
        "torque",
        "[e_14 e_13 e_12]",
        "eq. 22",
        "q[",
        "qd[",
        "manipulating forces",
        "parameters",
        "contact",
    ),
    # The spin's configs name the derived poses' reach and the profile's columns.
    "SpinHand.__new__": ("hand.", "l1", "l2", "tip_radius", "config field"),
    "SpinHand.pose": ("target", "reach"),
    "SpinController.__new__": ("profile", "target", "gains.", "config field", "reach"),
    "GaitingController.__new__": ("target", "gains.", "config field", "reach"),
    "SpinController.update": ("joints", "camera", "time", "torque"),
    "GaitingController.update": ("joints", "camera", "time", "torque", "target", "reach"),
}

F = floats
angle = ("theta1", F(-4, 4))
angle2 = ("theta2", F(-4, 4))
obj_angle = ("theta_obj", F(-4, 4))
side = ("side", choices(["left", "right"]))

# PlanarFinger
method(
    "PlanarFinger.__new__",
    ("l1", F(0, 0.2)),
    ("l2", F(0, 0.2)),
    ("tip_radius", F(0, 0.05)),
    ("base_offset", F(0, 0.1)),
    side,
    singular_tolerance=F(0, 0.01),
)
method("PlanarFinger.paper", side)
for _p in ("l1", "l2", "tip_radius", "base_offset", "side", "singular_tolerance"):
    prop(f"PlanarFinger.{_p}")
prop("PlanarFinger.base", shape=arrays_of((2,)))
method("PlanarFinger.joint2", angle, angle2, shape=arrays_of((2,)))
method("PlanarFinger.tip_center", angle, angle2, shape=arrays_of((2,)))
method("PlanarFinger.tip_jacobian", angle, angle2, shape=arrays_of((2, 2)))
method(
    "PlanarFinger.tip_center_ik",
    ("target", vectors(2, -0.2, 0.2)),
    elbow=choices(["positive", "negative"]),
    shape=arrays_of((2,)),
)
method("PlanarFinger.theta_f", angle, angle2, obj_angle)
method("PlanarFinger.contact_point", angle, angle2, obj_angle, shape=arrays_of((2,)))
method("PlanarFinger.rolling_jacobian", angle, angle2, obj_angle, shape=arrays_of((3, 3)))
method("PlanarFinger.rolling_det", angle, angle2, obj_angle)
method(
    "PlanarFinger.rolling_ik",
    angle,
    angle2,
    obj_angle,
    ("center", vectors(2, -0.2, 0.2)),
    ("velocity", vectors(3, -30, 30)),
    shape=arrays_of((3,)),
)
method(
    "PlanarFinger.rotate_in_place",
    angle,
    angle2,
    obj_angle,
    ("center", vectors(2, -0.2, 0.2)),
    ("omega", F(-50, 50)),
    shape=arrays_of((3,)),
)
method("PlanarFinger.singular_theta2", ("theta_f", F(-4, 4)))

# FiveBarDigit
method(
    "FiveBarDigit.__new__",
    ("base", vectors(2, -0.1, 0.1)),
    ("link", F(0, 0.2)),
    ("tip_length", F(0, 0.05)),
    spread_min=F(0, 3),
    spread_max=F(0, 3.2),
    joint_min=F(0, 3),
    joint_max=F(0, 3.2),
)
for _p in ("spread_limits", "joint_limits", "link", "tip_length"):
    prop(f"FiveBarDigit.{_p}")
prop("FiveBarDigit.base", shape=arrays_of((2,)))
_digit_angles = (("theta0", F(-1, 4)), ("theta1", F(-1, 4)))
for _m in ("tip", "knee0", "knee1", "distal_joint"):
    method(f"FiveBarDigit.{_m}", *_digit_angles, shape=arrays_of((2,)))
method("FiveBarDigit.tip_jacobian", *_digit_angles, shape=arrays_of((2, 2)))
method(
    "FiveBarDigit.tip_ik",
    ("target", vectors(2, -0.2, 0.2)),
    ("elbow", choices(["positive", "negative"])),
    shape=arrays_of((2,)),
)

# SerialChain and ComputedTorque (the arm has 6 joints)
DOF = 6
q = ("q", vectors(DOF, -3, 3))
qd = ("qd", vectors(DOF, -10, 10))
qdd = ("qdd", vectors(DOF, -50, 50))


def _tree_strategy() -> st.SearchStrategy[Any]:
    tree, _, _ = arm_tree()
    return st.one_of(mappings(tree), st.just(tree))


method(
    "SerialChain.from_mjcf",
    ("tree", st.deferred(_tree_strategy)),
    ("base_body", st.one_of(st.deferred(lambda: st.just(arm_tree()[1])), choices(["world", "nope"]))),
    ("tip_site", st.one_of(st.deferred(lambda: st.just(arm_tree()[2])), choices(["nope"]))),
)
for _p in ("dof", "joint_names", "base_body", "tip_site", "parameter_names"):
    prop(f"SerialChain.{_p}")
prop("SerialChain.gravity", shape=arrays_of((3,)))
prop("SerialChain.joint_ranges", shape=arrays_of((DOF, 2)))
prop("SerialChain.parameters")
method("SerialChain.with_parameters", ("parameters", vectors(DOF * 13, -1, 1)))
method("SerialChain.forward_kinematics", q, shape=arrays_of((3,), (3, 3)))
method("SerialChain.jacobian", q, shape=arrays_of((6, DOF)))
method("SerialChain.jacobian_dot_qdot", q, qd, shape=arrays_of((6,)))
method(
    "SerialChain.ik",
    ("target_pos", vectors(3, -0.6, 0.6)),
    target_rot=st.one_of(
        st.just(np.eye(3)), st.just(None), st.sampled_from(WRONG_VECTORS), st.just(np.full((3, 3), math.nan))
    ),
    q0=vectors(DOF, -1, 1),
    max_iterations=ints(0, 300),
    tolerance=F(0, 1e-3),
    damping=F(0, 1),
    max_step=F(0, 1),
    shape=arrays_of((DOF,)),
)
for _m in ("rnea", "inverse_dynamics", "regressor"):
    method(f"SerialChain.{_m}", q, qd, qdd)
method("SerialChain.mass_matrix", q, shape=arrays_of((DOF, DOF)))
method("SerialChain.bias_forces", q, qd, shape=arrays_of((DOF,)))
method("SerialChain.gravity_forces", q, shape=arrays_of((DOF,)))
method("SerialChain.joint_losses", qd, shape=arrays_of((DOF,)))

method(
    "ComputedTorque.__new__",
    ("model", st.one_of(st.deferred(lambda: st.just(arm())), st.sampled_from(WRONG_SCALARS))),
    ("kp", vectors(DOF, 0, 1000)),
    ("kd", vectors(DOF, 0, 100)),
    ("torque_limit", vectors(DOF, 0, 50)),
    compensate_losses=st.one_of(st.booleans(), st.sampled_from([None, 1, "yes"])),
)
for _p in ("model", "kp", "kd", "torque_limit", "compensate_losses"):
    prop(f"ComputedTorque.{_p}")
_ct_args = (
    q,
    qd,
    ("q_des", vectors(DOF, -3, 3)),
    ("qd_des", vectors(DOF, -10, 10)),
    ("qdd_des", vectors(DOF, -50, 50)),
)
method("ComputedTorque.update", *_ct_args, shape=arrays_of((DOF,)))
method("ComputedTorque.command", *_ct_args, shape=arrays_of((DOF,), (DOF,), (DOF,)))

# In-hand controller
_ns = ("t_ns", ints(0, 10**9))
method(
    "InHandController.__new__",
    ("config", st.deferred(lambda: mappings(N.InHandController.defaults(0.03)))),
)
method("InHandController.defaults", ("object_size", F(0, 0.1)))
method("InHandController.paper", ("object_size", F(0, 0.1)))
for _p in ("config", "diagnostics", "phase", "phase_index", "PHASES", "theta_obj"):
    prop(f"InHandController.{_p}")
prop("InHandController.reference", shape=arrays_of((4,)))
method("InHandController.reset", _ns, ("q", vectors(4, -2, 2)))
_camera_inhand = st.one_of(
    st.none(),
    st.tuples(ints(0, 10**9), F(-0.1, 0.1), F(-0.1, 0.2), F(-4, 4)),
    st.sampled_from(WRONG_SCALARS),
)
method("InHandController.update", _ns, ("joints", vectors(4, -2, 2)), camera=_camera_inhand, shape=arrays_of((4,)))

# Throw-catch controller
method(
    "ThrowCatchController.__new__",
    ("model", st.one_of(st.deferred(lambda: st.just(arm())), st.sampled_from(WRONG_SCALARS))),
    config=st.deferred(lambda: mappings(N.ThrowCatchController.defaults())),
)
prop("ThrowCatchController.defaults")
for _p in (
    "config",
    "diagnostics",
    "phase",
    "phase_index",
    "PHASES",
    "plan",
    "start_estimate",
    "apex_estimate",
    "throw_error",
):
    prop(f"ThrowCatchController.{_p}")
prop("ThrowCatchController.reference", shape=arrays_of((DOF,), (DOF,), (DOF,)))
method("ThrowCatchController.reset", _ns, q)
_unit_quat = st.one_of(vectors(4, -1, 1), st.just([1.0, 0.0, 0.0, 0.0]))
_camera_tc = st.one_of(
    st.none(),
    st.tuples(ints(0, 10**9), vectors(3, -1, 1), _unit_quat),
    st.sampled_from(WRONG_SCALARS),
)
method("ThrowCatchController.update", _ns, q, qd, camera=_camera_tc)
method(
    "ThrowCatchController.preview",
    ("q_start", vectors(DOF, -1, 1)),
    ("position", vectors(3, -1, 1)),
    ("quaternion", _unit_quat),
)

# Scoop
method("ScoopPlan.__new__", config=st.deferred(lambda: mappings(N.ScoopPlan.defaults())))
for _p in ("defaults", "config", "alpha_range", "d_range", "thumb", "finger"):
    prop(f"ScoopPlan.{_p}")
for _p in ("approach", "goal"):
    prop(f"ScoopPlan.{_p}", shape=arrays_of((4,)))
for _p in ("thumb_touchdown", "finger_touchdown"):
    prop(f"ScoopPlan.{_p}", shape=arrays_of((2,)))
method(
    "ScoopController.__new__",
    ("plan", st.one_of(st.builds(N.ScoopPlan), st.sampled_from(WRONG_SCALARS))),
)
for _p in ("reset", "phase", "collision", "plan"):
    prop(f"ScoopController.{_p}")
prop("ScoopController.gains", shape=arrays_of((4,), (4,)))
prop("ScoopController.velocity_estimate", shape=arrays_of((4,)))
method("ScoopController.update", _ns, ("encoders", vectors(4, -1, 3)))

# Four-finger regrasp: grasp mechanics and the controller (13 joints, 4 fingertip forces)
_points3 = st.one_of(
    st.lists(st.lists(F(-0.1, 0.1), min_size=3, max_size=3), min_size=3, max_size=3),
    st.sampled_from(WRONG_VECTORS),
)
method("ThreeContactGrasp.__new__", ("points", _points3))
prop("ThreeContactGrasp.grasp_map", shape=arrays_of((9, 6)))
prop("ThreeContactGrasp.grasping_basis", shape=arrays_of((9, 3)))
method(
    "ThreeContactGrasp.manipulating_forces",
    ("weights", vectors(3, 0, 3)),
    ("wrench", vectors(6, -10, 10)),
    shape=arrays_of((9,)),
)
method(
    "ThreeContactGrasp.decompose",
    ("weights", vectors(3, 0, 3)),
    ("forces", vectors(9, -10, 10)),
    shape=arrays_of((3,), (6,)),
)
function("grasp_friction_angle", ("force", vectors(3, -5, 5)), ("normal", vectors(3, -1, 1)))
function("grasp_decompose_along", ("force", vectors(3, -5, 5)), ("directions", _points3))
method(
    "FourFingerController.__new__",
    ("config", st.deferred(lambda: mappings(N.FourFingerController.defaults()))),
    ("chains", st.one_of(st.deferred(lambda: st.just(list(four_finger_chains()))), st.sampled_from(WRONG_SCALARS))),
)
for _p in ("defaults", "config", "last", "grasping_parameters", "phase", "PHASES", "MANIPULATING_WEIGHTS"):
    prop(f"FourFingerController.{_p}")
_tip_forces = st.one_of(
    st.lists(st.lists(F(-5, 5), min_size=3, max_size=3), min_size=4, max_size=4),
    st.sampled_from(WRONG_VECTORS),
)
method("FourFingerController.reset", _ns, ("joints", vectors(13, -1, 2)), ("tip_forces", _tip_forces))
method(
    "FourFingerController.update",
    _ns,
    ("joints", vectors(13, -1, 2)),
    ("tip_forces", _tip_forces),
    shape=arrays_of((13,)),
)

# rtloop
method(
    "DelayLine.__new__",
    ("latency_ns", ints(0, 10**6)),
    ("width", st.one_of(ints(0, 8), st.integers(0, 2**64 - 1))),
    ("capacity", st.one_of(ints(0, 64), st.integers(0, 2**64 - 1))),
    limit_ns=st.one_of(st.none(), ints(0, 10**6)),
    start_ns=ints(0, 10**6),
)
for _p in ("latency_ns", "width", "capacity", "limit_ns", "__len__"):
    prop(f"DelayLine.{_p}")
method("DelayLine.push", ("t_sample_ns", ints(0, 10**5)), ("values", vectors(3)))
method("DelayLine.latest", ("t_now_ns", ints(0, 10**5)))
method("DelayLine.check", ("t_now_ns", ints(0, 10**5)))
method(
    "SensorBank.__new__",
    ("resolution", st.one_of(st.lists(F(-1, 1), max_size=5), st.sampled_from(WRONG_VECTORS))),
    range=F(-1, 10),
    noise_at=choices(["counts", "signal"]),
    latency_ns=st.one_of(ints(0, 10**6), st.integers(0, 2**64 - 1)),
    capacity=st.one_of(ints(0, 64), st.integers(0, 2**64 - 1)),
)
for _p in ("width", "latency_ns"):
    prop(f"SensorBank.{_p}")
method("SensorBank.sample", ("truth", vectors(3)), noise=st.one_of(st.none(), vectors(3)), shape=arrays_of((3,)))
method(
    "SensorBank.read",
    ("t_ns", ints(0, 10**5)),
    ("truth", vectors(3)),
    noise=st.one_of(st.none(), vectors(3)),
    shape=arrays_of((3,)),
)


# the native tick: MuJoCo stepped from Rust (a real model; the addresses are MuJoCo's own,
# an arbitrary address is not a value but a pointer) and the kernel's index tables
def _stepper_call(draw: st.DrawFn, obj: Any) -> Call:
    from regrasp.plants.physics import _mj_step_address

    model, data = _mujoco_pair()
    address = draw(st.sampled_from([_mj_step_address(), 0]))
    timestep_ns = draw(st.one_of(ints(0, 10**7), st.integers(-(2**63), 2**64 - 1)))
    kwargs = {"steps_done": draw(st.one_of(st.none(), ints(0, 10**6), st.integers(-(2**63), 2**64 - 1)))}
    names = ("mj_step", "model", "data", "timestep_ns", "steps_done")
    return Call("MjStepper.__new__", N.MjStepper, (address, model, data, timestep_ns), kwargs, names)


TARGETS["MjStepper.__new__"] = _stepper_call
for _p in ("physics_ns", "steps_done", "t_ns"):
    prop(f"MjStepper.{_p}")

_PAIRS = st.lists(st.tuples(st.integers(-2, 4), st.integers(-2, 6)), max_size=4)


def _kernel_call(draw: st.DrawFn, obj: Any) -> Call:
    views = [np.zeros(draw(st.integers(0, 5))) for _ in range(draw(st.integers(0, 3)))]
    sensed = draw(_PAIRS)
    bank = sensor_bank1() if len(sensed) == 1 else sensor_bank()
    args = (
        views,
        sensed,
        bank,
        draw(st.one_of(st.none(), st.just(np.zeros((draw(st.integers(0, 3)), len(sensed)))))),
        draw(_PAIRS),
        draw(st.one_of(ints(0, 8), st.integers(-1, 2**64 - 1))),
        draw(_PAIRS),
        draw(st.one_of(ints(0, 6), st.integers(-1, 2**64 - 1))),
        draw(st.one_of(ints(0, 64), st.integers(-1, 2**40))),
        spin_controller(),
    )
    kwargs = {"hold_time": draw(F(-1, 10))} if draw(st.booleans()) else {}
    names = (
        "views",
        "sensed",
        "bank",
        "noise",
        "command",
        "delay_ticks",
        "recorded",
        "camera_width",
        "capacity",
        "controller",
        "hold_time",
        "hold_phase",
        "planned_hold_ns",
    )
    return Call("TickKernel.__new__", N.TickKernel, args, kwargs, names)


TARGETS["TickKernel.__new__"] = _kernel_call
for _p in ("ticks", "refusals", "rows"):
    prop(f"TickKernel.{_p}")


# rapier (one substep is 0.1 ms: a plausible advance is a few ms, the rest is wild)
method(
    "RapierInHandPlant.__new__",
    ("cube_size", F(0, 0.08)),
    ("cube_mass", F(0, 0.5)),
    table_friction=F(0, 2),
    tip_friction=F(0, 2),
    armature=F(0, 1e-3),
    torque_limit=F(0, 5),
    substep_ns=st.one_of(ints(50_000, 500_000), st.sampled_from([0, -1, 10**12])),
)
method(
    "RapierInHandPlant.place",
    ("cube_xy", vectors(2, -0.2, 0.2)),
    ("cube_theta", F(-1, 1)),
    ("grasp_x", F(0, 0.2)),
    t_ns=st.one_of(st.integers(0, 10**6), st.sampled_from([-1, 2**62])),
)
method("RapierInHandPlant.set_torque", ("torque", vectors(4, -3, 3)))
method(
    "RapierInHandPlant.advance",
    ("t_ns", st.one_of(st.integers(0, 3_000_000), st.sampled_from([-1, 2**62, 2**63 - 1, -(2**63)]))),
)
for _p in ("t_ns", "cube_pose", "finger_forces_pair", "tip_contact_points"):
    prop(f"RapierInHandPlant.{_p}")
for _p in ("joint_positions", "joint_velocities"):
    prop(f"RapierInHandPlant.{_p}", shape=arrays_of((4,)))
prop("RapierInHandPlant.cube_velocity", shape=arrays_of((6,)))

_policies = choices(["record", "hold", "skip", "fault"])


def _task_config() -> st.SearchStrategy[Any]:
    return mappings(
        {
            "name": "t",
            "period_ns": 1000,
            "offset_ns": 0,
            "order": 0,
            "budget_ns": 500,
            "policy": "record",
            "max_consecutive_overruns": 20,
            "virtual_compute_ns": 100,
        }
    )


_callbacks = st.sampled_from(
    [_callback(1.0), _callback(None), _callback(N.TaskFault), _callback(N.StopLoop), _callback(ValueError)]
)
method(
    "RtLoop.__new__",
    ("mode", choices(["sim"])),
    ("config", mappings({"max_tasks": 4, "trace_capacity": 64, "measure_host_compute": False})),
    ("wall", mappings({"spin_ns": 0, "strict": False})),
)
for _p in ("mode", "now_ns", "commands", "trace_hash", "fault", "realtime_status", "stats", "trace"):
    prop(f"RtLoop.{_p}")
method(
    "RtLoop.add_task",
    ("config", st.deferred(_task_config)),
    ("callback", st.one_of(_callbacks, st.sampled_from(WRONG_SCALARS))),
    virtual_compute=st.one_of(st.none(), st.just(lambda run, t: 50), st.just(lambda run, t: -1)),
)
method(
    "RtLoop.run",
    # Bounded so that the sim loop ends quickly: at most ~10^3 instants of a 1 us task.
    ("duration_ns", st.one_of(st.integers(0, 10**6), st.sampled_from(WRONG_INTS[:6]))),
    ("plant", st.one_of(st.none(), _callbacks)),
    on_fault=st.one_of(st.none(), st.just(lambda *a: None)),
)

# Module functions
function(
    "rtloop_reference_loop",
    # Bounded so that the wall-clock loop ends at once (count periods of <= 10 us).
    ("period_ns", st.one_of(st.integers(0, 10**4), st.sampled_from([-1, 2**64, 1.5, None]))),
    ("count", st.one_of(st.integers(0, 20), st.sampled_from([-1, 2**62, 2**64 - 1, 2**64, 1.5, None]))),
    ("request", mappings({"fifo_priority": None, "cpu": None, "lock_memory": False})),
)
_pose_in = st.tuples(vectors(3, -1, 1), _unit_quat)
function(
    "throw_error",
    ("start", _pose_in),
    ("apex", _pose_in),
    ("desired_start", _pose_in),
    ("desired_apex", _pose_in),
    jaw_axis=st.one_of(st.none(), vectors(3, -1, 1)),
    gravity=st.one_of(st.none(), vectors(3, -10, 10)),
)
_triple = st.one_of(st.tuples(F(-0.1, 0.1), F(-0.1, 0.1), F(-0.5, 0.5)), st.sampled_from(WRONG_VECTORS))
function(
    "refine_residual",
    ("residual", _triple),
    ("error", _triple),
    gain=F(0, 1),
    max_translation=F(0, 0.1),
    max_pitch=F(0, 1),
)
function("noop")


# Disk spin
def _series_of(n: int, width: int) -> st.SearchStrategy[Any]:
    """An (n, width) float array of any values (NaN and infinities included)."""
    values = st.one_of(st.floats(-5, 5), st.sampled_from(EXTREME_FLOATS))
    return st.lists(values, min_size=n * width, max_size=n * width).map(
        lambda v: np.asarray(v, dtype=float).reshape(n, width)
    )


_series = st.one_of(
    st.integers(1, 12).flatmap(lambda n: st.integers(1, 3).flatmap(lambda w: _series_of(n, w))),
    vectors(5, -5, 5),
    st.sampled_from(WRONG_VECTORS),
)
function("dtw_symmetric1", ("a", _series), ("b", _series))
method("SpinHand.__new__", geometry=st.deferred(lambda: st.one_of(st.none(), mappings(N.SpinHand.defaults()))))
prop("SpinHand.defaults")
prop("SpinHand.geometry")
prop("SpinHand.contact_radius")
_q4 = ("q", vectors(4, -3, 3))
method("SpinHand.tip_centers", _q4, shape=arrays_of((2, 2)))
method("SpinHand.jacobian", _q4, shape=arrays_of((4, 4)))
method("SpinHand.feedforward", _q4, ("tangential", vectors(2, -10, 10)), ("normal", F(-10, 10)), shape=arrays_of((4,)))
method("SpinHand.clockwise_tangent", ("index", ints(0, 3)), ("tip", vectors(2, -0.5, 0.5)), shape=arrays_of((2,)))
method("SpinHand.pose", ("radius", F(0, 0.4)), ("beta", F(-4, 4)), shape=arrays_of((4,)))
_spin_camera = st.one_of(st.none(), st.tuples(ints(0, 10**9), F(-4, 4)), st.sampled_from(WRONG_SCALARS))
for _cls in ("SpinController", "GaitingController"):
    prop(f"{_cls}.defaults")
    for _p in ("phase", "phase_index", "PHASES"):
        prop(f"{_cls}.{_p}")
    method(f"{_cls}.update", _ns, ("joints", vectors(4, -3, 3)), camera=_spin_camera, shape=arrays_of((4,), (4,)))
method("SpinController.__new__", ("config", st.deferred(lambda: mappings(N.SpinController.defaults()))))
method(
    "GaitingController.__new__",
    config=st.deferred(lambda: st.one_of(st.none(), mappings(N.GaitingController.defaults()))),
)
for _p in ("config", "catch_time", "rotation", "rate", "profile_duration"):
    prop(f"SpinController.{_p}")
prop("SpinController.poses", shape=arrays_of((4,), (4,)))
prop("GaitingController.steps")


# ---- drawing calls ----------------------------------------------------------------------------


def class_of(entry: str) -> str | None:
    return entry.split(".")[0] if "." in entry else None


def is_constructor_like(entry: str) -> bool:
    """Entries called on the class, not an instance."""
    cls_name = class_of(entry)
    if cls_name is None:
        return True
    attr = entry.split(".")[1]
    if attr == "__new__":
        return True
    raw = inspect.getattr_static(getattr(N, cls_name), attr)
    return isinstance(raw, (classmethod, staticmethod)) or type(raw).__name__ in ("classmethod_descriptor",)


@st.composite
def call_sequence(draw: st.DrawFn, entry: str, max_before: int = 6, min_before: int = 0) -> list[Call]:
    """A random sequence of calls on one object of `entry`'s class (any of its methods,
    in any order), ending with a call of `entry`; or one call of a function/constructor."""
    if entry.endswith(".__new__"):
        cls = getattr(N, class_of(entry) or "")
        call = TARGETS[entry](draw, None)
        return [Call(entry, cls, call.args, call.kwargs, call.names + ("config field",), None)]
    if is_constructor_like(entry):
        return [TARGETS[entry](draw, None)]
    cls_name = class_of(entry) or ""
    obj = FACTORIES[cls_name]()
    siblings = sorted(e for e in TARGETS if e.startswith(cls_name + ".") and not e.endswith(".__new__"))
    before = draw(st.lists(st.sampled_from(siblings), min_size=min_before, max_size=max_before))
    return [TARGETS[e](draw, obj) for e in [*before, entry]]


def run_sequence(calls: list[Call]) -> int:
    """Judges each call in order; returns how many were made."""
    for call in calls:
        judge(call)
    return len(calls)
