#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-only
# Example batch script: the paper-size campaign of paper II (doc/study.md) on a Slurm cluster.
# 35 jobs (A, B, C, D, A0 x 5 samples of 4000 beads) plus 10 short A cycles; each job is one LAMMPS
# process on RANKS MPI ranks, JOBS of them at once: ask for JOBS x RANKS tasks.
#   sbatch bench/cluster/study.slurm            (from the checkout; results in results/study/)
# Resubmit the same script after a time-out: every job continues from its last complete state.
#SBATCH --job-name=isopack-study
#SBATCH --nodes=2
#SBATCH --ntasks=40
#SBATCH --cpus-per-task=1
#SBATCH --time=48:00:00
#SBATCH --output=isopack-study-%j.out
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-$(dirname "$0")/../..}"

RANKS=${RANKS:-4}                        # ranks per sample: 4000 beads scale well to about 4-8 ranks
TASKS=${SLURM_NTASKS:-1}
if ! [[ "$RANKS" =~ ^[1-9][0-9]*$ ]]; then
  echo "study.slurm: RANKS must be a positive integer, got '$RANKS'" >&2
  exit 2
fi
if [ "$RANKS" -gt "$TASKS" ]; then      # never 0 samples at once: fewer ranks each instead
  echo "study.slurm: RANKS=$RANKS ranks per sample, but this allocation has $TASKS tasks: each sample runs on $TASKS rank(s)" >&2
  RANKS=$TASKS
fi
JOBS=$(( TASKS / RANKS ))                # samples at once, >= 1
# Each sample's LAMMPS inside the allocation (the runner appends the rank count). A plain `srun`
# cannot start an Open MPI built without Slurm's PMI (Debian's: "OMPI was not built with SLURM's PMI
# support"). LAUNCH=srun: `srun --mpi=pmix` (Slurm's PMIx plugin); LAUNCH=mpirun: the runner's own
# mpirun, which finds the allocation; LAUNCH=auto (default): srun where Slurm lists pmix, else
# mpirun. Both measured on Slurm 22.05 + Open MPI 4.1.4 (Debian 12). MPI_LAUNCHER overrides all.
LAUNCH=${LAUNCH:-auto}
if [ "$RANKS" -gt 1 ] && [ -z "${MPI_LAUNCHER:-}" ]; then
  case "$LAUNCH" in
    # (srun --mpi=list read whole: `| grep -q` can stop it with SIGPIPE, which pipefail reads as "no")
    auto) if [[ "$(srun --mpi=list 2>&1 || true)" == *pmix* ]]; then LAUNCH=srun; else LAUNCH=mpirun; fi ;;
    srun|mpirun) ;;
    *) echo "study.slurm: LAUNCH must be auto, srun or mpirun, got '$LAUNCH'" >&2; exit 2 ;;
  esac
  if [ "$LAUNCH" = srun ]; then export MPI_LAUNCHER="srun --mpi=pmix --exclusive --ntasks"; fi
fi
if [ "$RANKS" -gt 1 ]; then
  echo "study.slurm: $JOBS sample(s) at once on $RANKS ranks each, through ${MPI_LAUNCHER:-mpirun (the runner)}" >&2
fi

# build once (LAMMPS is cached under ~/.cache/isopack; see tools/setup.sh), then run the campaign
./isopack build
./isopack study --jobs "$JOBS" --ranks "$RANKS" --quiet "$@"
