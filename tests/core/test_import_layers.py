"""The package's import graph: no circle between any two of its modules (an import
inside a function counts), and the bottom package imports nothing of the rest. The
layers themselves are checked by ``lint-imports`` (``[tool.importlinter]`` in
pyproject.toml, run by .ci/checks)."""

from __future__ import annotations

import ast
from pathlib import Path

import regrasp

ROOT = Path(regrasp.__file__).parent


def _modules() -> dict[str, Path]:
    out = {}
    for f in ROOT.rglob("*.py"):
        parts = f.relative_to(ROOT.parent).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return out


def _imports(module: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules ``module`` imports (``from pkg import sub`` is ``pkg.sub``)."""
    package = module.split(".") if path.name == "__init__.py" else module.split(".")[:-1]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package[: len(package) - node.level + 1] + ([base] if base else []))
            subs = {f"{base}.{a.name}" for a in node.names} & known
            found |= subs | ({base} if len(subs) < len(node.names) else set())
        elif isinstance(node, ast.Import):
            found |= {a.name for a in node.names}
    return (found & known) - {module}


def graph() -> dict[str, set[str]]:
    modules = _modules()
    return {m: _imports(m, p, set(modules)) for m, p in modules.items()}


def circles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in edges[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while (w := stack.pop()) != v:
                component.append(w)
            if component:
                out.append(sorted([v, *component]))

    for v in edges:
        if v not in index:
            visit(v)
    return out


def test_the_circle_finder_finds_a_circle() -> None:
    assert circles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert circles({"a": {"b"}, "b": set()}) == []


def test_no_module_imports_itself_through_others() -> None:
    assert circles(graph()) == []


def test_the_bottom_package_imports_nothing_above_it() -> None:
    edges = graph()
    core = {m for m in edges if m.startswith("regrasp.core")}
    assert core, "regrasp.core has modules"
    assert {(m, t) for m in core for t in edges[m] if t not in core} == set()


# ----- the Rust crates: the same rule between the files of a crate --------------------
CRATES = ROOT.parents[1] / "crates"


def _rust_module(src: Path, path: Path) -> tuple[str, ...]:
    parts = path.relative_to(src).with_suffix("").parts
    return parts[:-1] if parts[-1] in ("mod", "lib") else parts


def _rust_target(modules: set[tuple[str, ...]], here: tuple[str, ...], path: list[str]) -> tuple[str, ...] | None:
    """The longest module of ``modules`` that a ``crate::``/``super::`` path names."""
    base: tuple[str, ...]
    if path[0] == "crate":
        base, rest = (), path[1:]
    else:
        base, rest = here, path
        while rest and rest[0] == "super":
            base, rest = base[:-1], rest[1:]
    for n in range(len(rest), 0, -1):
        if (target := base + tuple(rest[:n])) in modules:
            return target
    return None


def rust_graph(src: Path) -> dict[str, set[str]]:
    """The files of one crate and the files each names through ``crate::`` or ``super::``
    paths (in ``use`` items and in expressions; doc comments left out)."""
    import re

    files = {_rust_module(src, p): p for p in src.rglob("*.rs")}
    modules = set(files)
    edges: dict[str, set[str]] = {}
    for module, path in files.items():
        code = "\n".join(line for line in path.read_text().splitlines() if not line.lstrip().startswith("//"))
        targets = set()
        for match in re.finditer(r"\b((?:crate|super)(?:::\w+)+)", code):
            # `super` is the module above the file's own (a mod.rs's own is its folder).
            target = _rust_target(modules, module, match.group(1).split("::"))
            if target is not None and target not in (module, ()):
                targets.add("::".join(target))
        edges["::".join(module)] = targets
    return edges


def test_no_rust_file_names_itself_through_others() -> None:
    for crate in sorted(p for p in CRATES.iterdir() if (p / "src").is_dir()):
        assert circles(rust_graph(crate / "src")) == [], crate.name


def test_the_rust_graph_sees_a_circle_between_two_files(tmp_path: Path) -> None:
    (tmp_path / "dynamics").mkdir()
    (tmp_path / "lib.rs").write_text("mod dynamics;\n")
    (tmp_path / "dynamics" / "mod.rs").write_text("mod rnea;\nmod joint_forces;\n")
    (tmp_path / "dynamics" / "rnea.rs").write_text("use super::joint_forces::checked;\n// super::x in a comment\n")
    (tmp_path / "dynamics" / "joint_forces.rs").write_text("fn f() { crate::dynamics::rnea::rnea(); }\n")
    assert circles(rust_graph(tmp_path)) == [["dynamics::joint_forces", "dynamics::rnea"]]
