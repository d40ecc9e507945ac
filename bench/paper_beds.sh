#!/usr/bin/env bash
# Runs the paper's three beds (scenes/bed-{288,540,828}.json) to completion on one thread and prints
# each summary's particle-steps per second; with PEERS=1 also runs LAMMPS on its similar
# spring-dashpot bed of 828 grains (../shared/peers/run_peers.sh) right after them.
# Usage: bench/paper_beds.sh   (after scripts/build.sh release)
set -euo pipefail
cd "$(dirname "$0")/.."
cli=build/release/client/grainstorm
out="$(mktemp -d)"
for n in 288 540 828; do
  "$cli" run "scenes/bed-$n.json" --out "$out/bed-$n" >/dev/null
  python3 - "$out/bed-$n/summary.json" "$n" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"grainstorm bed-{sys.argv[2]}: {s['steps']} steps in {s['wall_seconds']:.1f} s, "
      f"{s['particle_steps_per_second']:.3g} particle-steps/s, "
      f"mean |Q| {s['averages']['mean_abs_charge']['mean']:.2f} +- {s['averages']['mean_abs_charge']['stderr']:.2f}")
PY
done
if [ "${PEERS:-0}" = 1 ]; then
  peers="${PEERS_DIR:-../shared/peers}"
  N=828 NRUN="${NRUN:-100000}" ONLY=lammps "$peers/run_peers.sh"
fi
