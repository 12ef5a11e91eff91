"""The import graph of the package `awe` has no circle.

Every `import` and `from ... import` of python/awe (at a module's top or
inside a function: a lazy import only hides a circle until the call) is read
with `ast`, resolved to the module it names, and the graph is searched for a
cycle. Importing a submodule runs its parent packages first; that is the
package structure, not an edge. A name imported from a package that is not a
submodule of it (``from . import read_record``) is an edge to the package.
"""

from __future__ import annotations

import ast
from pathlib import Path
from typing import Dict, List, Optional, Set

PACKAGE = Path(__file__).resolve().parents[1] / "awe"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules() -> Dict[str, Path]:
    found = {module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
    found.update({module_name(p): p for p in sorted(PACKAGE.rglob("*.pyi"))})
    return found


def imports(name: str, path: Path, known: Set[str]) -> Set[str]:
    """The modules of the package that the module `name` imports."""
    is_package = path.name == "__init__.py"
    package = name if is_package else name.rpartition(".")[0]
    out: Set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names if a.name in known)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base_parts = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(base_parts + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            if base not in known:
                continue
            for a in node.names:
                sub = f"{base}.{a.name}"
                out.add(sub if sub in known else base)
    out.discard(name)
    return out


def find_cycle(graph: Dict[str, Set[str]]) -> Optional[List[str]]:
    """A cycle of `graph` as its modules in order (the first again at the end), or None."""
    state: Dict[str, int] = {}  # 1: on the current path, 2: done
    path: List[str] = []

    def visit(n: str) -> Optional[List[str]]:
        state[n] = 1
        path.append(n)
        for m in sorted(graph[n]):
            if state.get(m) == 1:
                return path[path.index(m) :] + [m]
            if m not in state:
                found = visit(m)
                if found:
                    return found
        path.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state:
            found = visit(n)
            if found:
                return found
    return None


def graph_of_package() -> Dict[str, Set[str]]:
    known = modules()
    return {name: imports(name, path, set(known)) for name, path in known.items()}


def test_the_package_has_no_import_circle():
    graph = graph_of_package()
    # The graph is read at all: the package's top takes its layers below it.
    assert {"awe._awe", "awe.records", "awe.evaluation", "awe.fmu"} <= graph["awe"]
    assert "awe.sweeps.spec" in graph["awe.sweeps.tasks"]
    cycle = find_cycle(graph)
    assert cycle is None, "import circle: " + " -> ".join(cycle)


def test_the_cycle_search_finds_a_circle_and_a_lazy_import(tmp_path):
    # The checker itself, on a package of its own: a lazy `from . import x`
    # back to the package's top is a circle.
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("from .a import f\nvalue = 1\n")
    (pkg / "a.py").write_text("def f():\n    from . import value\n    return value\n")
    (pkg / "b.py").write_text("from .a import f\n")
    names = {"pkg": pkg / "__init__.py", "pkg.a": pkg / "a.py", "pkg.b": pkg / "b.py"}
    graph = {n: imports(n, p, set(names)) for n, p in names.items()}
    assert graph == {"pkg": {"pkg.a"}, "pkg.a": {"pkg"}, "pkg.b": {"pkg.a"}}
    assert find_cycle(graph) == ["pkg", "pkg.a", "pkg"]
    graph["pkg.a"] = set()
    assert find_cycle(graph) is None
