#!/usr/bin/env bash
# Same physics as LAMMPS, judged on independent beds: grainstorm and LAMMPS each run the peers'
# vibrated bed (as bench/peers.sh does, one thread) from SEEDS initial states (the peers'
# gen_data.py with seeds 1..SEEDS), and the mean height and kinetic energy per grain are compared
# over the seeds. The standard error then comes from the spread between beds, which is what a
# user's repeat would see; the batch means of one run (bench/peers.sh) underestimate it, because
# a bed's height wanders on longer times than one run's batches.
# Prints a row per seed and code, then a table: mean +- standard error over the seeds, the
# seed-to-seed standard deviation, and whether the means agree within two combined errors.
# Usage: bench/peer_physics.sh   (after scripts/build.sh release; installs lammps if missing)
# Environment: SEEDS (8), SIZES ("288 828"), PEERS_DIR.
set -euo pipefail
source "$(dirname "$0")/peer_common.sh"
results="$work/physics.txt"

for n in ${SIZES:-288 828}; do
  for seed in $(seq "${SEEDS:-8}"); do
    echo "== N=$n seed $seed $(date +%T)" >&2
    # written where the decks read it, and read from there by grainstorm too
    python3 "$peers/data/gen_data.py" "$n" "$(edge_for "$n")" "$seed" >/dev/null
    peer lammps "$n" | tee -a "$results"
    "$bed" "$peers/data/bed_N$n.data" "$(settle_for "$n")" "$(steps_for "$n")" 1 2>/dev/null |
      tee -a "$results"
  done
done

python3 - "$results" <<'PY'
import collections, math, statistics, sys
by = collections.defaultdict(list)
for line in open(sys.argv[1]):
    code, n, _rate, z, ke, _ez, _eke = line.split()
    by[(int(n), code)].append((float(z), float(ke)))
def summary(xs):
    return statistics.mean(xs), statistics.stdev(xs) / math.sqrt(len(xs)), statistics.stdev(xs)
print("\n| N | code | seeds | mean height [d] (sd) | KE per grain [m g d] (sd) "
      "| height / KE agree with LAMMPS (2 sigma) |")
print("|---|---|---|---|---|---|")
for n in sorted({k[0] for k in by}):
    rows = {code: [summary([r[q] for r in by[(n, code)]]) for q in (0, 1)]
            for code in ("lammps", "grainstorm") if (n, code) in by}
    for code, (z, ke) in rows.items():
        verdict = ""
        if code == "grainstorm" and "lammps" in rows:
            verdict = " / ".join(
                "yes" if abs(a[0] - b[0]) <= 2 * math.hypot(a[1], b[1])
                else f"no ({a[0] - b[0]:+.3f} vs {2 * math.hypot(a[1], b[1]):.3f})"
                for a, b in zip((z, ke), rows["lammps"]))
        print(f"| {n} | {code} | {len(by[(n, code)])} | {z[0]:.3f} +- {z[1]:.3f} ({z[2]:.3f}) "
              f"| {ke[0]:.3f} +- {ke[1]:.3f} ({ke[2]:.3f}) | {verdict} |")
PY
