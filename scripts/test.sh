#!/usr/bin/env bash
# Installs the Debian packages, builds, and runs the whole test suite (CTest).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WHEELSET_BUILD_DIR:-$root/build}
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
ctest --test-dir "$build" --output-on-failure -j 2 --timeout 600
