#!/usr/bin/env bash
# The main job: installs the Debian packages, builds, starts wheelset-server on loopback with a
# fresh store, and runs through it (the `wheelset` program with --server) on the embedded
# reference data, writing to out/: the wheelset's natural frequencies and receptances, the track
# receptances, the vertical FRFs and response spectra at 71.4 km/h, the contact forces Q1(t),
# Q2(t), the drive's stationary regimes and stability, its forced response at the adhesion limit
# (time domain and linearised), and the reference design optimisation (k_y, coupling damping,
# crown position) with live progress, printing the optimum next to the reference design with
# both RMS values; then the plots (out/plots/*.png, the Python client) and stops the server.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WHEELSET_BUILD_DIR:-$root/build}
out=${WHEELSET_OUT_DIR:-$root/out}
"$root/scripts/install_deps.sh"
"$root/scripts/build.sh"
mkdir -p "$out"
# shellcheck source=server_lib.sh
. "$root/scripts/server_lib.sh"
start_server "$build" "$out/server"
cli="$build/clients/cli/wheelset"
s=(--server "$WHEELSET_SERVER")
"$cli" modes "${s[@]}"
"$cli" modes "${s[@]}" --json > "$out/modes.json"
"$cli" receptance "${s[@]}" --model torsion --method modal --out "$out/receptance_torsion.csv"
"$cli" receptance "${s[@]}" --model bending --method modal --out "$out/receptance_bending.csv"
"$cli" track "${s[@]}" --out-dir "$out"
"$cli" frf "${s[@]}" --out-dir "$out"
"$cli" spectra "${s[@]}" --out-dir "$out"
"$cli" forces "${s[@]}" --duration 30 --out-dir "$out"
"$cli" stationary "${s[@]}" --out-dir "$out"
"$cli" stability "${s[@]}" --creepage-ratio 1
"$cli" forced "${s[@]}" --method both --duration 30 --out-dir "$out"
"$cli" optimise "${s[@]}" --out "$out/optimise.json"
PYTHONPATH="$build/proto/python" WHEELSET_PROTO_PYTHON="$build/proto/python" \
  /usr/bin/python3 "$root/clients/python/wheelset_plots.py" --server "$WHEELSET_SERVER" --out-dir "$out/plots" --all
stop_server
echo "main job: results in $out, plots in $out/plots"
