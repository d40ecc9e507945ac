#!/usr/bin/env bash
# grainstorm against LAMMPS and LIGGGHTS on the peers' vibrated bed (../shared/peers), the same
# physics in all three (spring-dashpot k = 2000 m g/d, e = 0.94, dt = t_c/20, skin 0.2 d, floor
# z = A sin(2 pi f t) with peak speed 2.7 sqrt(g d), lid at 60 d, the same initial state), run
# alternately REPEATS times on one thread each (at 13248 grains also grainstorm on 2 threads and
# LAMMPS on 2 MPI ranks), then grainstorm alone at 100k grains on 1 and 2 threads. grainstorm's
# one- and two-thread beds run interleaved in one process, so their ratio is steady; LAMMPS's
# 2 ranks run right after its 1. Each code's two-core speed-up is printed repeat by repeat. Prints
# particle-steps per second, mean height and kinetic energy per grain with their standard errors
# (8 batch means of samples every 1000 steps; the decks run as given except that their thermo
# output comes every 1000 steps instead of 10000), and ratios. Around each two-core run it
# measures how long a cache line takes between the two CPUs (bench/handoff.cpp): the host moves
# the vCPUs between nearby cores and cores on different dies, and the speed-ups depend on which.
# Usage: bench/peers.sh   (after scripts/build.sh release; installs lammps/liggghts if missing)
# Environment: REPEATS (3), SIZES ("288 828 13248"), BIG (100000; 0 skips it), PEERS_DIR.
set -euo pipefail
source "$(dirname "$0")/peer_common.sh"
repeats="${REPEATS:-3}"
results="$work/results.txt"
handoffs="$work/handoffs.txt"
handoff() { echo "$1 $2 $(build/release/bench/handoff)" >>"$handoffs"; }  # N REPEAT

for n in ${SIZES:-288 828 13248}; do
  data="$(data_for "$n")"
  for r in $(seq "$repeats"); do
    echo "== N=$n repeat $r $(date +%T)" >&2
    if [ "$n" = 13248 ]; then handoff "$n" "$r"; fi
    peer lammps "$n" | tee -a "$results"
    # LAMMPS's 2 ranks right after its 1, so that both meet the same phase of the host
    if [ "$n" = 13248 ]; then peer lammps_np2 "$n" | tee -a "$results" && handoff "$n" "$r"; fi
    # at 13248 grains one and two threads interleaved (bench/peer_bed.cpp), for a steady ratio
    threads=1
    if [ "$n" = 13248 ]; then threads=1,2; fi
    "$bed" "$data" "$(settle_for "$n")" "$(steps_for "$n")" "$threads" 2>/dev/null |
      tee -a "$results"
    if [ "$n" = 13248 ]; then handoff "$n" "$r"; fi
    peer liggghts "$n" | tee -a "$results"
  done
done

big="${BIG:-100000}"
if [ "$big" != 0 ]; then
  data="$(data_for "$big")"
  for r in $(seq "$repeats"); do
    echo "== N=$big threads=1,2 repeat $r $(date +%T)" >&2
    handoff "$big" "$r"
    "$bed" "$data" "$(settle_for "$big")" 1000 1,2 2>/dev/null | tee -a "$results"
    handoff "$big" "$r"
  done
fi

touch "$handoffs"
python3 - "$results" "$handoffs" <<'PY'
import collections, math, statistics, sys
by = collections.defaultdict(list)
for line in open(sys.argv[1]):
    code, n, rate, z, ke, ez, eke = line.split()
    by[(int(n), code)].append((float(rate), float(z), float(ke), float(ez), float(eke)))
# (N, repeat): the handoff in ns before LAMMPS, after its 2 ranks and after grainstorm's beds at
# 13248 grains; before and after grainstorm's beds at 100k
handoff = collections.defaultdict(list)
for line in open(sys.argv[2]):
    n, r, ns = line.split()
    handoff[(int(n), int(r))].append(int(ns))
def placed(n, ratios, around):  # each repeat's ratio with the handoffs measured around its runs
    def one(r, x):
        h = handoff[(n, r)][around]
        return f"{x:.2f}x ({min(h)}-{max(h)} ns)" if h else f"{x:.2f}x"
    return ", ".join(one(r, x) for r, x in enumerate(ratios, 1))
def agree(a, b):  # the means of grainstorm's and the peer's first run, within 2 combined errors
    both = lambda k: (a[k] - b[k], 2 * math.hypot(a[k + 2], b[k + 2]))
    return " / ".join("yes" if abs(d) <= e else f"no ({d:+.2f} vs {e:.2f})"
                      for d, e in (both(1), both(2)))
print("\n| N | code | particle-steps/s (median) | mean height [d] | KE per grain [m g d] "
      "| grainstorm / code (2 cores: grainstorm_t2 / code) "
      "| height / KE agree with grainstorm's (2 sigma) |")
print("|---|---|---|---|---|---|---|")
for n in sorted({k[0] for k in by}):
    gs = by.get((n, "grainstorm")) or by.get((n, "grainstorm_t1"))
    g = statistics.median(r[0] for r in gs)
    g2 = statistics.median(r[0] for r in by.get((n, "grainstorm_t2"), [(float("nan"),)]))
    for code in ("grainstorm", "grainstorm_t1", "grainstorm_t2", "lammps", "liggghts",
                 "lammps_np2"):
        if (n, code) not in by: continue
        rs = by[(n, code)]
        rate = statistics.median(r[0] for r in rs)
        z = f"{rs[0][1]:.2f} +- {rs[0][3]:.2f}"
        ke = f"{rs[0][2]:.2f} +- {rs[0][4]:.2f}"
        verdict = agree(gs[0], rs[0]) if code in ("lammps", "liggghts", "lammps_np2") else ""
        ratio = (g2 if code == "lammps_np2" else g) / rate
        print(f"| {n} | {code} | {rate:.3g} | {z} | {ke} | {ratio:.2f} | {verdict} |")
def overhead(n, one, two):
    # What the second core costs: a step's time on two cores less half its time on one, in us.
    # A code that is faster on one core gets a smaller speed-up from the same cost.
    costs = [1e6 * (n / b[0] - n / (2 * a[0])) for a, b in zip(one, two)]
    step = statistics.median(1e6 * n / a[0] for a in one)
    return (f"; the second core costs {statistics.median(costs):.0f} us a step (median; "
            f"a step takes {step:.0f} us on one core)")
for n in sorted({k[0] for k in by}):
    t1, t2 = by.get((n, "grainstorm_t1")), by.get((n, "grainstorm_t2"))
    if t1 and t2:  # the same process's beds, repeat by repeat
        ratios = [b[0] / a[0] for a, b in zip(t1, t2)]
        print(f"\n{n} grains, grainstorm on 2 threads against 1 (interleaved), per repeat: "
              + placed(n, ratios, slice(-2, None)) + f"; median {statistics.median(ratios):.2f}x"
              + overhead(n, t1, t2))
    l1, l2 = by.get((n, "lammps")), by.get((n, "lammps_np2"))
    if l1 and l2:  # one run after the other, in the same repeat
        ratios = [b[0] / a[0] for a, b in zip(l1, l2)]
        print(f"{n} grains, LAMMPS on 2 ranks against 1 (run after run), per repeat: "
              + placed(n, ratios, slice(0, 2)) + f"; median {statistics.median(ratios):.2f}x"
              + overhead(n, l1, l2))
PY
