"""A griffe extension for the API pages (mkdocstrings): the docstrings' reST roles become
cross-references, their ``::`` literal blocks Markdown code blocks.

The docstrings of this package are written with Sphinx's roles (``:class:`Loop```,
``:meth:`~regrasp.rtloop.Loop.stats```, ``:mod:`.campaign```), which Markdown would show
as they are. Each role becomes an optional cross-reference (a link when its target is on
a page of the site, plain code otherwise, never a warning): the name is looked up in the
scope of the object whose docstring it is (as Python resolves it: its members, its
module's imports, its parents), a name with a leading dot in the enclosing package, and
``~`` shows its last part only, as in Sphinx. Loaded by ``mkdocs.yml``
(``plugins.mkdocstrings.handlers.python.options.extensions``).
"""

from __future__ import annotations

import html
import re
from typing import Any

from griffe import Extension, GriffeLoader, Module, Object

ROLE = re.compile(r":(?:py:)?(?:class|meth|func|mod|attr|data|exc|obj|const):`(~?)([^`]+)`")
LITERAL = re.compile(r"(\S)::\n(\s*\n)")


def _lookup(root: Module, path: str) -> bool:
    """Whether ``path`` names an object of the package ``root``."""
    if path == root.path:
        return True
    if not path.startswith(root.path + "."):
        return False
    try:
        root[path[len(root.path) + 1 :]]
    except Exception:  # KeyError, or an alias that does not resolve
        return False
    return True


def _target(root: Module, obj: Object, name: str) -> str | None:
    """The full path ``name`` refers to in the docstring of ``obj``, or None."""
    if name.startswith("."):
        module = obj if obj.is_module else obj.module
        package = module if module.is_package else module.parent
        candidates = [f"{module.path}{name}"] + ([f"{package.path}{name}"] if package is not None else [])
        return next((c for c in candidates if _lookup(root, c)), None)
    first, _, rest = name.partition(".")
    try:
        resolved = obj.resolve(first)
    except Exception:  # not in scope: a full path, or nothing of this package
        resolved = first
    path = f"{resolved}.{rest}" if rest else resolved
    return path if _lookup(root, path) else None


def _rewrite(root: Module, obj: Object, text: str) -> str:
    def role(match: re.Match[str]) -> str:
        tilde, name = match.group(1), match.group(2).strip()
        shown = name.lstrip(".").rsplit(".", 1)[-1] if tilde else name
        code = f"<code>{html.escape(shown)}</code>"
        path = _target(root, obj, name.lstrip("~"))
        if path is None:
            return code
        return f'<autoref identifier="{html.escape(path)}" optional>{code}</autoref>'

    return LITERAL.sub(r"\1:\n\2", ROLE.sub(role, text))


class RestRoles(Extension):
    """Rewrites every docstring of a loaded package (module docs)."""

    def on_package(self, *, pkg: Module, loader: GriffeLoader, **kwargs: Any) -> None:
        stack: list[Object] = [pkg]
        while stack:
            obj = stack.pop()
            if obj.docstring is not None:
                obj.docstring.value = _rewrite(pkg, obj, obj.docstring.value)
            stack.extend(member for member in obj.members.values() if isinstance(member, Object))
