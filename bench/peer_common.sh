# Shared by bench/peers.sh and bench/peer_physics.sh (sourced): a writable copy of the peers'
# decks with thermo output every 1000 steps, the run lengths, the data files, and `peer CODE N`,
# which runs one peer deck and prints "CODE N rate height ke height_error ke_error".
set -euo pipefail
cd "$(dirname "$0")/.."
bed=build/release/bench/peer_bed
work="$(mktemp -d)"
cp -r "${PEERS_DIR:-$(cd .. && pwd)/shared/peers}" "$work/peers" && chmod -R u+w "$work"
peers="$work/peers"
sed -i 's/^thermo\( *\)10000$/thermo\11000/' "$peers/lammps/bed.in" "$peers/liggghts/bed.in"
grep -q '^thermo *1000$' "$peers/lammps/bed.in" "$peers/liggghts/bed.in"
cp -r "$peers/data" "$work/"

steps_for() { case "$1" in 288) echo 100000;; 828) echo 40000;; 13248) echo 4000;; *) echo 1000;; esac; }
settle_for() { case "$1" in 13248) echo 4000;; 288|828) echo 20000;; *) echo 4000;; esac; }
edge_for() { case "$1" in 288|828) echo 8;; 13248) echo 32;; *) python3 -c "print(round(32*($1/13248)**0.5))";; esac; }

data_for() {
  local f="$work/data/bed_N$1.data"
  [ -f "$f" ] || python3 "$work/data/gen_data.py" "$1" "$(edge_for "$1")" >/dev/null
  echo "$f"
}

peer() {  # peer CODE N: "CODE N rate height ke height_error ke_error" from the deck's timed runs
  local code="$1" n="$2" logs="$work/logs" only="$1" mpi2=0
  [ "$code" = lammps_np2 ] && only=none mpi2=1
  PEERS_WORK="$work/peer" PEERS_LOGDIR="$logs" N="$n" NRUN="$(steps_for "$n")" \
    NSETTLE="$(settle_for "$n")" SKIN=0.2 ONLY="$only" MPI2="$mpi2" "$peers/run_peers.sh" 2>/dev/null |
    while read -r label atoms rate; do
      python3 - "$logs/${label}_N${n}_skin0.2.log" "$label" "$atoms" "$rate" <<'PY'
import math, sys
rows, timed = [], 0
for line in open(sys.argv[1]):
    if line.startswith("TIMED_RUN"): timed = 1
    f = line.split()
    if timed and len(f) == 7 and f[0].isdigit():
        try: rows.append([float(x) for x in f])
        except ValueError: pass
# each run's first row is the step it starts at, which the previous run already printed
rows = [r for k, r in enumerate(rows) if k == 0 or r[0] != rows[k - 1][0]][1:]
def mean_error(xs, batches=8):  # as bench/peer_bed.cpp
    per = len(xs) // batches
    means = [sum(xs[b * per:(b + 1) * per]) / per for b in range(batches)] if per else []
    m = sum(xs) / max(1, len(xs))
    if len(means) < 2: return m, float("nan")
    mm = sum(means) / batches
    return m, math.sqrt(sum((x - mm) ** 2 for x in means) / (batches - 1) / batches)
z, ez = mean_error([r[4] for r in rows]); ke, eke = mean_error([r[3] for r in rows])
print(sys.argv[2], sys.argv[3], sys.argv[4], f"{z:.3f}", f"{ke:.3f}", f"{ez:.3f}", f"{eke:.3f}")
PY
    done
}

