#!/usr/bin/env bash
# What an ensemble gains from a second core, through the daemon: JOBS realizations (seeds 1..JOBS)
# of the paper's bed (scenes/bed-828.json, all its effects) at each size in SIZES, run by a fresh
# grainstormd four ways, in turn, ROUNDS times:
#   workers1  one worker, each job on one thread (the baseline);
#   workers2  two workers, each job on one thread: jobs in parallel;
#   threads2  one worker, each job on two threads (`run.threads`): space split in two;
#   both2     two workers, each job on two threads: four threads on a 2-core machine.
# Prints the ensemble's particle-steps per second (all jobs' grain-steps over the wall time from
# the first submission to the last job's end) and each way's ratio to workers1 in the same round.
# Usage: bench/ensemble.sh   (after scripts/build.sh release)
# Environment: SIZES ("828 13248"), JOBS (4), ROUNDS (3).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
source "$root/scripts/daemon_port.sh"
daemon="$root/build/release/server/grainstormd"
client="$root/build/release/client/grainstorm"
for bin in "$daemon" "$client"; do
  [ -x "$bin" ] || { echo "missing $bin: run scripts/build.sh release" >&2; exit 1; }
done
jobs="${JOBS:-4}"
rounds="${ROUNDS:-3}"
work="$(mktemp -d)"
trap 'kill "$(cat "$work/pid" 2>/dev/null)" 2>/dev/null || true; rm -rf "$work"' EXIT

# The paper's 828-grain bed, widened at the same depth (13.4 layers) to N grains, run for about
# 2.5e7 grain-steps per job; one scene file per seed and thread count.
make_scenes() {
  local n="$1" threads="$2"
  python3 - "$root/scenes/bed-828.json" "$work" "$n" "$threads" "$jobs" <<'PY'
import json, math, sys
base, work, n, threads, jobs = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
for seed in range(1, jobs + 1):
    s = json.load(open(base))
    edge = 8 * math.sqrt(n / 828)
    s["box"]["x"] = s["box"]["y"] = round(edge, 6)
    s["grains"]["count"] = n
    s["seed"] = seed
    steps = max(1000, round(2.5e7 / n / 1000) * 1000)
    s["run"].update({"steps": steps, "warmup_steps": 0, "threads": threads})
    s["output"]["every"] = steps // 10
    json.dump(s, open(f"{work}/n{n}-t{threads}-s{seed}.json", "w"))
PY
}

# Runs the ensemble on a fresh daemon; prints its particle-steps per second.
ensemble() {
  local n="$1" workers="$2" threads="$3" label="$4"
  rm -rf "$work/data"
  "$daemon" --port 0 --workers "$workers" --data "$work/data" --log-level warn >"$work/out" &
  echo $! >"$work/pid"
  local port
  port="$(daemon_port "$work/out")" || { echo "grainstormd did not start" >&2; exit 1; }
  export GRAINSTORM_SERVER="127.0.0.1:$port"
  local start end steps
  start="$(date +%s.%N)"
  for seed in $(seq "$jobs"); do
    "$client" submit "$work/n$n-t$threads-s$seed.json" --id "$label-$seed" >/dev/null
  done
  for seed in $(seq "$jobs"); do "$client" watch "$label-$seed" >/dev/null; done
  end="$(date +%s.%N)"
  steps="$("$client" result "$label-1" --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["summary"]["steps"])')"
  kill "$(cat "$work/pid")"
  wait "$(cat "$work/pid")" 2>/dev/null || true
  python3 -c "print(f'{$jobs * $n * $steps / ($end - $start):.4g}')"
}

results="$work/results.txt"
for n in ${SIZES:-828 13248}; do
  make_scenes "$n" 1
  make_scenes "$n" 2
  for r in $(seq "$rounds"); do
    echo "== N=$n round $r $(date +%T)" >&2
    base="$(ensemble "$n" 1 1 workers1)"
    jobs_rate="$(ensemble "$n" 2 1 workers2)"
    threads_rate="$(ensemble "$n" 1 2 threads2)"
    both_rate="$(ensemble "$n" 2 2 both2)"
    echo "$n $base $jobs_rate $threads_rate $both_rate" | tee -a "$results" >&2
  done
done

python3 - "$results" "$jobs" <<'PY'
import collections, statistics, sys
by = collections.defaultdict(list)
for line in open(sys.argv[1]):
    n, *rates = line.split()
    by[int(n)].append([float(r) for r in rates])
print(f"\n{sys.argv[2]} jobs of the paper's bed, particle-steps/s of the whole ensemble "
      "(median over rounds; ratios to workers1 per round, then their median)")
print("| N | workers1 (1 worker, 1 thread a job) | workers2 (2 workers) "
      "| threads2 (1 worker, 2 threads a job) | both2 (2 workers, 2 threads a job) |")
print("|---|---|---|---|---|")
for n, rows in sorted(by.items()):
    cells = [f"{statistics.median(r[0] for r in rows):.3g}"]
    for k in (1, 2, 3):
        ratios = [r[k] / r[0] for r in rows]
        cells.append(f"{statistics.median(r[k] for r in rows):.3g} "
                     f"({', '.join(f'{x:.2f}' for x in ratios)}; median {statistics.median(ratios):.2f}x)")
    print(f"| {n} | " + " | ".join(cells) + " |")
PY
