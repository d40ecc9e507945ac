#!/usr/bin/env bash
# The whole service path on one machine: start grainstormd (embedded SQLite store under a scratch
# --data), submit a scene with the thin client and watch it stream to the end, stop the daemon with
# SIGTERM. Exits with the job's outcome. Usage: scripts/demo-server.sh [SCENE.json] (after a build).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/release
scene="${1:-scenes/demo.json}"
data="$(mktemp -d)"
"$bin/server/grainstormd" --port 0 --data "$data" --workers 1 >"$data/stdout" 2>"$data/daemon.log" &
daemon=$!
trap 'kill -TERM "$daemon" 2>/dev/null; wait "$daemon" || true; rm -rf "$data"' EXIT
source scripts/daemon_port.sh
port="$(daemon_port "$data/stdout")" || { cat "$data/daemon.log" >&2; exit 1; }
GRAINSTORM_SERVER="127.0.0.1:$port" "$bin/client/grainstorm" submit "$scene" --watch
