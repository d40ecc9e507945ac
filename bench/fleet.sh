#!/usr/bin/env bash
# A fleet on one PostgreSQL database, measured (docs/server.md, Fleet): batch throughput with 1, 2
# and 3 daemons, the per-job overhead of PostgreSQL against SQLite, and the re-queue latency after
# kill -9 against the lease. Starts a throwaway cluster (scripts/pg-test-cluster.sh) and removes it.
# Usage: bench/fleet.sh   (after scripts/build.sh release)
set -euo pipefail
cd "$(dirname "$0")/.."
cluster="$(mktemp -d /tmp/grainstorm-pg-bench-XXXXXX)"
trap 'scripts/pg-test-cluster.sh stop "$cluster"' EXIT
# PostgreSQL's defaults (fsync, synchronous_commit on): each commit waits for the disk.
GRAINSTORM_PG_FSYNC=on scripts/pg-test-cluster.sh start "$cluster" >/dev/null
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
GRAINSTORM_TEST_PG_HOST="$cluster" build/release/bench/fleet
