#!/usr/bin/env bash
# Smoke test of a drive design for users' CI: starts wheelset-server on loopback with a fresh
# store, evaluates the design's linearised forced response at the adhesion limit through it
# (`wheelset forced --server`), fails when the traction-force RMS exceeds the limit, and stops
# the server. Builds nothing: run ./scripts/build.sh first (or set WHEELSET_BUILD_DIR).
#
# usage: ci_smoke.sh [--case FILE.json] [--pads rigid|elastic] [--max-traction-rms N] [--out-dir DIR]
#   --case FILE           the design as an analysis case (the "case" of any result; default the
#                         reference design at the adhesion limit)
#   --pads P              pad preset (default elastic, the reference study's)
#   --max-traction-rms N  limit on the traction-force RMS, N (default 1000)
#   --out-dir DIR         where the result (smoke.json) and the server's log go (default ci-smoke/)
# exit codes: 0 within the limit, 1 above it, 2 invalid input, 4 server unavailable.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WHEELSET_BUILD_DIR:-$root/build}
case_args=() pads=elastic limit=1000 out=ci-smoke
while [ $# -gt 0 ]; do
  case $1 in
    --case) case_args=(--case "$2"); shift 2 ;;
    --pads) pads=$2; shift 2 ;;
    --max-traction-rms) limit=$2; shift 2 ;;
    --out-dir) out=$2; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "ci_smoke.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
# shellcheck source=server_lib.sh
. "$root/scripts/server_lib.sh"
start_server "$build" "$out"
"$build/clients/cli/wheelset" forced --server "$WHEELSET_SERVER" --method linear --pads "$pads" "${case_args[@]}" \
  --out-dir "$out" --json > "$out/smoke.json"
stop_server
/usr/bin/python3 - "$out/smoke.json" "$pads" "$limit" <<'PY'
import json, math, sys
path, pads, limit = sys.argv[1], sys.argv[2], float(sys.argv[3])
rms = json.load(open(path))["presets"][pads]["linear"]["rms"]["traction_force"]
ok = math.isfinite(rms) and rms <= limit
print(f"traction-force RMS {rms:.1f} N {'<=' if ok else '>'} limit {limit:g} N: {'pass' if ok else 'FAIL'}")
sys.exit(0 if ok else 1)
PY
