# Sourced by main.sh and ci_smoke.sh: start wheelset-server on a free loopback port with a fresh
# store, and stop it with SIGTERM (it drains and exits). Sets WHEELSET_SERVER=127.0.0.1:PORT.
# Usage: start_server BUILD_DIR WORK_DIR; ...; stop_server

start_server() {
  local build=$1 work=$2
  mkdir -p "$work"
  rm -f "$work/jobs.db" "$work/jobs.db-wal" "$work/jobs.db-shm"
  "$build/server/wheelset-server" --listen 127.0.0.1:0 --store "$work/jobs.db" 2> "$work/server.log" &
  WHEELSET_SERVER_PID=$!
  trap stop_server EXIT
  local port="" i
  for i in $(seq 1 100); do  # up to 10 s for the "listening" log line
    port=$(sed -n 's/.*"event":"listening".*"port":\([0-9]*\).*/\1/p' "$work/server.log" | head -n1)
    [ -n "$port" ] && break
    kill -0 "$WHEELSET_SERVER_PID" 2> /dev/null || { cat "$work/server.log" >&2; return 1; }
    sleep 0.1
  done
  [ -n "$port" ] || { echo "wheelset-server did not start (log: $work/server.log)" >&2; return 1; }
  WHEELSET_SERVER=127.0.0.1:$port
  echo "wheelset-server listening on $WHEELSET_SERVER (store $work/jobs.db, log $work/server.log)" >&2
}

stop_server() {
  if [ -n "${WHEELSET_SERVER_PID:-}" ] && kill -0 "$WHEELSET_SERVER_PID" 2> /dev/null; then
    kill -TERM "$WHEELSET_SERVER_PID"
    wait "$WHEELSET_SERVER_PID" || true
  fi
  WHEELSET_SERVER_PID=""
}
