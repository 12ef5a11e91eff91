"""The package's `awe` command (console script `awe`, `python -m awe`): the
Rust program inside the extension module gives the output, exit codes and
files of the `awe` binary of the source build, and Ctrl-C ends it as it
ends the binary. (python/tests/test_wheel.py runs it from the wheel in a
bare venv.)"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from childproc import default_sigint

import awe

ROOT = Path(__file__).resolve().parents[2]
AWE_BIN = Path(os.environ.get("AWE_BIN", ROOT / "target" / "release" / "awe"))
# The console script pip and maturin put beside this interpreter.
SCRIPT = Path(sys.executable).parent / "awe"
COMMANDS = {"console script": [str(SCRIPT)], "python -m awe": [sys.executable, "-m", "awe"]}

# What the two must agree on: successes with files, results on stdout and
# diagnostics on stderr, clap's help, version and usage errors (exit 2), a
# failing subcommand (exit 1) with and without --json.
CASES = {
    "version": ["--version"],
    "help": ["run", "--help"],
    "usage error": ["study", "--threads", "0"],
    "json error": ["study", "--json", "--record", "missing.csv"],
    "error": ["compare", "--planner", "flow"],
    "run": ["run", "--sensor", "remote", "--objective", "expected_energy", "--horizon", "2", "--trajectory", "t.csv"],
    "synth": ["synth", "--seed", "11", "--out", "s.csv"],
    "completions": ["completions", "bash"],
}


def files(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def outcome(cmd, cwd):
    cwd.mkdir()
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, env={**os.environ, "NO_COLOR": "1"})
    return done.returncode, done.stdout, done.stderr, files(cwd)


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_the_package_command_is_the_binary(command, case, tmp_path):
    assert AWE_BIN.exists(), f"{AWE_BIN} missing: build it with `cargo build --release -p awe-cli`"
    args = CASES[case]
    want = outcome([str(AWE_BIN), *args], tmp_path / "binary")
    got = outcome([*COMMANDS[command], *args], tmp_path / "package")
    assert got[0] == want[0], (got[2], want[2])
    assert got[1] == want[1]
    assert got[2] == want[2]
    assert got[3] == want[3]
    # the cases are what they claim: each exit code and stream is exercised
    code, out, err, written = want
    expected_code = {"usage error": 2, "json error": 1, "error": 1}.get(case, 0)
    assert code == expected_code, err
    assert bool(written) == (case in ("run", "synth"))
    if case == "json error":
        assert out.startswith(b'{"error":{"kind":"record",') and err.startswith(b"error: missing.csv")


def test_the_console_script_is_installed_with_the_package():
    assert SCRIPT.is_file() and os.access(SCRIPT, os.X_OK)
    assert "from awe._cli import main" in SCRIPT.read_text()
    version = subprocess.run([str(SCRIPT), "--version"], capture_output=True, text=True)
    assert version.returncode == 0 and version.stdout == f"awe {awe.__version__}\n", version


# A generous bound for the process to end after SIGINT: the default
# disposition ends it at once; only a handler that swallows the signal
# (Python's, which the program would never see) gets near it.
EXIT_TIMEOUT_S = 30
# Long enough (minutes) that the signal arrives mid-study.
SLOW = ["study", "--horizon", "8", "--samples", "2000", "--out", "out"]


def sigint_disposition_is_default(pid):
    """Whether the process neither catches nor ignores SIGINT (its
    SigCgt and SigIgn masks in /proc)."""
    masks = {}
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        key, _, value = line.partition(":")
        if key in ("SigCgt", "SigIgn"):
            masks[key] = int(value, 16)
    bit = 1 << (signal.SIGINT - 1)
    return not (masks["SigCgt"] & bit or masks["SigIgn"] & bit)


def running_the_program(pid, binary):
    """Whether the process is inside the program: for the binary, its
    computing threads have started; for the package's command, the
    extension is loaded (after Python set its own SIGINT handler at
    start-up) and the default SIGINT disposition is back."""
    if binary:
        return len(os.listdir(f"/proc/{pid}/task")) > 1
    return "_awe.abi3.so" in Path(f"/proc/{pid}/maps").read_text() and sigint_disposition_is_default(pid)


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="reads the process's state in /proc")
@pytest.mark.parametrize("binary", [True, False], ids=["binary", "console script"])
def test_ctrl_c_ends_the_command_as_it_ends_the_binary(binary, tmp_path):
    cmd = [str(AWE_BIN if binary else SCRIPT), *SLOW]
    child = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             preexec_fn=default_sigint)
    try:
        deadline = time.monotonic() + EXIT_TIMEOUT_S
        while not running_the_program(child.pid, binary):
            assert child.poll() is None, child.communicate()
            assert time.monotonic() < deadline, "the command never started the program"
            time.sleep(0.01)
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=EXIT_TIMEOUT_S)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    # Ended by the signal (its shell status 130), before it wrote anything.
    assert child.returncode == -signal.SIGINT, (child.returncode, err)
    assert not (tmp_path / "out" / "study.json").exists()
    assert b"Traceback" not in err and b"KeyboardInterrupt" not in err, err
