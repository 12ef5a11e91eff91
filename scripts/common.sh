# Shared set-up steps for scripts/setup.sh and scripts/test.sh: a Python
# virtual environment with the test and example dependencies, the release
# build of the workspace, and the FMU package.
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
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r tests/requirements.txt -r grid/requirements.txt
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -e grid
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
