"""The one registry of experiments. The CLI (``regrasp run <name>``, ``regrasp list``)
and the benchmarks are built from it.

The project's own strategies are registered in :mod:`regrasp.experiments.builtin`
(imported on first use); anyone else registers theirs with :func:`register`.
"""

from __future__ import annotations

from collections.abc import Iterator

from regrasp.experiments.protocol import Experiment

_REGISTRY: dict[str, Experiment] = {}
_BUILTINS_LOADED = False


def register(experiment: Experiment, *, replace: bool = False) -> Experiment:
    """Adds ``experiment`` under its ``name``; a second one of the same name is an error
    unless ``replace``."""
    name = experiment.name
    if not name or not name.replace("-", "").replace("_", "").isalnum():
        raise ValueError(f"experiment name must be a non-empty identifier, got {name!r}")
    if name in _REGISTRY and not replace:
        raise ValueError(f"an experiment named {name!r} is registered already")
    _REGISTRY[name] = experiment
    return experiment


def unregister(name: str) -> None:
    _REGISTRY.pop(name, None)


def _load_builtins() -> None:
    global _BUILTINS_LOADED
    if not _BUILTINS_LOADED:
        _BUILTINS_LOADED = True
        from regrasp.experiments.builtin import BUILTINS

        for experiment in BUILTINS:
            register(experiment)


def get(name: str) -> Experiment:
    _load_builtins()
    try:
        return _REGISTRY[name]
    except KeyError:
        known = ", ".join(sorted(_REGISTRY)) or "none"
        raise KeyError(f"no experiment named {name!r} (registered: {known})") from None


def names() -> list[str]:
    _load_builtins()
    return list(_REGISTRY)


def experiments() -> Iterator[Experiment]:
    _load_builtins()
    yield from list(_REGISTRY.values())
