#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust tests (unit, integration,
# property tests), then the Python tests of the FMU and the tools around it.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_venv
step "cargo fmt --check"
cargo fmt --all -- --check
step "cargo clippy --all-targets -D warnings"
cargo clippy --workspace --all-targets -- -D warnings
build_release
package_fmu
step "Rust tests"
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --workspace --no-fail-fast
else
  cargo test --workspace --no-fail-fast
fi
cargo test --workspace --doc
# Two runs: each folder has its own conftest.py, imported by module name.
step "Python tests of the FMU and the planner (pytest tests)"
"$VENV/bin/python" -m pytest tests -q
step "Python tests of the grid co-simulation (pytest grid/tests)"
"$VENV/bin/python" -m pytest grid/tests -q
