# One way to run a fuzzyface server for a script, sourced by the scripts:
#
#   start_server PATTERN CMD...   # runs CMD in the background, waits up to
#                                 # 20 s for its first address matching
#                                 # PATTERN (a grep -o regex) in its output
#   stop_server                   # Ctrl-C to it, and wait
#
# start_server sets SERVER_PID and SERVER_URL and stops the server when the
# script exits, however it exits.
SERVER_PID=
SERVER_URL=
SERVER_LOG=$(mktemp)

stop_server() {
  if [ -n "$SERVER_PID" ]; then
    kill -INT "$SERVER_PID" 2>/dev/null || true
    wait "$SERVER_PID" 2>/dev/null || true
    SERVER_PID=
  fi
}

trap 'stop_server; rm -f "$SERVER_LOG"' EXIT

start_server() {
  local pattern=$1
  shift
  : > "$SERVER_LOG"
  "$@" > "$SERVER_LOG" 2>&1 &
  SERVER_PID=$!
  local _
  for _ in $(seq 200); do
    SERVER_URL=$(grep -o "$pattern" "$SERVER_LOG" | head -1 || true)
    [ -n "$SERVER_URL" ] && return 0
    kill -0 "$SERVER_PID" 2>/dev/null || break
    sleep 0.1
  done
  echo "error: the server did not start ($*):" >&2
  cat "$SERVER_LOG" >&2
  exit 1
}
