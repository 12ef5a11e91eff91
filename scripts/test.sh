#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust tests (unit, integration,
# property tests), then the Python tests of the FMU and the tools around it.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_venv
ensure_chromium
step "cargo fmt --check"
cargo fmt --all -- --check
# Clippy (-D warnings) compiles the workspace's crates in every build below:
# the release build of every target (libraries, programs, tests, benches,
# examples) is the lint pass of `cargo clippy --workspace --all-targets
# --release -- -D warnings`, with each dependency compiled once.
lint_while_building
build_release --all-targets
# The FMUs before the package: the package ships them.
package_fmu
install_python_package
step "Rust tests"
# On the release profile, so that the dependencies built for the FMU and the
# CLI above serve the tests too.
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --workspace --cargo-profile release --no-fail-fast
else
  cargo test --workspace --release --no-fail-fast
fi
cargo test --workspace --release --doc
# One run (pytest.ini at the root collects the three folders), on two
# processes (pytest-xdist): the tests share no files or ports (tmp_path,
# free ports), and --dist loadfile keeps each file's tests, and so its
# module fixtures (the wheel of python/tests/test_wheel.py), in one process.
# --durations lists the slowest tests, the first place to look when the
# suite grows slow.
step "Python tests of the FMU, the planner, the grid co-simulation and the awe package (pytest -n 2 tests grid/tests python/tests)"
"$VENV/bin/python" -m pytest tests grid/tests python/tests -q -n 2 --dist loadfile --durations=20
step "Done"
