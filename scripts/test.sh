#!/usr/bin/env bash
# The whole test suite: formatting, lints, Rust tests (unit, integration,
# property tests), then the Python tests of the FMU and the tools around it.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_venv
ensure_chromium
step "cargo fmt --check"
cargo fmt --all -- --check
build_release
# The FMUs before the package: the package ships them.
package_fmu
install_python_package
# After the release build and on its profile, so that clippy reuses its
# build scripts and proc macros.
step "cargo clippy --all-targets -D warnings"
cargo clippy --workspace --all-targets --release -- -D warnings
step "Rust tests"
# On the release profile, so that the dependencies built for the FMU and the
# CLI above serve the tests too.
if cargo nextest --version >/dev/null 2>&1; then
  cargo nextest run --workspace --cargo-profile release --no-fail-fast
else
  cargo test --workspace --release --no-fail-fast
fi
cargo test --workspace --release --doc
# One run (pytest.ini at the root collects the three folders).
step "Python tests of the FMU, the planner, the grid co-simulation and the awe package (pytest tests grid/tests python/tests)"
"$VENV/bin/python" -m pytest tests grid/tests python/tests -q
step "Done"
