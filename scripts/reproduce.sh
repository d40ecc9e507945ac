#!/usr/bin/env bash
# Reruns the paper reproduction of docs/reproduction.md: the sweeps, the Eq. 3 fits, every figure
# in docs/figures and the claim table docs/figures/claims.md.
#
#   scripts/reproduce.sh            default resolution (2 seeds, 11 depths, 8 fields; under 30 min on 2 cores)
#   scripts/reproduce.sh --full     3 seeds, 11 depths, 9 fields, a 1e6-step cap (1-2 h on 2 cores)
#   options: --out DIR (default out/reproduce), --figures DIR (default docs/figures), --jobs N,
#            --bin PATH (an existing grainstorm binary: skip the build),
#            --figures-only (redraw from the sweeps already in --out)
#
# Every run of the depth sweeps ends on its plateau of mean |Q| (run.until.plateau within 3 %, held
# while the run doubled) or at the step cap, and says which in runs.csv. The reference field Q*_ref, at which the paper's beds, the
# long runs, the box and wall comparisons and the erase and wait comparisons are run, is chosen from
# the depth sweep: the Q* whose mean |Q| peaks closest to the paper's 9 layers.
set -euo pipefail
cd "$(dirname "$0")/.."

full=0
out=out/reproduce
figures=docs/figures
jobs="$(nproc)"
bin=""
sweeps=1
while [ $# -gt 0 ]; do
  case "$1" in
    --full) full=1 ;;
    --out) out="$2"; shift ;;
    --figures) figures="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    --bin) bin="$2"; shift ;;
    --figures-only) sweeps=0 ;;
    *) echo "usage: $0 [--full] [--out DIR] [--figures DIR] [--jobs N] [--bin PATH] [--figures-only]" >&2; exit 2 ;;
  esac
  shift
done

# The paper's beds: 288, 540 and 828 grains in 8 x 8 (layers = N / 62).
paper_layers=4.645,8.71,13.355
tolerance=0.03
if [ "$full" = 1 ]; then
  seeds=3; cap=1000000; compare_cap=600000; long_steps=3000000
  layers=1,2,3,4,6,8,10,12,14,17,20
  qstars=10,50,100,150,200,300,500,1000,10000
  compare_layers=1,2,4,6,8,10,12,14,17,20
else
  seeds=2; cap=600000; compare_cap=300000; long_steps=1000000
  layers=1,2,3,4,6,8,10,12,14,17,20
  qstars=10,50,100,150,200,300,500,1000
  compare_layers=2,4,8,12,17
fi
plateau=(--until-plateau "$tolerance" --steps "$cap" --warmup 20000)
compare=(--until-plateau "$tolerance" --steps "$compare_cap" --warmup 20000)

start=$(date +%s)
plots=scripts/plots
if ! /usr/bin/python3 -c "import matplotlib, numpy" 2>/dev/null; then
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get install -y -qq --no-install-recommends python3-matplotlib python3-numpy
fi

if [ "$sweeps" = 1 ]; then
  gs="$bin"
  if [ -z "$gs" ]; then
    echo "== build (Release, client only)"
    cmake -S . -B build/reproduce -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRAINSTORM_BUILD_SERVER=OFF \
      -DGRAINSTORM_BUILD_BENCH=OFF >/dev/null
    cmake --build build/reproduce --target grainstorm -j "$jobs"
    gs=build/reproduce/client/grainstorm
  fi
  mkdir -p "$out"
  timing="$out/timing.txt"
  {
    echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (with local changes)')"
    echo "resolution $([ "$full" = 1 ] && echo full || echo default), jobs $jobs, $(nproc) cores"
    echo "build $(( $(date +%s) - start )) s"
  } >"$timing"

  # sweep NAME [grainstorm sweep options...]: the base scene is the paper's 540-grain bed.
  sweep() {
    local name="$1" t0
    shift
    t0=$(date +%s)
    echo "== sweep $name"
    rm -rf "${out:?}/$name"
    "$gs" sweep scenes/bed-540.json --out "$out/$name" --jobs "$jobs" "$@"
    echo "sweep $name $(( $(date +%s) - t0 )) s" >>"$timing"
  }

  # C3-C6, Fig. 2b, 2c, 4 and the map: mean |Q|, profiles and levitation against L and Q*.
  sweep qmap --layers "$layers" --qstar "$qstars" --rule share --seeds "$seeds" "${plateau[@]}"
  qref=$(/usr/bin/python3 "$plots/reference_qstar.py" "$out/qmap")
  echo "Q*_ref = $qref" | tee -a "$timing"
  # C2 and Fig. 2a: the paper's three beds, with time series and final snapshots.
  sweep paper --layers "$paper_layers" --qstar "$qref" --seeds "$seeds" "${plateau[@]}" \
    --snapshots --series
  # C1: one long run per bed at Q*_ref and without removal (Q* = 10000), fixed length.
  sweep long --layers "$paper_layers" --qstar "$qref",10000 --seeds 1 --steps "$long_steps" \
    --warmup 20000 --every 5000 --series
  # What the model's choices do: the erase rule, and re-entry that waits for a free floor spot.
  sweep erase --layers "$compare_layers" --qstar "$qref" --rule erase --seeds "$seeds" \
    "${compare[@]}"
  sweep wait --layers "$compare_layers" --qstar 50,"$qref" --reentry wait --seeds "$seeds" \
    "${compare[@]}"
  # C7 and C8 at the paper's depths.
  sweep boxes --layers "$paper_layers" --qstar "$qref" --box 8,11,13 --seeds "$seeds" "${compare[@]}"
  sweep walls --layers "$paper_layers" --qstar "$qref" --sides periodic,walls --seeds "$seeds" \
    "${compare[@]}"
fi

echo "== figures and claims"
qref=$(/usr/bin/python3 "$plots/reference_qstar.py" "$out/qmap")
/usr/bin/python3 "$plots/fig_qmap.py" "$out/qmap" "$figures"
/usr/bin/python3 "$plots/fig2a_snapshots.py" "$out/paper" "$figures"
/usr/bin/python3 "$plots/fig2b_charge.py" "$out/qmap" "$figures" "$out/erase" "$out/wait"
/usr/bin/python3 "$plots/fig2c_profiles.py" "$out/qmap" "$figures" "$qref"
/usr/bin/python3 "$plots/fig4_levitation.py" "$out/qmap" "$figures"
/usr/bin/python3 "$plots/fig_plateau.py" "$out/long" "$figures"
/usr/bin/python3 "$plots/fig_charge_height.py" "$out/paper" "$figures"
/usr/bin/python3 "$plots/fig_boxes.py" "$out/boxes" "$out/walls" "$figures"
/usr/bin/python3 "$plots/claims.py" "$out" "$figures"
for name in qmap erase wait; do cp "$out/$name/fits.json" "$figures/fits-$name.json"; done

[ "$sweeps" = 1 ] && echo "total $(( $(date +%s) - start )) s" >>"$out/timing.txt"
cat "$out/timing.txt" 2>/dev/null || true
