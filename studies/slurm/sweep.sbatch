#!/bin/bash
# One sweep study on a Slurm cluster: `sbatch studies/slurm/sweep.sbatch STUDY.json [DB]`.
#
# Every task is an MPI rank of one `sweep run`: rank 0 expands and schedules the study and
# is the only process that opens the database; the other tasks are worker ranks, each
# running one run at a time with --threads-per-run threads (= --cpus-per-task). The study
# is done in about (its runs' work / workers), never sooner than its longest chain
# (`sweep run --dry-run` prints both).
#
# Time limit: --signal sends SIGTERM to every task 5 minutes before the limit; each worker
# checkpoints its run and sends the checkpoint to rank 0, which stores it and exits 130.
# Submit the same script again (or use --requeue) and the study resumes from there: runs
# done are never run again, runs in flight go on from their checkpoints.
#
#SBATCH --job-name=sweep
#SBATCH --nodes=4                  # machines
#SBATCH --ntasks-per-node=8        # MPI ranks per machine (rank 0 takes one task)
#SBATCH --cpus-per-task=4          # threads per run (--threads-per-run below)
#SBATCH --time=24:00:00
#SBATCH --signal=TERM@300          # SIGTERM to all tasks 300 s before the limit
#SBATCH --output=sweep-%j.out

set -euo pipefail
study=${1:?usage: sbatch sweep.sbatch STUDY.json [DATABASE]}
db=${2:-results/sweep.db}
sweep=${SWEEP:-build/sweep}

# Rank 0 writes the database: put it on rank 0's node-local disk or on a file system with
# working POSIX locks (SQLite, WAL). `sweep status --db "$db"` reads it while the job runs.
# srun starts the ranks through PMIx (Open MPI from Debian); where srun lacks PMIx, use
#   mpirun --mca odls_base_sigkill_timeout 120 "$sweep" run ...
# with `#SBATCH --signal=B:TERM@300` and a `trap 'kill -TERM $pid' TERM` around it instead.
srun --mpi=pmix --kill-on-bad-exit=1 "$sweep" run "$study" --db "$db" \
  --threads-per-run "${SLURM_CPUS_PER_TASK:-1}"
