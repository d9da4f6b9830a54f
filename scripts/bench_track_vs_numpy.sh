#!/bin/sh
# Rail receptance on 1500 lines against its NumPy peer, in the same run (issue 10: >= 10x).
# Runs build/tests/bench_track (the C++ grid call, Google Benchmark, best of 5 repetitions) and
# ../shared/bench/numpy_track.py (the same closed form and lines, best of 5), then prints both
# and their ratio (wall clock, best of 5 on both sides). Usage: scripts/bench_track_vs_numpy.sh [BUILD_DIR]   (default: build)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-"$root/build"}
peer="$root/../shared/bench/numpy_track.py"
[ -x "$build/tests/bench_track" ] || { echo "no $build/tests/bench_track: build the tests first" >&2; exit 1; }
[ -f "$peer" ] || { echo "no NumPy peer at $peer" >&2; exit 1; }
# One after the other, so that both see about the same load on a shared machine.
cpp_us=$("$build/tests/bench_track" --benchmark_filter='BM_RailReceptance1500$' --benchmark_repetitions=5 \
  --benchmark_format=csv 2>/dev/null |
  awk -F, '$1 == "\"BM_RailReceptance1500\"" { if (min == "" || $3 < min) min = $3 } END { print min }')
numpy_us=$(/usr/bin/python3 "$peer" | awk '{ print $(NF-3) }')
echo "C++ rail receptance, 1500 lines: ${cpp_us} us (best of 5)"
echo "NumPy closed form, 1500 lines:   ${numpy_us} us (best of 5)"
awk -v c="$cpp_us" -v n="$numpy_us" 'BEGIN { printf "ratio NumPy / C++: %.1f\n", n / c }'
