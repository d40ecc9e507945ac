#!/usr/bin/env bash
# grainstorm against LAMMPS and LIGGGHTS on the peers' vibrated bed (../shared/peers), the same
# physics in all three (spring-dashpot k = 2000 m g/d, e = 0.94, dt = t_c/20, skin 0.2 d, floor
# z = A sin(2 pi f t) with peak speed 2.7 sqrt(g d), lid at 60 d, the same initial state), run
# alternately REPEATS times on one thread each, then grainstorm alone at 100k grains on 1 and 2
# threads. Prints particle-steps per second, mean height and kinetic energy per grain, and ratios.
# Usage: bench/peers.sh   (after scripts/build.sh release; installs lammps/liggghts if missing)
# Environment: REPEATS (2), SIZES ("288 828 13248"), BIG (100000; 0 skips it), PEERS_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
peers="${PEERS_DIR:-$(cd .. && pwd)/shared/peers}"
bed=build/release/bench/peer_bed
work="$(mktemp -d)"
cp -r "$peers/data" "$work/" && chmod -R u+w "$work"
repeats="${REPEATS:-2}"
results="$work/results.txt"

steps_for() { case "$1" in 288) echo 100000;; 828) echo 40000;; 13248) echo 4000;; *) echo 1000;; esac; }
settle_for() { case "$1" in 13248) echo 4000;; 288|828) echo 20000;; *) echo 2000;; esac; }
edge_for() { case "$1" in 288|828) echo 8;; 13248) echo 32;; *) python3 -c "print(round(32*($1/13248)**0.5))";; esac; }

data_for() {
  local f="$work/data/bed_N$1.data"
  [ -f "$f" ] || python3 "$work/data/gen_data.py" "$1" "$(edge_for "$1")" >/dev/null
  echo "$f"
}

peer() {  # peer CODE N: "CODE N rate height ke" from the deck's timed runs
  local code="$1" n="$2" logs="$work/logs"
  PEERS_WORK="$work/peer" PEERS_LOGDIR="$logs" N="$n" NRUN="$(steps_for "$n")" \
    NSETTLE="$(settle_for "$n")" SKIN=0.2 ONLY="$code" "$peers/run_peers.sh" 2>/dev/null |
    while read -r label atoms rate; do
      python3 - "$logs/${label}_N${n}_skin0.2.log" "$label" "$atoms" "$rate" <<'PY'
import sys
rows, timed = [], 0
for line in open(sys.argv[1]):
    if line.startswith("TIMED_RUN"): timed = 1
    f = line.split()
    if timed and len(f) == 7 and f[0].isdigit():
        try: rows.append([float(x) for x in f])
        except ValueError: pass
z = sum(r[4] for r in rows) / max(1, len(rows)); ke = sum(r[3] for r in rows) / max(1, len(rows))
print(sys.argv[2], sys.argv[3], sys.argv[4], f"{z:.3f}", f"{ke:.3f}")
PY
    done
}

for n in ${SIZES:-288 828 13248}; do
  data="$(data_for "$n")"
  for r in $(seq "$repeats"); do
    echo "== N=$n repeat $r $(date +%T)" >&2
    peer lammps "$n" | tee -a "$results"
    "$bed" "$data" "$(settle_for "$n")" "$(steps_for "$n")" 1 2>/dev/null | tee -a "$results"
    peer liggghts "$n" | tee -a "$results"
  done
done

big="${BIG:-100000}"
if [ "$big" != 0 ]; then
  data="$(data_for "$big")"
  for r in $(seq "$repeats"); do
    for t in 1 2; do
      echo "== N=$big threads=$t repeat $r $(date +%T)" >&2
      "$bed" "$data" 200 1000 "$t" 2>/dev/null | sed "s/^grainstorm/grainstorm_t$t/" | tee -a "$results"
    done
  done
fi

python3 - "$results" <<'PY'
import collections, statistics, sys
by = collections.defaultdict(list)
for line in open(sys.argv[1]):
    code, n, rate, z, ke = line.split()
    by[(int(n), code)].append((float(rate), float(z), float(ke)))
print("\n| N | code | particle-steps/s (median) | mean height [d] | KE per grain [m g d] | grainstorm / code |")
print("|---|---|---|---|---|---|")
for n in sorted({k[0] for k in by}):
    gs = by.get((n, "grainstorm")) or by.get((n, "grainstorm_t1"))
    g = statistics.median(r for r, _, _ in gs)
    for code in ("grainstorm", "grainstorm_t1", "grainstorm_t2", "lammps", "liggghts"):
        if (n, code) not in by: continue
        rs = by[(n, code)]
        rate = statistics.median(r for r, _, _ in rs)
        zs = ", ".join(f"{z:.2f}" for _, z, _ in rs); ks = ", ".join(f"{k:.2f}" for _, _, k in rs)
        print(f"| {n} | {code} | {rate:.3g} | {zs} | {ks} | {g / rate:.2f} |")
PY
