#!/usr/bin/env bash
# The main job on a fresh Debian machine: install packages, build, then the whole service path:
# start grainstormd (embedded SQLite store), submit the demo paper scene and watch its frames
# stream to the end (scripts/demo-server.sh). Usage: scripts/demo.sh [SCENE.json]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
scripts/demo-server.sh "${1:-scenes/demo.json}"
