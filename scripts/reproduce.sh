#!/usr/bin/env bash
# Reruns the paper reproduction of docs/reproduction.md: the sweeps, the Eq. 3 fits, every figure
# in docs/figures and the claim table docs/figures/claims.md.
#
#   scripts/reproduce.sh            default resolution (2 seeds, 1e5 steps per run; ~15-25 min on 2 cores)
#   scripts/reproduce.sh --full     full resolution (5 seeds, 4e5 steps, finer grids; hours)
#   options: --out DIR (default out/reproduce), --figures DIR (default docs/figures), --jobs N,
#            --bin PATH (an existing grainstorm binary: skip the build)
set -euo pipefail
cd "$(dirname "$0")/.."

full=0
out=out/reproduce
figures=docs/figures
jobs="$(nproc)"
bin=""
while [ $# -gt 0 ]; do
  case "$1" in
    --full) full=1 ;;
    --out) out="$2"; shift ;;
    --figures) figures="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    --bin) bin="$2"; shift ;;
    *) echo "usage: $0 [--full] [--out DIR] [--figures DIR] [--jobs N] [--bin PATH]" >&2; exit 2 ;;
  esac
  shift
done

# The paper's beds: 288, 540 and 828 grains in 8 x 8 (layers = N / 62).
paper_layers=4.645,8.71,13.355
reference_qstar=50
if [ "$full" = 1 ]; then
  steps=1000000; warmup=200000; seeds=5; paper_steps=2000000; long_steps=10000000
  layers=1:20:1
  qstars=5,10,20,30,50,100,200,300,1000,10000
  erase_qstars=10,50,10000
else
  steps=100000; warmup=20000; seeds=2; paper_steps=300000; long_steps=1500000
  layers=1,2,3,4,6,8,10,12,14,17,20
  qstars=10,50,100,300,10000
  erase_qstars=50
fi

start=$(date +%s)
gs="$bin"
if [ -z "$gs" ]; then
  echo "== build (Release, client only)"
  cmake -S . -B build/reproduce -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRAINSTORM_BUILD_SERVER=OFF \
    -DGRAINSTORM_BUILD_BENCH=OFF >/dev/null
  cmake --build build/reproduce --target grainstorm -j "$jobs"
  gs=build/reproduce/client/grainstorm
fi

if ! /usr/bin/python3 -c "import matplotlib, numpy" 2>/dev/null; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get install -y -qq --no-install-recommends python3-matplotlib python3-numpy
fi

mkdir -p "$out"
timing="$out/timing.txt"
{
  echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (with local changes)')"
  echo "resolution $([ "$full" = 1 ] && echo full || echo default), jobs $jobs, $(nproc) cores"
  echo "build $(( $(date +%s) - start )) s"
} >"$timing"

# sweep NAME BASE_SCENE SEEDS [grainstorm sweep options...]
sweep() {
  local name="$1" scene="$2" n="$3"
  shift 3
  local t0
  t0=$(date +%s)
  echo "== sweep $name"
  rm -rf "${out:?}/$name"
  "$gs" sweep "$scene" --out "$out/$name" --seeds "$n" --jobs "$jobs" "$@"
  echo "sweep $name $(( $(date +%s) - t0 )) s" >>"$timing"
}

# C2 and Fig. 2a: the paper's three beds, longer, with time series and final snapshots.
sweep paper scenes/bed-540.json "$seeds" --layers "$paper_layers" --steps "$paper_steps" \
  --warmup "$warmup" --snapshots --series
# C1: one long run per bed, with removal (Q* = 50) and practically without it (Q* = 10000).
sweep long scenes/bed-540.json 1 --layers "$paper_layers" --qstar 50,10000 --steps "$long_steps" \
  --warmup "$warmup" --every 5000 --series
# C3-C6, Fig. 2b, 2c, 4: mean |Q|, profiles and levitation against L over a range of Q*.
sweep qmap scenes/bed-540.json "$seeds" --layers "$layers" --qstar "$qstars" --rule share \
  --steps "$steps" --warmup "$warmup"
sweep erase scenes/bed-540.json "$seeds" --layers "$layers" --qstar "$erase_qstars" --rule erase \
  --steps "$steps" --warmup "$warmup"
# C7 and C8 at the paper's depths.
sweep boxes scenes/bed-540.json "$seeds" --layers "$paper_layers" --box 8,11,13 \
  --steps "$steps" --warmup "$warmup"
sweep walls scenes/bed-540.json "$seeds" --layers "$paper_layers" --sides periodic,walls \
  --steps "$steps" --warmup "$warmup"

echo "== figures and claims"
plots=scripts/plots
/usr/bin/python3 "$plots/fig2a_snapshots.py" "$out/paper" "$figures"
/usr/bin/python3 "$plots/fig2b_charge.py" "$out/qmap" "$figures" "$out/erase"
for q in "$reference_qstar" 300; do /usr/bin/python3 "$plots/fig2c_profiles.py" "$out/qmap" "$figures" "$q"; done
/usr/bin/python3 "$plots/fig4_levitation.py" "$out/qmap" "$figures"
/usr/bin/python3 "$plots/fig_plateau.py" "$out/long" "$figures"
/usr/bin/python3 "$plots/fig_charge_height.py" "$out/paper" "$figures"
/usr/bin/python3 "$plots/fig_boxes.py" "$out/boxes" "$out/walls" "$figures"
/usr/bin/python3 "$plots/claims.py" "$out" "$figures"
for name in qmap erase; do cp "$out/$name/fits.json" "$figures/fits-$name.json"; done

echo "total $(( $(date +%s) - start )) s" >>"$timing"
cp "$timing" "$figures/timing.txt"
cat "$timing"
