#!/usr/bin/env bash
# Cost per particle-step against N on the peers' vibrated bed, one thread.
# Beds of the same depth, 13 layers (N grains in a box of edge 8 sqrt(N/828) d, from 288 to 100k
# grains), and the peers' own 288-grain bed (8 x 8 d, 4.6 layers: shallower, so fewer contacts
# per grain). Each same-depth bed is settled 4000 steps, so that all are in the same state (their
# mean height and kinetic energy per grain are printed), the peers' bed 20000 steps as in
# bench/peers.sh; then each is timed over 2 x 2000 steps, pinned to one core. ROUNDS rounds,
# the beds in turn, so that the host's swings fall on all of them alike.
# Prints particle-steps/s per round and median, and each bed's cost against the cheapest's.
# Usage: bench/scaling.sh   (after scripts/build.sh release; about 4 minutes)
# Environment: ROUNDS (3), SIZES (same-depth beds: "288 828 3312 13248 52992 100000").
set -euo pipefail
source "$(dirname "$0")/peer_common.sh"
rounds="${ROUNDS:-3}"
results="$work/scaling.txt"
deep="$work/deep" && mkdir -p "$deep" && cp "$work/data/gen_data.py" "$deep/"
pin=() && command -v taskset >/dev/null && pin=(taskset -c "$(($(nproc) - 1))")

beds=("peers-288 $work/data/bed_N288.data 8 20000")
for n in ${SIZES:-288 828 3312 13248 52992 100000}; do
  edge="$(python3 -c "print(f'{8 * ($n / 828) ** 0.5:.3g}')")"
  python3 "$deep/gen_data.py" "$n" "$edge" >/dev/null
  beds+=("same-depth $deep/bed_N$n.data $edge 4000")
done

for r in $(seq "$rounds"); do
  for b in "${beds[@]}"; do
    read -r label data edge settle <<<"$b"
    echo "== round $r $label $(basename "$data") $(date +%T)" >&2
    echo "$label $edge $("${pin[@]}" "$bed" "$data" "$settle" 2000 1 2>/dev/null)" | tee -a "$results"
  done
done

python3 - "$results" <<'PY'
import collections, statistics, sys
by = collections.defaultdict(list)
for line in open(sys.argv[1]):
    label, edge, _, n, rate, z, ke, _, _ = line.split()
    by[(label, int(n), edge)].append((float(rate), float(z), float(ke)))
median = {k: statistics.median(r[0] for r in v) for k, v in by.items()}
cheapest = max(median.values())
print("\n| bed | N | box [d] | particle-steps/s per round | median | mean height [d] "
      "| KE per grain [m g d] | cost / cheapest's |")
print("|---|---|---|---|---|---|---|---|")
for k in sorted(by, key=lambda k: (k[0] != "peers-288", k[1])):
    rs = by[k]
    print(f"| {k[0]} | {k[1]} | {k[2]} | " + ", ".join(f"{r[0]:.3g}" for r in rs)
          + f" | {median[k]:.3g} | {rs[0][1]:.2f} | {rs[0][2]:.2f} | {cheapest / median[k]:.2f} |")
same = [m for k, m in median.items() if k[0] == "same-depth"]
print(f"\nDearest against cheapest, beds of the same depth: {max(same) / min(same):.2f}x; "
      f"with the peers' 288-grain bed: {max(median.values()) / min(median.values()):.2f}x "
      "(within +-20 % of a common figure means at most 1.5x).")
PY
