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
  step "Python environment (.venv, uv pip install)"
  if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
  fi
  # uv (from PyPI) installs the pinned requirements in parallel: measured
  # 86 s into a fresh venv with a cold cache against pip's 492 s with a warm
  # one, on the same loaded machine. pip's find-links (local wheels) carry over.
  if [ ! -x "$VENV/bin/uv" ]; then
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check uv==0.13.15
  fi
  # The grid package's former distribution `awe-mosaik` (the same folder,
  # grid/) is removed first, so that one distribution, awe-grid, owns the
  # console scripts; so are its metadata in grid/src (which is on sys.path)
  # and the folders of its packages awe_mosaik and awe_helics when nothing
  # but compiled files is left in them.
  if "$VENV/bin/uv" pip show --quiet --python "$VENV/bin/python" awe-mosaik >/dev/null 2>&1; then
    "$VENV/bin/uv" pip uninstall --quiet --python "$VENV/bin/python" awe-mosaik
  fi
  rm -rf grid/src/awe_mosaik.egg-info
  local old
  for old in grid/src/awe_mosaik grid/src/awe_helics; do
    if [ -d "$old" ] && [ -z "$(find "$old" -name '*.py' -print -quit)" ]; then
      rm -rf "$old"
    fi
  done
  local links=()
  if [ -n "${PIP_FIND_LINKS:-}" ]; then
    links=(--find-links "$PIP_FIND_LINKS")
  fi
  "$VENV/bin/uv" pip install --quiet --python "$VENV/bin/python" "${links[@]}" \
    -r tests/requirements.txt -r grid/requirements.txt -r python/requirements.txt -r docs/requirements.txt \
    maturin==1.16.0 -e grid
  # pyo3's build script reads the interpreter from PYO3_PYTHON: the same one
  # for cargo and maturin, so that neither rebuilds pyo3 after the other.
  export PYO3_PYTHON="$VENV/bin/python"
  use_pyo3_config
}

# One pyo3 build configuration for cargo and maturin: maturin hands pyo3 a
# configuration file of its own (PYO3_CONFIG_FILE), and pyo3's build script
# runs again whenever that variable differs from the last build's, which
# rebuilt pyo3, numpy and the extension at each switch between `cargo
# build` and maturin (measured: 40 s in scripts/dist right after
# scripts/setup.sh). Both read this file instead (maturin keeps a
# PYO3_CONFIG_FILE it is given). Its content is what maturin writes for the
# package's abi3 build (the stable ABI of its oldest Python, python/Cargo.toml's
# abi3-py3N feature); the file is rewritten only when that changes, since
# pyo3 also reruns when the file is touched.
use_pyo3_config() {
  local file abi want
  file="$(cargo_target_dir)/pyo3-build-config.txt"
  abi="$(grep -o 'abi3-py3[0-9]*' "$ROOT/python/Cargo.toml" | head -n 1)"
  abi="3.${abi#abi3-py3}"
  want="implementation=CPython
version=$abi
target_abi=CPython-abi3-$abi
shared=true
build_flags=
suppress_build_script_link_lines=false"
  if [ ! -f "$file" ] || [ "$(cat "$file")" != "$want" ]; then
    mkdir -p "$(dirname "$file")"
    printf '%s\n' "$want" > "$file"
  fi
  export PYO3_CONFIG_FILE="$file"
}

# The Python package (distribution awe-altitude, import name awe; python/,
# PyO3 abi3 extension) into .venv, built by maturin in the workspace's target
# directory (release profile), so that the planner's artefacts of earlier
# builds are reused. A distribution of the package's former name `awe` (the
# same files) is removed first, so that one distribution owns awe/.
install_python_package() {
  use_pyo3_config
  stage_fmus
  step "Python package awe-altitude (maturin develop --release --uv -m python/Cargo.toml)"
  if "$VENV/bin/python" -m pip show awe 2>/dev/null | grep -q '^Summary: Altitude control of buoyant airborne wind'; then
    "$VENV/bin/python" -m pip uninstall --quiet --yes awe
  fi
  # --uv: the package's dependencies checked by uv (ensure_venv installs it),
  # not pip (measured on the loaded machine: a no-op develop in 4 s, 17 s with pip).
  PYO3_PYTHON="$VENV/bin/python" VIRTUAL_ENV="$VENV" PATH="$VENV/bin:$PATH" \
    "$VENV/bin/maturin" develop --release --quiet --uv -m python/Cargo.toml
}

# The FMUs of target/fmu/ copied into the package (python/awe/fmus/, ignored
# by git, shipped in the wheel by [tool.maturin] include), where awe.fmu.path()
# finds them: run after package_fmu, before a build of the package.
# FMU_DIR names another folder of FMUs (scripts/dist: the release FMUs).
stage_fmus() {
  local fmu from="${FMU_DIR:-target/fmu}"
  mkdir -p python/awe/fmus
  for fmu in AweTurbine.fmu AweTurbine-fmi3.fmu; do
    if [ ! -f "$from/$fmu" ]; then
      echo "$from/$fmu is missing: build the FMUs first (scripts/package-fmu)" >&2
      return 1
    fi
    cp "$from/$fmu" "python/awe/fmus/$fmu"
  done
}

