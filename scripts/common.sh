# Shared set-up steps for scripts/setup.sh and scripts/test.sh: a Python
# virtual environment with the test and example dependencies, the release
# build of the workspace, the `awe` Python package and the FMU package.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
VENV="$ROOT/.venv"

START_S=$(date +%s)
# Each step prints the seconds elapsed since the script started.
step() { printf '\n==> [%ds] %s\n' "$(( $(date +%s) - START_S ))" "$*"; }

ensure_venv() {
  step "Python environment (.venv)"
  if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
  fi
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r tests/requirements.txt -r grid/requirements.txt -r python/requirements.txt -r docs/requirements.txt
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -e grid
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check maturin==1.16.0
  # pyo3's build script reads the interpreter from PYO3_PYTHON: the same one
  # for cargo and maturin, so that neither rebuilds pyo3 after the other.
  export PYO3_PYTHON="$VENV/bin/python"
}

# The Python package (distribution awe-altitude, import name awe; python/,
# PyO3 abi3 extension) into .venv, built by maturin in the workspace's target
# directory (release profile), so that the planner's artefacts of earlier
# builds are reused. A distribution of the package's former name `awe` (the
# same files) is removed first, so that one distribution owns awe/.
install_python_package() {
  step "Python package awe-altitude (maturin develop --release -m python/Cargo.toml)"
  if "$VENV/bin/python" -m pip show awe 2>/dev/null | grep -q '^Summary: Altitude control of buoyant airborne wind'; then
    "$VENV/bin/python" -m pip uninstall --quiet --yes awe
  fi
  PYO3_PYTHON="$VENV/bin/python" VIRTUAL_ENV="$VENV" PATH="$VENV/bin:$PATH" \
    "$VENV/bin/maturin" develop --release --quiet -m python/Cargo.toml
}

build_release() {
  step "Release build (cargo build --release --workspace)"
  cargo build --release --workspace
}

package_fmu() {
  if [ -x scripts/package-fmu ]; then
    step "FMU package (scripts/package-fmu)"
    scripts/package-fmu
  fi
}

# Debian's headless Chromium, which the test of report.html in a real
# browser runs (cli/tests/report_browser.rs): installed when missing, as
# root (CI runs as root); without it that test fails, it is never skipped.
ensure_chromium() {
  step "Chromium for the browser test of report.html"
  if command -v chromium >/dev/null 2>&1; then
    chromium --version
    return
  fi
  if [ "$(id -u)" -ne 0 ]; then
    echo "chromium is missing: install Debian's chromium (apt-get install -y chromium) as root" >&2
    return 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  chromium --version
}
