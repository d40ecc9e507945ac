#!/usr/bin/env bash
# The accuracy study of docs/accuracy.md, in one command: the paper beds of 288 and 540 grains
# over steps_per_contact 5..80 and stiffness 500..32000 (6 and 4 seeds), each run over the scene's
# simulated time (2e5 steps at the default dt: t = 411, averages after t = 103), then the table
# and the plot. About 10 minutes on 2 shared cores (the finest settings take 4x the default). Output in docs/accuracy/ (study-*.json, table.md,
# error_vs_time.png). Usage: scripts/accuracy_study.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
out=docs/accuracy
mkdir -p "$out"

if ! /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  echo "== installing python3-matplotlib (Debian)"
  if [ "$(id -u)" = 0 ]; then apt-get install -y --no-install-recommends python3-matplotlib
  else sudo apt-get install -y --no-install-recommends python3-matplotlib; fi
fi
[ -x "$build/client/grainstorm" ] || scripts/build.sh release

for spec in "bed-288 6" "bed-540 4"; do
  set -- $spec
  echo "== $1: $2 seeds"
  "$build/client/grainstorm" accuracy "scenes/$1.json" --seeds "$2" --json >"$out/study-$1.json"
done
# Debian's python3 (with its matplotlib), whatever python3 comes first on PATH
/usr/bin/python3 scripts/accuracy_plot.py "$out"/study-bed-288.json "$out"/study-bed-540.json \
  --table "$out/table.md" --plot "$out/error_vs_time.png"
echo "== wrote $out/table.md and $out/error_vs_time.png"
