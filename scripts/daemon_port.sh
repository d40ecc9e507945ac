# shellcheck shell=bash
# Sourced by scripts that start grainstormd with --port 0. daemon_port FILE waits up to 10 s for
# the daemon's "grainstormd listening on ADDR:PORT" line in FILE (its stdout) and prints PORT.
daemon_port() {
  local port=""
  for _ in $(seq 100); do
    port="$(sed -n 's/^grainstormd listening on .*:\([0-9]*\)$/\1/p' "$1")"
    if [ -n "$port" ]; then
      echo "$port"
      return 0
    fi
    sleep 0.1
  done
  return 1
}
