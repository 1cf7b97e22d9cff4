"""Readable messages for invalid experiment configs (shared by every experiment)."""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ConfigDict, ValidationError

M = TypeVar("M", bound=BaseModel)


class StrictModel(BaseModel):
    """Base of config models: unknown fields are errors, values are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class ConfigError(ValueError):
    """An experiment config is invalid; the message names each bad field and its value."""


def _where(loc: tuple[int | str, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out or "config"


def describe(error: ValidationError) -> str:
    """One line per bad field: where it is (``objects[0].size``), its value and why.
    A validator's own message (a ``ValueError`` raised in the model) names the values
    itself, so it is given as it is."""
    lines = []
    for e in error.errors():
        where = _where(tuple(e["loc"]))
        if e["type"] == "extra_forbidden":
            lines.append(f"{where}: unknown field")
        elif e["type"] == "value_error":
            lines.append(f"{where}: {e['msg'].removeprefix('Value error, ')}")
        else:
            lines.append(f"{where} = {e.get('input')!r}: {e['msg']}")
    return "invalid config:\n  " + "\n  ".join(lines)


def validate(model: type[M], data: object) -> M:
    """``model`` from ``data``, or a :class:`ConfigError` naming every bad field."""
    try:
        return model.model_validate(data)
    except ValidationError as e:
        raise ConfigError(describe(e)) from None


def read_toml(path: Path | str, kind: str = "config file") -> tuple[str, dict[str, Any]]:
    """The text of the TOML file at ``path`` and its tables, or a :class:`ConfigError`
    saying why the ``kind`` of file could not be read or parsed."""
    try:
        text = Path(path).read_text()
    except OSError as e:
        raise ConfigError(f"{kind} {path}: {e.strerror}") from None
    try:
        return text, tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: not valid TOML: {e}") from None
