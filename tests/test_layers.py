"""The house's order, measured from the code (docs/architecture.md): no
import circle among the modules of any Rust crate or of the grid's Python
package (scripts/imports.py); the grid package's core imports none of its
two faces (mosaik, HELICS), which import the core and never each other; and
no source file over about 700 lines that does not say at its top why it is
one file."""

import ast
import functools
import importlib.util
import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "imports.py"
# The grid's package: a core under two faces (docs/architecture.md).
GRID = ROOT / "grid" / "src" / "awe_grid"
FACES = ("mosaik", "helics")
# A source file longer than this says why in its opening comment.
LONG_LINES = 700


@functools.cache
def imports():
    """scripts/imports.py as a module."""
    spec = importlib.util.spec_from_file_location("awe_imports", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=120)


def test_no_crate_or_package_has_an_import_circle():
    done = run()
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.strip() == "no import circle"
    # the default run reads the grid's package too
    assert "awe_grid: awe_grid.helics: scenario -> federation" in run("--graph").stdout


def crate(tmp_path, files):
    """A crate folder with the given src/ files (paths relative to src/)."""
    for name, text in files.items():
        path = tmp_path / "src" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    return tmp_path


def assert_circle(crate_dir, line):
    """The script fails on the crate and names the circle."""
    done = run(crate_dir)
    assert done.returncode == 1
    assert line in done.stdout, done.stdout


def test_a_circle_between_top_modules_is_found(tmp_path):
    c = crate(
        tmp_path,
        {
            "lib.rs": "pub mod a;\npub mod b;\npub mod c;\npub use a::Alpha;\n",
            "a.rs": "use crate::b::Beta;\npub struct Alpha(Beta);\n",
            "b.rs": "pub struct Beta;\npub fn gamma() -> crate::c::Gamma { crate::c::Gamma }\n",
            # through the crate root's re-export of a::Alpha
            "c.rs": "pub struct Gamma;\npub fn alpha(x: crate::Alpha) -> crate::Alpha { x }\n",
        },
    )
    assert_circle(c, "circle in crate: a, b, c")


def test_a_circle_among_a_modules_children_is_found(tmp_path):
    c = crate(
        tmp_path,
        {
            "lib.rs": "pub mod sim;\n",
            "sim/mod.rs": "mod pool;\nmod tally;\npub use tally::Tally;\n",
            "sim/pool.rs": "use super::Tally;\npub struct Pool(Tally);\n",
            "sim/tally.rs": "pub struct Tally;\nfn f(_: super::pool::Pool) {}\n",
        },
    )
    assert_circle(c, "circle in crate::sim: pool, tally")


def test_parents_tests_comments_and_strings_make_no_circle(tmp_path):
    c = crate(
        tmp_path,
        {
            "lib.rs": "pub mod low;\npub mod high;\n",
            # a parent module and its children name each other: its face
            "low/mod.rs": "mod part;\npub use part::Part;\npub struct Face;\n",
            "low/part.rs": "use super::Face;\npub struct Part(Face);\n",
            "high.rs": "use crate::low::Part;\npub struct High(Part);\n",
            # a test of the lower module may use the higher one
            "low/extra.rs": "",
        },
    )
    (c / "src" / "low" / "mod.rs").write_text(
        textwrap.dedent(
            """\
            mod part;
            pub use part::Part;
            // crate::high::High in a comment
            /// and [`crate::high::High`] in a doc comment
            pub struct Face;
            pub const NAME: &str = "crate::high::High";
            #[cfg(test)]
            mod tests {
                use crate::high::High;
                fn t(_: High) {}
            }
            #[cfg(test)]
            mod checks;
            """
        )
    )
    # a test module in a file of its own
    (c / "src" / "low" / "checks.rs").write_text("use crate::high::High;\nfn t(_: High) {}\n")
    done = run(c)
    assert done.returncode == 0, done.stdout
    graph = run("--graph", c).stdout
    assert "crate: high -> low" in graph
    assert "low -> high" not in graph


def test_the_use_trees_are_read_with_groups_renames_and_globs():
    m = imports()
    code = "use crate::{a::{self, X as Y}, b::*};\npub use super::c::Z;\n"
    got = list(m.use_trees(code))
    assert got == [(False, ["crate::a", "crate::a::X@Y", "crate::b::*"]), (True, ["super::c::Z"])]


def package(tmp_path, files):
    """A Python package `pkg` with the given files (paths relative to it)."""
    return crate(tmp_path, {f"../pkg/{name}": text for name, text in files.items()}) / "pkg"


def test_a_circle_in_a_python_package_is_found(tmp_path):
    # a lazy import inside a function is an edge as well
    pkg = package(tmp_path, {
        "__init__.py": "",
        "a.py": "def f():\n    from .b import g\n    return g\n",
        "b.py": "import pkg.a\ndef g():\n    pass\n",
    })  # fmt: skip
    assert_circle(pkg, "pkg: circle in pkg: a, b (a -> b; b -> a)")


def test_a_package_face_and_its_child_that_import_each_other_are_a_circle(tmp_path):
    # Python runs the face before it hands out its names: a child that takes
    # one while the face imports that child is a circle
    pkg = package(tmp_path, {
        "__init__.py": "from .low import Low\nNAME = 'pkg'\n",
        "low.py": "from . import NAME\nclass Low: pass\n",
    })  # fmt: skip
    assert_circle(pkg, "pkg: circle in pkg: (self), low")


