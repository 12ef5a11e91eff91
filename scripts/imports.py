#!/usr/bin/env python3
"""The module import graph of each Rust crate and Python package of the
workspace, measured from the code's own paths (`use crate::...`,
`super::...`, `self::...` and a module's children named in its code; a
Python module's `import` and `from ... import`), and the circles in it.

    scripts/imports.py [--graph] [CRATE_OR_PACKAGE_DIR ...]

Prints, for every crate (default: the workspace members of Cargo.toml) and
Python package (a folder with `__init__.py`; default: the grid's
`grid/src/awe_grid`), each circle of modules that name each other, and
exits 1 when there is one. `--graph` prints every edge as well.

A circle is looked for on every floor of the module tree: the children of one
module form the nodes, and an edge `a -> b` says that code in `a` (or below
it) names an item of `b` (or below it). A module's own items (`(self)` in the
graph) are the face of its children: a child may use them and they may use a
child, which is no circle. A path through a re-export (`pub use child::Item`) counts as a use
of the module that defines the item. Comments, strings and `#[cfg(test)]`
modules are left out: a test may use the layer above the code it tests.

A Python package's face (its `__init__.py`) is a node of its floor like its
children: Python runs the face before it returns a name from it, so a child
that imports its package's face while the face imports that child is a
circle. Every import counts, at a module's top or inside a function (a lazy
import only hides a circle until the call); importing a submodule runs its
parent packages first, which is the package structure, not an edge; a name
imported from a package that is not a submodule of it (`from . import
read_record`) is an edge to the package's face.
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: The Python packages checked by default (python/awe has its own check,
#: python/tests/test_imports.py).
PYTHON_PACKAGES = [ROOT / "grid" / "src" / "awe_grid"]


@dataclass
class Module:
    """One module of a crate: its path from the crate root and its code."""

    path: tuple[str, ...]
    file: Path
    children: set[str] = field(default_factory=set)
    #: `pub use` re-exports: item name -> the path it names (absolute)
    reexports: dict[str, tuple[str, ...]] = field(default_factory=dict)
    #: absolute paths this module's code names (its inline non-test modules included)
    uses: list[tuple[str, ...]] = field(default_factory=list)


def strip_code(text: str) -> str:
    """The code without comments, strings and character literals (each string
    becomes `""`), so that words in them are not taken for paths."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        elif text.startswith("/*", i):
            depth, i = 1, i + 2
            while i < n and depth:
                if text.startswith("/*", i):
                    depth, i = depth + 1, i + 2
                elif text.startswith("*/", i):
                    depth, i = depth - 1, i + 2
                else:
                    out.append("\n" if text[i] == "\n" else "")
                    i += 1
        elif (m := re.match(r'b?r(#*)"', text[i:])) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            end = '"' + m.group(1)
            j = text.find(end, i + m.end())
            j = n if j < 0 else j + len(end)
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append('""' + "\n" * text.count("\n", i, j))
            i = j + 1
        elif c == "'" and (m := re.match(r"'(\\.[^']*|[^\\'])'", text[i:])):
            out.append("' '")
            i += m.end()
        else:
            out.append(c)
            i += 1
    return "".join(out)


def without_test_modules(code: str) -> str:
    """The code with every `#[cfg(test)]` item (a module or a function) removed."""
    while (m := re.search(r"#\[cfg\(test\)\]", code)) is not None:
        start = m.start()
        rest = code[m.end() :]
        semi, brace = rest.find(";"), rest.find("{")
        if brace < 0 or (0 <= semi < brace):
            code = code[:start] + rest[semi + 1 :]
            continue
        depth, j = 0, brace
        while j < len(rest):
            if rest[j] == "{":
                depth += 1
            elif rest[j] == "}":
                depth -= 1
                if depth == 0:
                    break
            j += 1
        code = code[:start] + "\n" * rest.count("\n", 0, j) + rest[j + 1 :]
    return code


def use_trees(code: str):
    """Each `use` declaration: (is it `pub`, the paths it names as segment
    lists, with `{a, b::c}` groups expanded and `as` renames dropped)."""
    for m in re.finditer(r"(\bpub(?:\([^)]*\))?\s+)?\buse\s+([^;]*);", code):
        # `a as b` becomes `a@b` before the spaces go
        tree = re.sub(r"\s+", "", re.sub(r"\s+as\s+(\w+)", r"@\1", m.group(2)))
        yield bool(m.group(1)), list(expand(tree))


def expand(tree: str):
    """The paths of a use tree, e.g. `a::{b,c::{d,e}}` -> a::b, a::c::d, a::c::e."""
    depth = 0
    for i, ch in enumerate(tree):
        if ch == "{":
            if depth == 0:
                prefix = tree[:i]
                inner = tree[i + 1 : tree.rindex("}")]
                for part in split_top(inner):
                    for p in expand(part):
                        yield (prefix + p) if p != "self" else prefix.rstrip(":")
                return
            depth += 1
    yield tree


