"""The package layout: every module imports on its own, the CLI is a leaf of the import
graph (no library module imports ``beadpath.cli``), and the shell's packages import one
another without a circle."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import beadpath

ROOT = Path(beadpath.__file__).parent

#: Packages (and modules) of the shell whose import graph must be acyclic.
SHELL = (
    "beadpath.cli",
    "beadpath.export",
    "beadpath.verify",
    "beadpath.study",
    "beadpath.io",
    "beadpath.paper",
)


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The beadpath modules ``name`` imports anywhere in its body (lazy imports included)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            targets = [base] + [f"{base}.{a.name}" for a in node.names]
        else:
            continue
        for t in targets:
            while t and t not in known:
                t = t.rpartition(".")[0]
            if t.startswith("beadpath") and t != name:
                out.add(t)
    return out


def _graph() -> dict[str, set[str]]:
    mods = _modules()
    return {name: _imports(name, path, set(mods)) for name, path in mods.items()}


def _group(name: str) -> str | None:
    return next((g for g in SHELL if name == g or name.startswith(g + ".")), None)


def test_no_library_module_imports_the_cli():
    # ``__main__`` modules are entry points like the console script: nothing imports them.
    offenders = {
        (m, t)
        for m, deps in _graph().items()
        if _group(m) != "beadpath.cli" and not m.endswith(".__main__")
        for t in deps
        if _group(t) == "beadpath.cli"
    }
    assert not offenders, f"library modules importing the CLI: {sorted(offenders)}"


def test_shell_packages_import_each_other_without_a_circle():
    edges: dict[str, set[str]] = {g: set() for g in SHELL}
    for m, deps in _graph().items():
        g = _group(m)
        if g is None or m.endswith(".__main__"):
            continue
        edges[g] |= {h for t in deps if (h := _group(t)) is not None and h != g}
    state: dict[str, int] = {}

    def visit(g: str, trail: list[str]) -> None:
        if state.get(g) == 1:
            raise AssertionError("import circle: " + " -> ".join([*trail, g]))
        if state.get(g) == 2:
            return
        state[g] = 1
        for h in sorted(edges[g]):
            visit(h, [*trail, g])
        state[g] = 2

    for g in SHELL:
        visit(g, [])


def test_cli_modules_import_each_other_without_a_circle():
    graph = {m: {t for t in deps if _group(t) == "beadpath.cli"} for m, deps in _graph().items()}
    cli = [m for m in graph if _group(m) == "beadpath.cli"]
    done: set[str] = set()

    def visit(m: str, trail: tuple[str, ...]) -> None:
        assert m not in trail, "import circle: " + " -> ".join([*trail, m])
        if m in done:
            return
        for t in sorted(graph[m]):
            if t != "beadpath.cli":  # the package re-exports; its modules never import it
                visit(t, (*trail, m))
        done.add(m)

    for m in cli:
        visit(m, ())
    # ``beadpath.cli.__main__`` is an entry point like the console script: it may call the package's main
    assert all(
        "beadpath.cli" not in graph[m] for m in cli if m != "beadpath.cli" and not m.endswith(".__main__")
    )


def test_every_module_imports_first_in_a_fresh_interpreter():
    # Each module is imported first (the others dropped from sys.modules, the extension
    # kept: it initialises once per process), so an import-order circle shows up.
    names = sorted(n for n in _modules() if not n.endswith("__main__") and n != "beadpath._core")
    code = (
        "import importlib, sys\n"
        "import beadpath._core\n"
        f"for name in {names!r}:\n"
        "    for k in [k for k in sys.modules if k.startswith('beadpath') and k != 'beadpath._core']:\n"
        "        del sys.modules[k]\n"
        "    importlib.import_module(name)\n"
        "print('ok', len(sys.argv))\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=False
    )
    assert proc.returncode == 0, proc.stderr
