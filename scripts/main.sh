#!/usr/bin/env bash
# The main job: installs the Debian packages, builds, starts wheelset-server on loopback with a
# fresh store, and runs through it (the `wheelset` program with --server) on the embedded
# reference data, writing to out/: the wheelset's natural frequencies and receptances, the track
# receptances, the vertical FRFs and response spectra at 71.4 km/h, the contact forces Q1(t),
# Q2(t), the drive's stationary regimes and stability, its forced response at the adhesion limit
# (time domain and linearised), the reference design optimisation (k_y, coupling damping, crown
# position) with live progress, printing the optimum next to the reference design with both RMS
# values, and the Pareto front of the traction RMS against the stability margin (pareto.csv,
# pareto.json), the converter-fed drive (the motor's torque-speed family, the Campbell diagram and
# the start-up at 1.4 C_n with anti-slip, on the wet rail at mu_s 0.30); then the plots
# (out/plots/*.png, drawn from those files by the Python client's --from-dir mode) and stops the
# server. Commands whose files are plotted run a second time with --json into out/<command>.json
# (the summary the plots' titles and reference lines read; the second run writes the same CSVs,
# same seed).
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
# with_json NAME ARGS...: the command as text on the terminal, then with --json into out/NAME.json
with_json() { local name=$1; shift; "$cli" "$@"; "$cli" "$@" --json > "$out/$name.json"; }
"$cli" modes "${s[@]}"
"$cli" modes "${s[@]}" --json > "$out/modes.json"
"$cli" receptance "${s[@]}" --model torsion --method modal --out "$out/receptance_torsion.csv"
"$cli" receptance "${s[@]}" --model bending --method modal --out "$out/receptance_bending.csv"
with_json track track "${s[@]}" --out-dir "$out"
with_json frf frf "${s[@]}" --out-dir "$out"
with_json spectra spectra "${s[@]}" --out-dir "$out"
with_json forces forces "${s[@]}" --duration 30 --out-dir "$out"
"$cli" stationary "${s[@]}" --out-dir "$out"
"$cli" stability "${s[@]}" --creepage-ratio 1
with_json forced forced "${s[@]}" --method both --duration 30 --out-dir "$out"
"$cli" optimise "${s[@]}" --out "$out/optimise.json"
# the trade-off of the traction RMS against the stability margin on the reference problem
# (pareto.csv, pareto.json; a server job like the others). Exit 3, a front that is not
# monotone, still writes every point (the plot marks the dominated ones): the job goes on.
rc=0; "$cli" pareto "${s[@]}" --out-dir "$out" || rc=$?
[ "$rc" -eq 0 ] || [ "$rc" -eq 3 ] || exit "$rc"
# the drive on a converter (under a second each): the motor's torque-speed family
# (motor_torque_speed.csv); the Campbell diagram (campbell.csv, campbell_crossings.csv) on the
# reference wet rail, the only rail where the first torsion mode oscillates along the traction
# characteristic; the start-up to 70 km/h there at 1.4 C_n, anti-slip on (start_up_history.csv,
# start_up_events.csv; a server job)
with_json motor motor "${s[@]}" --out-dir "$out"
with_json campbell campbell "${s[@]}" --condition wet --mu-s 0.30 --out-dir "$out"
with_json start_up start-up "${s[@]}" --condition wet --mu-s 0.30 --set control.start_torque_ratio=1.4 --out-dir "$out"
MPLBACKEND=Agg /usr/bin/python3 "$root/clients/python/wheelset_plots.py" --from-dir "$out" --out-dir "$out/plots"
stop_server
echo "main job: results in $out, plots in $out/plots"
