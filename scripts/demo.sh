#!/usr/bin/env bash
# The main job on a fresh Debian machine: install packages, build, run the demo paper scene with
# streamed output. Usage: scripts/demo.sh [SCENE.json]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
build/release/client/grainstorm run "${1:-scenes/demo.json}" --out out/demo
