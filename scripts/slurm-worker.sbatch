#!/usr/bin/env bash
# A grainstormd worker on one Slurm node for the length of the allocation: it opens no port and
# takes jobs from the fleet's PostgreSQL queue (docs/server.md, Fleet). Untested: there is no Slurm
# on the machine this project is tested on.
#   sbatch --export=ALL,GRAINSTORM_STORE=postgresql://grainstorm@db.example/grainstorm \
#          scripts/slurm-worker.sbatch
#SBATCH --job-name=grainstorm-worker
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=16
#SBATCH --time=12:00:00
# Slurm sends SIGTERM this long before the end: running jobs are checkpointed and re-queued.
#SBATCH --signal=B:TERM@120
set -euo pipefail
: "${GRAINSTORM_STORE:?set GRAINSTORM_STORE to the fleet's postgresql:// URI}"
# Named for the allocation, so that a requeued allocation takes over what this one left running.
exec grainstormd --store "$GRAINSTORM_STORE" --no-listen \
  --workers "${SLURM_CPUS_PER_TASK:-1}" --name "slurm-${SLURM_JOB_ID}"
