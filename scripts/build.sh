#!/usr/bin/env bash
# Configures and builds the project (Release, Ninja) into build/ (or $WHEELSET_BUILD_DIR).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WHEELSET_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "${WHEELSET_JOBS:-2}"
