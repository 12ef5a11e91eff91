"""The documentation book (docs/, mkdocs.yml): the method is the project's
own chapter with every section of the specification, every chapter is in
the navigation, and the README points into the book, not outside the
repository. The book builds with `mkdocs build --strict` (no broken internal
link or anchor, no page outside the navigation), and its Python API chapter
documents every public name of the installed `awe` package."""

import html
import inspect
import os
import re
import subprocess
import sys
from pathlib import Path

import awe

import yaml

import readme_snippets

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"

# The section headings of the method specification (sections 1-13), as the
# specification words them: the chapter must keep every one.
METHOD_HEADINGS = [
    "## 1. Grid, time, units",
    "## 2. Power (paper eq. 7)",
    "## 3. Sensors: what is observed after interval k",
    "## 4. Persistence forecast (paper eqs. 1-2)",
    "## 5. Objectives: stage reward of one move",
    "## 6. The horizon problem and its exact solution",
    "## 7. Closed loop and baselines",
    "## 8. Metrics and the study",
    "## 9. Convex formulations (Clarabel)",
    "## 10. Co-simulation semantics (the FMU)",
    "## 11. Beyond the paper: honest evaluation (options; defaults keep 1-10)",
    "### 11.1 Train/test split (`train_days = D`)",
    "### 11.2 Online Sigma (`sigma = online`, needs a split)",
    "### 11.3 Memory-aware persistence (`forecast = memory`)",
    "### 11.4 Uncertainty: paired day-block bootstrap",
    "## 12. Beyond the paper: the turbine's power as a table (option; default keeps section 2)",
    "## 13. Beyond the paper: statistical forecasts (option `forecast = shear | gpkf`; default keeps section 4)",
    "### 13.1 Shear (`forecast = shear`): power-law extrapolation",
    "### 13.2 GP-KF (`forecast = gpkf`): a Gaussian process over height, filtered in time",
    "### 13.3 Forecast skill",
    "### 13.4 A study of several forecasts",
]


def test_method_chapter_has_every_section_in_order():
    lines = (DOCS / "method.md").read_text(encoding="utf-8").splitlines()
    assert lines[0] == "# Method specification"
    found = [line for line in lines if line in METHOD_HEADINGS]
    assert found == METHOD_HEADINGS, "docs/method.md lost, renamed or reordered a section"
    # Each section has a body, not just its heading.
    text = "\n".join(lines)
    for here, nxt in zip(METHOD_HEADINGS, METHOD_HEADINGS[1:] + [None]):
        body = text.split(here + "\n", 1)[1]
        if nxt:
            body = body.split(nxt + "\n", 1)[0]
        assert len(body.split()) >= 20, f"{here} has almost no text"
    assert "arXiv:2001.07591" in text


def nav_pages(nav):
    for item in nav:
        value = next(iter(item.values())) if isinstance(item, dict) else item
        if isinstance(value, list):
            yield from nav_pages(value)
        else:
            yield value


def test_every_chapter_is_in_the_navigation():
    config = yaml.safe_load((ROOT / "mkdocs.yml").read_text(encoding="utf-8"))
    assert config["docs_dir"] == "docs"
    listed = list(nav_pages(config["nav"]))
    assert len(listed) == len(set(listed)), "a page is listed twice"
    on_disk = sorted(str(p.relative_to(DOCS)) for p in DOCS.rglob("*.md"))
    assert sorted(listed) == on_disk
    for page in ("method.md", "cli.md", "limits.md", "benchmarks.md", "architecture.md", "contributing.md"):
        assert page in listed


def test_readme_points_into_the_book():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "shared specification" not in readme
    assert "(docs/method.md)" in readme
    # A short front page: what it is, install, quick start, where the book
    # is, citation and licence; the rest lives in the book.
    assert len(readme.splitlines()) <= 200
    for heading in ("## Two commands", "## Install", "## Quick start", "## Documentation", "## How to cite", "## Licence"):
        assert heading + "\n" in readme, heading
    assert "scripts/setup.sh" in readme and "scripts/test.sh" in readme
    # Every link from the README into docs/ names a file that exists.
    for target in re.findall(r"\]\((docs/[^)#\s]+)", readme):
        assert (ROOT / target).is_file(), target


def test_the_book_builds_strict_with_the_python_api(tmp_path):
    site = tmp_path / "site"
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    page = (site / "api" / "index.html").read_text(encoding="utf-8")
    text = html.unescape(re.sub(r"<[^>]+>", " ", page))
    words = " ".join(re.findall(r"[A-Za-z0-9]+", text))
    # Every public name, with the first line of its docstring (compared word
    # for word: markup renders as text around them): the chapter is
    # generated from the package itself, so a name added without a
    # docstring, or a page that stopped rendering, fails here.
    for name in awe.__all__:
        doc = inspect.getdoc(getattr(awe, name))
        assert doc, f"awe.{name} has no docstring"
        first = " ".join(re.findall(r"[A-Za-z0-9]+", doc.strip().splitlines()[0]))
        assert first in words, (name, first)
    # Inspection of native classes would otherwise list dunders and the
    # built-in types' docstrings.
    assert "__eq__" not in text and "str(object=" not in text


def test_every_readme_snippet_is_run_by_a_test():
    """The README's blocks: the two commands of a clone (CI runs them:
    .ci/run execs scripts/test.sh, and scripts/setup.sh is its first half),
    and the rest, shell and Python, which python/tests/test_wheel.py runs as
    printed in a bare venv with the wheel."""
    blocks = readme_snippets.snippets()
    source = [b for b in blocks if b.section == readme_snippets.SOURCE_TREE_SECTION]
    assert len(source) == 1 and source[0].language == "sh", source
    commands = [line.split("#", 1)[0].strip() for line in source[0].code.splitlines()]
    assert commands == ["scripts/setup.sh", "scripts/test.sh"], commands
    for command in commands:
        assert (ROOT / command).is_file() and os.access(ROOT / command, os.X_OK), command
    assert "exec bash scripts/test.sh" in (ROOT / ".ci" / "run").read_text()
    wheel = readme_snippets.for_the_wheel()
    assert wheel == [b for b in blocks if b not in source]
    assert {b.language for b in wheel} == set(readme_snippets.RUNNABLE), [(b.line, b.language) for b in wheel]
    # the Python quick start and a newcomer's own lidar CSV are among them
    code = "".join(b.code for b in wheel)
    for used in ("awe.fmu.simulate", "awe study --record", "--resample 1800", "Record.from_pandas", "to_netcdf"):
        assert used in code, used
    assert readme_snippets.extras(readme_snippets.install_command()) == ["netcdf", "fmu"]


def test_the_front_pages_name_the_method_by_its_file():
    # The specification is docs/method.md: the README links it and names no
    # file METHOD.md, which a reader of the repository would not find.
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "METHOD.md" not in readme
    index = (DOCS / "index.md").read_text(encoding="utf-8")
    assert "[The method](method.md) (`docs/method.md`" in index