# The package's wheel (abi3, the FMUs inside) into directory $1 (default
# target/wheels), by maturin build on the release profile; further arguments
# go to maturin (e.g. --zig --compatibility manylinux2014). Needs ensure_venv
# and the FMUs (package_fmu) first. Prints the wheel's path as its last line.
build_wheel() {
  local out="${1:-$ROOT/target/wheels}"
  shift || true
  use_pyo3_config
  stage_fmus
  step "Python wheel awe-altitude (maturin build --release -m python/Cargo.toml --out $out)"
  rm -f "$out"/awe_altitude-*.whl
  PYO3_PYTHON="$VENV/bin/python" PATH="$VENV/bin:$PATH" \
    "$VENV/bin/maturin" build --release --quiet -m python/Cargo.toml --out "$out" "$@" >&2
  ls "$out"/awe_altitude-*.whl
}

# The release build of the workspace. Every later build of scripts/test.sh
# and scripts/setup.sh reuses it: the FMU package packages its library
# (--prebuilt), and maturin (the Python package alone) and the tests (with
# their dev-dependencies) resolve the same features of every shared
# dependency (python/Cargo.toml's feature unification), so cargo compiles
# each of them once.
build_release() {
  step "Release build (cargo build --release --workspace $*)"
  cargo build --release --workspace "$@"
}

# Clippy as the compiler of the workspace's own crates, with -D warnings
# (scripts/test.sh): RUSTC_WORKSPACE_WRAPPER and CLIPPY_ARGS, exported, are
# what `cargo clippy` sets for the `cargo check` it runs; here every later
# build (the release build of all targets, maturin, nextest, the wheel test)
# compiles and lints in one pass, and a lint fails that build. A separate
# `cargo clippy` would check every dependency a second time in check mode
# (measured: 165 s of a loaded test run). Dependencies are built by plain
# rustc as always; clippy-driver compiles like rustc, with --cfg clippy and
# MIR optimizations off (LLVM optimizes as always), and its artefacts sit
# beside those of plain builds (another metadata hash), so a later plain
# `cargo build` rebuilds the workspace's crates, not their dependencies.
lint_while_building() {
  local driver
  driver="$(rustup which clippy-driver 2>/dev/null || command -v clippy-driver || true)"
  if [ -z "$driver" ]; then
    echo "clippy-driver is missing: rustup component add clippy" >&2
    return 1
  fi
  export RUSTC_WORKSPACE_WRAPPER="$driver"
  export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
}

package_fmu() {
  if [ -x scripts/package-fmu ]; then
    step "FMU package (scripts/package-fmu --prebuilt)"
    scripts/package-fmu --prebuilt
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

cargo_target_dir() { echo "${CARGO_TARGET_DIR:-$ROOT/target}"; }

# The cross-build tools of scripts/dist: zig (PyPI ziglang) and
# cargo-zigbuild (PyPI) into .venv, whose bin/ goes first on PATH, and the
# auditwheel-style checkers (scripts/artifacts.py). Needs ensure_venv.
ensure_cross_tools() {
  step "Cross-build tools (ziglang, cargo-zigbuild, auditwheel into .venv)"
  "$VENV/bin/uv" pip install --quiet --python "$VENV/bin/python" -r scripts/dist-requirements.txt
  export PATH="$VENV/bin:$PATH"
  "$VENV/bin/cargo-zigbuild" --version
}

# Cross-builds the FMU library for FMI 3 platform tuple $1 with cargo
# zigbuild (release profile; Linux targets against glibc 2.17) after adding
# the Rust target with rustup when it is missing; prints the library's path
# as its only output line. Fails with a message naming the platform when the
# target cannot be installed or built here.
cross_build_fmu() {
  local platform="$1" tuple rust file zig_target glibc
  read -r tuple rust file < <("$(cargo_target_dir)/release/awe-fmu-package" --list-platforms | awk -v p="$platform" '$1 == p')
  if [ -z "${rust:-}" ]; then
    echo "scripts/dist: unknown platform $platform" >&2
    return 1
  fi
  step "FMU library for $platform (cargo zigbuild --target $rust)" >&2
  if ! rustup target list --installed 2>/dev/null | grep -qx "$rust"; then
    if ! rustup target add "$rust" >&2; then
      echo "scripts/dist: $platform NOT BUILT: rustup cannot install the Rust target $rust here (no network to the Rust distribution server?)" >&2
      return 1
    fi
  fi
  zig_target="$rust"
  case "$rust" in
    *-linux-gnu)
      glibc="$("$VENV/bin/python" scripts/artifacts.py --glibc-baseline)"
      zig_target="$rust.$glibc"
      ;;
  esac
  if ! cargo zigbuild --release -p awe-fmu --lib --target "$zig_target" >&2; then
    echo "scripts/dist: $platform NOT BUILT: cargo zigbuild --target $zig_target failed (see above)" >&2
    return 1
  fi
  echo "$(cargo_target_dir)/$rust/release/$file"
}
