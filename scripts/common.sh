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
  stage_fmus
  step "Python package awe-altitude (maturin develop --release -m python/Cargo.toml)"
  if "$VENV/bin/python" -m pip show awe 2>/dev/null | grep -q '^Summary: Altitude control of buoyant airborne wind'; then
    "$VENV/bin/python" -m pip uninstall --quiet --yes awe
  fi
  PYO3_PYTHON="$VENV/bin/python" VIRTUAL_ENV="$VENV" PATH="$VENV/bin:$PATH" \
    "$VENV/bin/maturin" develop --release --quiet -m python/Cargo.toml
}

# The FMUs of target/fmu/ copied into the package (python/awe/fmus/, ignored
# by git, shipped in the wheel by [tool.maturin] include), where awe.fmu.path()
# finds them: run after package_fmu, before a build of the package.
stage_fmus() {
  local fmu
  mkdir -p python/awe/fmus
  for fmu in AweTurbine.fmu AweTurbine-fmi3.fmu; do
    if [ ! -f "target/fmu/$fmu" ]; then
      echo "target/fmu/$fmu is missing: build the FMUs first (scripts/package-fmu)" >&2
      return 1
    fi
    cp "target/fmu/$fmu" "python/awe/fmus/$fmu"
  done
}

# The package's wheel (abi3, the FMUs inside) into directory $1 (default
# target/wheels), by maturin build on the release profile; further arguments
# go to maturin (e.g. --zig --compatibility manylinux2014). Needs ensure_venv
# and the FMUs (package_fmu) first. Prints the wheel's path as its last line.
build_wheel() {
  local out="${1:-$ROOT/target/wheels}"
  shift || true
  stage_fmus
  step "Python wheel awe-altitude (maturin build --release -m python/Cargo.toml --out $out)"
  rm -f "$out"/awe_altitude-*.whl
  PYO3_PYTHON="$VENV/bin/python" PATH="$VENV/bin:$PATH" \
    "$VENV/bin/maturin" build --release --quiet -m python/Cargo.toml --out "$out" "$@" >&2
  ls "$out"/awe_altitude-*.whl
}

build_release() {
  step "Release build (cargo build --release --workspace)"
  cargo build --release --workspace
}

package_fmu() {
  if [ -x scripts/package-fmu ]; then
    step "FMU package (scripts/package-fmu)"
    scripts/package-fmu
    # The package's copies are the FMUs just built.
    stage_fmus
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