def split_top(s: str):
    depth, start = 0, 0
    for i, ch in enumerate(s):
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "," and depth == 0:
            if s[start:i]:
                yield s[start:i]
            start = i + 1
    if s[start:]:
        yield s[start:]


def module_files(src: Path, root: Path) -> dict[tuple[str, ...], Path]:
    """Every file module of a crate by its module path."""
    mods: dict[tuple[str, ...], Path] = {(): root}
    for f in sorted(src.rglob("*.rs")):
        if f == root or f.parent.name == "bin" or (f.parent == src and f.name in ("main.rs", "lib.rs")):
            continue
        rel = f.relative_to(src).with_suffix("")
        parts = tuple(rel.parts)
        if parts[-1] == "mod":
            parts = parts[:-1]
        mods[parts] = f
    return mods


def inline_modules(code: str):
    """Inline `mod name { ... }` blocks: (name, body) at the top level of `code`."""
    for m in re.finditer(r"\bmod\s+(\w+)\s*\{", code):
        depth, j = 1, m.end()
        while j < len(code) and depth:
            depth += {"{": 1, "}": -1}.get(code[j], 0)
            j += 1
        yield m.group(1), code[m.end() : j - 1]


def resolve(segs: list[str], here: tuple[str, ...], mods: dict) -> tuple[str, ...] | None:
    """The absolute path a path names from module `here`, or None when it
    names another crate (or a local item we cannot place)."""
    if not segs or not segs[0]:
        return None
    first = segs[0]
    if first == "crate":
        return tuple(segs[1:])
    if first == "self":
        return here + tuple(segs[1:])
    if first == "super":
        base = list(here)
        while segs and segs[0] == "super":
            if not base:
                return None
            base.pop()
            segs = segs[1:]
        return tuple(base) + tuple(segs)
    if here + (first,) in mods:
        return here + tuple(segs)
    return None


def owner(path: tuple[str, ...], mods: dict[tuple[str, ...], Module], seen=None) -> tuple[str, ...]:
    """The module that defines what `path` names: the longest module prefix,
    followed through `pub use` re-exports of the item."""
    k = len(path)
    while k and path[:k] not in mods:
        k -= 1
    base = path[:k]
    if k < len(path):
        item = path[k]
        target = mods[base].reexports.get(item)
        seen = seen or set()
        if target is not None and target not in seen and target != path[: k + 1]:
            seen.add(target)
            return owner(target + path[k + 1 :], mods, seen)
    return base


def crate_modules(crate: Path) -> dict[tuple[str, ...], Module]:
    src = crate / "src"
    root = src / "lib.rs" if (src / "lib.rs").exists() else src / "main.rs"
    files = module_files(src, root)
    mods: dict[tuple[str, ...], Module] = {}
    codes: dict[tuple[str, ...], str] = {}
    # modules declared `#[cfg(test)] mod name;` live in files of their own:
    # left out with their children, as inline test modules are
    test_only: set[tuple[str, ...]] = set()
    for path, f in files.items():
        decl = r"#\[cfg\(test\)\]\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;"
        test_only.update(path + (m.group(1),) for m in re.finditer(decl, strip_code(f.read_text(encoding="utf-8"))))
    files = {p: f for p, f in files.items() if not any(p[: len(t)] == t for t in test_only)}
    for path, f in files.items():
        code = without_test_modules(strip_code(f.read_text(encoding="utf-8")))
        pending = [(path, code)]
        while pending:
            p, c = pending.pop()
            mods[p] = Module(p, f)
            codes[p] = c
            for name, body in inline_modules(c):
                pending.append((p + (name,), body))
                codes[p] = codes[p].replace(body, "", 1)
    for p in mods:
        if p:
            mods[p[:-1]].children.add(p[-1]) if p[:-1] in mods else None
    for p, code in codes.items():
        m = mods[p]
        for public, paths in use_trees(code):
            for s in paths:
                s, _, alias = s.partition("@")
                segs = s.split("::")
                glob = segs[-1] == "*"
                if glob:
                    segs = segs[:-1]
                target = resolve(segs, p, mods)
                if target is None:
                    continue
                m.uses.append(target)
                if public and target and not glob:
                    m.reexports[alias or target[-1]] = target
        body = re.sub(r"\buse\s+[^;]*;", "", code)
        for hit in re.finditer(r"(?<![\w:])((?:crate|super|self|[a-z_][a-z0-9_]*)(?:::\w+)+)", body):
            segs = hit.group(1).split("::")
            target = resolve(segs, p, mods)
            if target is not None:
                m.uses.append(target)
    return mods


