#!/usr/bin/env bash
# Installs the Debian packages grainstorm builds and tests with (Debian bookworm). Safe to rerun.
# Usage: scripts/install-deps.sh [--build]
#   --build: only what builds the two programs (the image preset; the container's build stage).
set -euo pipefail
build=(cmake ninja-build g++ libboost-dev nlohmann-json3-dev libeigen3-dev libspdlog-dev
       libcli11-dev libsqlite3-dev libpq-dev pkgconf)
# The tests and benchmarks: clang and libclang-rt-dev (libFuzzer, the sanitizers' runtimes for
# clang) build the fuzzers; postgresql is the server the fleet tests start in a temporary
# directory; chromium opens the dashboard in the browser test and promtool (prometheus) checks
# /metrics; the Python client's tests run with pytest and pandas, in a venv for its pip install;
# python3-gsd, python3-vtk9 and python3-ase read the trajectories and snapshots back;
# python3-matplotlib draws the figures and plot_run.py's run plots. ParaView's Python
# (python3-paraview) conflicts with python3-vtk9 in Debian 12, so the ParaView tests run only where
# it is installed instead (docs/trajectories.md).
tests=(libgtest-dev libgmock-dev libbenchmark-dev clang libclang-rt-dev postgresql chromium
       prometheus python3-pytest python3-pandas python3-venv python3-matplotlib
       python3-gsd python3-vtk9 python3-ase)
packages=("${build[@]}")
[ "${1:-}" = "--build" ] || packages+=("${tests[@]}")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