def test_a_circle_between_a_subpackage_and_a_module_is_found(tmp_path):
    pkg = package(tmp_path, {
        "__init__.py": "",
        "core.py": "from .face.run import main\n",
        "face/__init__.py": "",
        "face/run.py": "from ..core import main as _\ndef main(): pass\n",
    })  # fmt: skip
    assert_circle(pkg, "pkg: circle in pkg: core, face")


def test_python_imports_that_make_no_circle(tmp_path):
    pkg = package(tmp_path, {
        # the face takes its children's names; a child imports a sibling
        # (not through the face) and another package
        "__init__.py": "from .high import High\n",
        "high.py": "import os\nfrom pkg import low\nfrom .low import Low\nclass High(Low): pass\n",
        "low.py": "from json import dumps\nclass Low: pass\n",
        # a subpackage's module takes the parent's face and a module two floors up
        "sub/__init__.py": "",
        "sub/deep.py": "from .. import High\nfrom ..low import Low\n",
    })  # fmt: skip
    done = run(pkg)
    assert done.returncode == 0, done.stdout
    graph = run("--graph", pkg).stdout
    for edge in ("(self) -> high", "high -> low", "sub -> (self)", "sub -> low"):
        assert f"pkg: pkg: {edge}" in graph, graph
    assert "-> os" not in graph and "-> json" not in graph


def layer(path):
    """The layer of a grid module: its face, or the core."""
    return path[0] if path and path[0] in FACES else "core"


def test_the_grid_core_imports_no_face_and_the_faces_not_each_other():
    mods = imports().python_modules(GRID)
    # the graph is read at all: each face on the core, each within itself
    assert ("fmu",) in mods[("mosaik", "simulator")].uses
    assert ("settings",) in mods[("helics", "federation")].uses
    assert ("helics", "common") in mods[("helics", "turbine")].uses
    wrong = []
    for path, m in sorted(mods.items()):
        for use in m.uses:
            if layer(use) not in ("core", layer(path)):
                wrong.append(f"{'.'.join(('awe_grid',) + path)} ({layer(path)}) imports {'.'.join(('awe_grid',) + use)}")
    assert not wrong, "imports against the layers:\n" + "\n".join(wrong)


@pytest.mark.parametrize("face", (None,) + FACES, ids=("core",) + FACES)
def test_importing_a_grid_layer_loads_no_other_face(face):
    # The same from the interpreter's side: every module of the core (and of
    # `face`) imported, and no module of another face, nor that face's
    # framework, is loaded.
    mods = [p for p in imports().python_modules(GRID) if layer(p) in ("core", face) and p[-1:] != ("__main__",)]
    names = [".".join(("awe_grid",) + p) for p in mods]
    frameworks = {"mosaik": "mosaik_api_v3", "helics": "helics"}
    others = [f for f in FACES if f != face]
    code = textwrap.dedent(f"""\
        import importlib, json, sys
        for name in {names!r}:
            importlib.import_module(name)
        print(json.dumps(sorted(sys.modules)))
        """)
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    loaded = set(json.loads(done.stdout))
    assert set(names) <= loaded
    for other in others:
        assert not any(m == f"awe_grid.{other}" or m.startswith(f"awe_grid.{other}.") for m in loaded), other
        assert frameworks[other] not in loaded, frameworks[other]


def rust_sources():
    """Every Rust source of the workspace's crates (src, tests, benches, examples)."""
    for member in imports().workspace_crates():
        for folder in ("src", "tests", "benches", "examples"):
            yield from sorted((member / folder).rglob("*.rs"))


def opening_comment(text):
    """The comment lines a file opens with."""
    lines = []
    for line in text.splitlines():
        if line.startswith("//"):
            lines.append(line)
        elif line.strip() or lines:
            break
    return "\n".join(lines)


def unexplained_long_files(files, opening):
    """The files over LONG_LINES lines whose opening (`opening(text)`) does
    not say why each is one file, with their line counts."""
    long = []
    for f in files:
        text = f.read_text(encoding="utf-8")
        if text.count("\n") > LONG_LINES and "one file" not in opening(text).lower():
            long.append(f"{f.relative_to(ROOT)}: {text.count(chr(10))} lines")
    return long


def test_long_files_say_why_they_are_one_file():
    files = list(rust_sources())
    assert len(files) > 50, "the crates' sources were not found"
    long = unexplained_long_files(files, opening_comment)
    assert not long, "over %d lines without saying why it is one file:\n%s" % (LONG_LINES, "\n".join(long))


def test_long_grid_modules_say_why_they_are_one_file():
    files = sorted(GRID.rglob("*.py"))
    assert len(files) > 15, "the grid package's sources were not found"
    # a Python module's opening is its docstring
    long = unexplained_long_files(files, lambda text: ast.get_docstring(ast.parse(text)) or "")
    assert not long, "over %d lines without saying why it is one file:\n%s" % (LONG_LINES, "\n".join(long))


@pytest.mark.parametrize("text,want", [("//! a\n//! One file: b\nfn x() {}\n", True), ("fn x() {}\n// one file\n", False)])
def test_the_opening_comment_is_the_files_first_comment_lines(text, want):
    assert ("one file" in opening_comment(text).lower()) == want
