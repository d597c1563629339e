#!/usr/bin/env bash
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
JOBS=$(( SLURM_NTASKS / RANKS ))         # samples at once
# each sample's LAMMPS under srun inside the allocation (the runner appends the rank count)
export MPI_LAUNCHER="srun --exclusive --ntasks"

# build once (LAMMPS is cached under ~/.cache/isopack; see tools/setup.sh), then run the campaign
./isopack build
./isopack study --jobs "$JOBS" --ranks "$RANKS" --quiet "$@"