def edges(mods: dict[tuple[str, ...], Module]) -> dict[tuple[str, ...], set[tuple[str, str]]]:
    """Per floor (a module path), the edges between its children and `(self)`."""
    floors: dict[tuple[str, ...], set[tuple[str, str]]] = {}
    for p, m in mods.items():
        for use in m.uses:
            t = owner(use, mods)
            k = 0
            while k < len(p) and k < len(t) and p[k] == t[k]:
                k += 1
            floor = p[:k]
            a = p[k] if k < len(p) else "(self)"
            b = t[k] if k < len(t) else "(self)"
            if a != b:
                floors.setdefault(floor, set()).add((a, b))
    return floors


def circles(es: set[tuple[str, str]], face_is_node: bool = False) -> list[list[str]]:
    """The strongly connected components with more than one node (Tarjan)
    among the children of a floor: a module's own items (`(self)`) are its
    face, which its children may use and which may use (and re-export)
    them, as a parent module does in Rust; with `face_is_node` (a Python
    package's `__init__.py`) the face is a node like the children."""
    graph: dict[str, set[str]] = {}
    for a, b in es:
        if "(self)" in (a, b) and not face_is_node:
            continue
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def is_python_package(folder: Path) -> bool:
    return (folder / "__init__.py").is_file()


def python_modules(package: Path) -> dict[tuple[str, ...], Module]:
    """Every module of a Python package by its path below the package (its
    `__init__.py` is `()`), with the package modules each one imports. A
    stub (`.pyi`) stands for an extension module that has no `.py`."""
    files: dict[tuple[str, ...], Path] = {}
    for f in sorted(package.rglob("*.py*")):
        if f.suffix not in (".py", ".pyi") or "__pycache__" in f.parts:
            continue
        parts = tuple(f.relative_to(package).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        if f.suffix == ".py" or parts not in files:
            files[parts] = f
    mods = {path: Module(path, f) for path, f in files.items()}
    for path in mods:
        if path:
            mods[path[:-1]].children.add(path[-1]) if path[:-1] in mods else None
    for path, m in mods.items():
        m.uses = python_uses(package.name, path, m.file, mods)
    return mods


def python_uses(name: str, here: tuple[str, ...], file: Path, mods: dict) -> list[tuple[str, ...]]:
    """The modules of package `name` that module `here` (in `file`) imports."""
    package = here if file.stem == "__init__" else here[:-1]  # where a relative import starts
    uses: list[tuple[str, ...]] = []
    for node in ast.walk(ast.parse(file.read_text(encoding="utf-8"), str(file))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                first, *rest = alias.name.split(".")
                if first == name and tuple(rest) in mods:
                    uses.append(tuple(rest))
        elif isinstance(node, ast.ImportFrom):
            module = tuple(node.module.split(".")) if node.module else ()
            if node.level:
                if node.level - 1 > len(package):
                    continue  # above the package
                target = package[: len(package) - (node.level - 1)] + module
            elif module[:1] == (name,):
                target = module[1:]
            else:
                continue  # another package
            if target not in mods:
                continue
            for alias in node.names:
                sub = target + (alias.name,)
                uses.append(sub if sub in mods else target)
    return [u for u in uses if u != here]


def workspace_crates() -> list[Path]:
    members = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["members"]
    return [ROOT / m for m in members]


def report(folder: Path, graph: bool) -> list[str]:
    """The circles of one crate or Python package, as printable lines."""
    if is_python_package(folder):
        mods, root, sep, face_is_node = python_modules(folder), folder.name, ".", True
    else:
        mods, root, sep, face_is_node = crate_modules(folder), "crate", "::", False
    lines = []
    for floor, es in sorted(edges(mods).items()):
        name = sep.join((root,) + floor)
        if graph:
            for a, b in sorted(es):
                print(f"{folder.name}: {name}: {a} -> {b}")
        for comp in circles(es, face_is_node):
            inner = [(a, b) for a, b in sorted(es) if a in comp and b in comp]
            lines.append(f"{folder.name}: circle in {name}: {', '.join(comp)} ({'; '.join(f'{a} -> {b}' for a, b in inner)})")
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "folders", nargs="*", type=Path,
        help="crate folders and Python package folders (default: the workspace members and the grid's package)",
    )
    ap.add_argument("--graph", action="store_true", help="print every edge too")
    args = ap.parse_args()
    found = []
    for folder in args.folders or workspace_crates() + PYTHON_PACKAGES:
        found += report(folder.resolve(), args.graph)
    for line in found:
        print(line)
    if not found:
        print("no import circle")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
