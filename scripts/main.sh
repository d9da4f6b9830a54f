#!/usr/bin/env bash
# Installs the Debian packages, builds, and runs the main job on the embedded reference data:
# the wheelset's natural frequencies and its torsion and bending receptances, written to out/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WHEELSET_BUILD_DIR:-$root/build}
out=${WHEELSET_OUT_DIR:-$root/out}
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
mkdir -p "$out"
cli="$build/clients/cli/wheelset"
"$cli" modes
"$cli" modes --json > "$out/modes.json"
"$cli" receptance --model torsion --method modal --out "$out/receptance_torsion.csv"
"$cli" receptance --model bending --method modal --out "$out/receptance_bending.csv"
echo "main job: results in $out"
