#!/usr/bin/env bash
# Installs the Debian packages, builds, and runs the main job on the embedded reference data,
# writing to out/: the wheelset's natural frequencies and receptances, the track receptances,
# the vertical wheelset-track FRFs and response spectra for the reference roughness at 71.4 km/h,
# the synthesised contact forces Q1(t), Q2(t) (both pad presets), the drive's stationary regimes
# and stability, its forced response at the adhesion limit (time domain and linearised), and the
# reference design optimisation (k_y, coupling damping, crown position; optimum vs reference).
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
"$cli" track --out-dir "$out"
"$cli" frf --out-dir "$out"
"$cli" spectra --out-dir "$out"
"$cli" forces --duration 30 --out-dir "$out"
"$cli" stationary --out-dir "$out"
"$cli" stability --creepage-ratio 1
"$cli" forced --method both --duration 30 --out-dir "$out"
"$cli" optimise --out "$out/optimise.json"
echo "main job: results in $out"
