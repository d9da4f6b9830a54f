#!/usr/bin/env bash
# Rewrites tests/regression/reference_figures.json from the current build: only after an
# intended change of results; commit the new baselines with the reason.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WHEELSET_BUILD_DIR:-$root/build}
"$root/scripts/build.sh"
/usr/bin/python3 "$root/tests/regression/check_figures.py" "$build/clients/cli/wheelset" --update
