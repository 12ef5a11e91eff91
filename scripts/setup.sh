#!/usr/bin/env bash
# One command from a fresh clone: installs what the project needs, builds it,
# packages the FMU and runs the main job, the full study on the embedded
# default record (results in out/study/).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
ensure_venv
build_release
# The FMUs before the package: the package ships them.
package_fmu
install_python_package
step "Study on the embedded default record (target/release/awe study --out out/study)"
target/release/awe study --out out/study "$@"
