#!/usr/bin/env bash
# Smoke test of a drive design for users' CI: starts wheelset-server on loopback with a fresh
# store (or uses a running one: --server), evaluates the design's linearised forced response at
# the adhesion limit through it (`wheelset forced --server`), fails when the traction-force RMS
# exceeds the limit, and stops the server it started. Builds nothing: run ./scripts/build.sh
# first (or set WHEELSET_BUILD_DIR; an installed `wheelset` on PATH serves with --server).
#
# usage: ci_smoke.sh [--case FILE.json] [--pads rigid|elastic] [--max-traction-rms N] [--out-dir DIR]
#                    [--server HOST:PORT [--tls-ca FILE] [--token-file FILE]]
#   --case FILE           the design as an analysis case (the "case" of any result; default the
#                         reference design at the adhesion limit)
#   --pads P              pad preset (default elastic, the reference study's)
#   --max-traction-rms N  limit on the traction-force RMS, N (default 1000)
#   --out-dir DIR         where the result (smoke.json) and the server's log go (default ci-smoke/)
#   --server ADDR         use the running wheelset-server at ADDR instead of starting one
#   --tls-ca FILE         with --server: connect over TLS, trusting the CA certificate(s) of FILE
#   --token-file FILE     with --server: the user's token (a submitter's), its first line
# exit codes: 0 within the limit, 1 above it, 2 invalid input, 4 server unavailable.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${WHEELSET_BUILD_DIR:-$root/build}
case_args=() pads=elastic limit=1000 out=ci-smoke server="" remote_args=()
while [ $# -gt 0 ]; do
  case $1 in
    --case) case_args=(--case "$2"); shift 2 ;;
    --pads) pads=$2; shift 2 ;;
    --max-traction-rms) limit=$2; shift 2 ;;
    --out-dir) out=$2; shift 2 ;;
    --server) server=$2; shift 2 ;;
    --tls-ca|--token-file) remote_args+=("$1" "$2"); shift 2 ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "ci_smoke.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [ -z "$server" ] && [ ${#remote_args[@]} -gt 0 ]; then
  echo "ci_smoke.sh: ${remote_args[0]} needs --server HOST:PORT (a server this script starts is plaintext on loopback)" >&2
  exit 2
fi
wheelset=$build/clients/cli/wheelset
# The build's wheelset, else (against a running server, an installed one say) the one on PATH.
if [ ! -x "$wheelset" ] && [ -n "$server" ] && command -v wheelset > /dev/null; then wheelset=$(command -v wheelset); fi
mkdir -p "$out"
if [ -z "$server" ]; then
  # shellcheck source=server_lib.sh
  . "$root/scripts/server_lib.sh"
  start_server "$build" "$out"
  server=$WHEELSET_SERVER
fi
"$wheelset" forced --server "$server" "${remote_args[@]}" --method linear --pads "$pads" "${case_args[@]}" \
  --out-dir "$out" --json > "$out/smoke.json"
if [ -n "${WHEELSET_SERVER_PID:-}" ]; then stop_server; fi
/usr/bin/python3 - "$out/smoke.json" "$pads" "$limit" <<'PY'
import json, math, sys
path, pads, limit = sys.argv[1], sys.argv[2], float(sys.argv[3])
rms = json.load(open(path))["presets"][pads]["linear"]["rms"]["traction_force"]
ok = math.isfinite(rms) and rms <= limit
print(f"traction-force RMS {rms:.1f} N {'<=' if ok else '>'} limit {limit:g} N: {'pass' if ok else 'FAIL'}")
sys.exit(0 if ok else 1)
PY
