#!/usr/bin/env bash
# Runs a libFuzzer target for a fixed number of inputs, seeded, over a committed corpus; what it
# finds is written to a scratch directory (a crash also to the current one, as crash-*).
# Usage: run_fuzzer.sh FUZZER CORPUS RUNS [libFuzzer flags]
set -euo pipefail
fuzzer="$1" corpus="$2" runs="$3"
shift 3
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
"$fuzzer" -runs="$runs" -seed=1 -max_len=65536 -timeout=30 -rss_limit_mb=2048 \
  -print_final_stats=1 "$@" "$scratch" "$corpus"
