"""The README's code snippets as the tests run them (a plain module,
importable from any test folder): every fenced block with its language and
the section it stands in. tests/test_docs.py checks what they are;
python/tests/test_wheel.py runs them, as printed, where a user of the wheel
would: in a bare venv with the extras they name."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"

# The section whose block is the source tree's own commands: CI (.ci/run)
# runs them, on a clone, not on an installed wheel.
SOURCE_TREE_SECTION = "Two commands"
# The languages of the blocks a user of the wheel runs: sh in a shell with
# the venv's bin/ first on PATH, python by the venv's interpreter.
RUNNABLE = ("sh", "python")


@dataclass(frozen=True)
class Snippet:
    """One fenced code block of the README."""

    section: str  # the heading above it (## or ###), without the hashes
    language: str  # the fence's info string
    code: str  # the block's text, as printed
    line: int  # the line of its opening fence (1-based)


def snippets(path: Path = README) -> list[Snippet]:
    """Every fenced block of `path`, in order."""
    found, section, fence = [], "", None
    lines = path.read_text(encoding="utf-8").splitlines()
    for number, line in enumerate(lines, 1):
        if fence is None:
            heading = re.match(r"#{2,3} (.+)$", line)
            if heading:
                section = heading.group(1).strip()
            opening = re.match(r"```(\S*)$", line)
            if opening:
                fence = (opening.group(1), number, [])
        elif line == "```":
            language, start, body = fence
            found.append(Snippet(section, language, "\n".join(body) + "\n", start))
            fence = None
        else:
            fence[2].append(line)
    assert fence is None, f"{path.name}: the block at line {fence[1]} is never closed"
    return found


def for_the_wheel(path: Path = README) -> list[Snippet]:
    """The blocks a user of the installed wheel runs, in order."""
    return [s for s in snippets(path) if s.section != SOURCE_TREE_SECTION]


def install_command(path: Path = README) -> str:
    """The command the Install section gives for the wheel of dist/ (inline
    code `pip install --find-links dist "awe-altitude[...]"`)."""
    install = path.read_text(encoding="utf-8").split("## Install\n", 1)[1].split("\n## ", 1)[0]
    commands = re.findall(r"`(pip install\s+--find-links\s+dist\s+[^`]+)`", " ".join(install.split()))
    assert len(commands) == 1, commands
    return commands[0]


def extras(command: str) -> list[str]:
    """The extras an install command names (`awe-altitude[netcdf,fmu]`)."""
    named = re.fullmatch(r'.*"awe-altitude\[([a-z0-9,-]+)\]"', command)
    assert named, command
    return named.group(1).split(",")
