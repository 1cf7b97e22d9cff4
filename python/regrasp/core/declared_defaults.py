"""Every chosen default declared: the leaves of an experiment's config model, and which of
them no declaration covers.

A config's default is either a value somebody chose, which the experiment declares
(:class:`~regrasp.core.calibration.Calibrated`: physical, paper or fitted, with its seeds,
its exposure and the paper's value where the paper gives one), or a *run setting*: a field
that says what to run, not how the hand, the object or the judge behave (the campaign's
size and seed, a switch between variants the experiment runs side by side, a list of input
files). Each strategy lists its run settings in its ``calibration.RUN_SETTINGS``, each with
the reason it is one. :func:`undeclared` gives every leaf that is neither: a test keeps
it empty, so that a new default cannot go in without its declaration.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping

from pydantic import BaseModel

from regrasp.core.calibration import Calibrated

__all__ = ["SHARED_RUN_SETTINGS", "config_leaves", "declared_names", "default_of", "undeclared"]

#: The run settings every experiment's config shares (the plug-in contract's sections).
SHARED_RUN_SETTINGS: Mapping[str, str] = {
    "faults.": "no fault by default: a fault campaign names its own (docs/faults.md)",
    "control_timing.budget": "None: the control period, as the loop's rule (control_timing.compute's note)",
    "control_timing.policy": "the loop's overrun rule: a safe stop (control_timing.compute's note)",
    "control_timing.max_consecutive_overruns": "libfranka's 20 overruns in a row before the safe stop",
}


def config_leaves(model: BaseModel, prefix: str = "") -> Iterator[tuple[str, object]]:
    """Every field of ``model`` that is not itself a model, by its dotted path, with its value."""
    for name in type(model).model_fields:
        value = getattr(model, name)
        if isinstance(value, BaseModel):
            yield from config_leaves(value, f"{prefix}{name}.")
        else:
            yield f"{prefix}{name}", value


def default_of(model: BaseModel, path: str) -> object:
    """The value at dotted ``path`` of ``model`` (a tuple for a list, as declarations hold them)."""
    value: object = model
    for part in path.split("."):
        value = getattr(value, part)
    return tuple(value) if isinstance(value, list) else value


def declared_names(parameters: Iterable[Calibrated]) -> frozenset[str]:
    """The names ``parameters`` declare: a name ``"a, b, c"`` declares ``a``, ``b`` and ``c``."""
    return frozenset(part.strip() for p in parameters for part in p.name.split(","))


def _covered(path: str, names: Iterable[str]) -> bool:
    """``path`` is one of ``names``, or lies under one that ends in ``.`` (a whole section)."""
    return any(path == n or (n.endswith(".") and path.startswith(n)) for n in names)


def undeclared(model: BaseModel, parameters: Iterable[Calibrated], run_settings: Mapping[str, str]) -> list[str]:
    """The leaves of ``model`` (a config at its defaults) that neither ``parameters`` declare
    nor ``run_settings`` name (a name ending in ``.`` names a whole section)."""
    names = declared_names(parameters) | frozenset(run_settings) | frozenset(SHARED_RUN_SETTINGS)
    return [path for path, _ in config_leaves(model) if not _covered(path, names)]
