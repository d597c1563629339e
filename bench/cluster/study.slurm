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
if [ "$JOBS" -lt 1 ]; then
  echo "study.slurm: RANKS=$RANKS ranks per sample need at least $RANKS tasks; this allocation has $SLURM_NTASKS" >&2
  exit 2
fi
# each sample's LAMMPS inside the allocation (the runner appends the rank count). A plain `srun`
# cannot start an Open MPI built without Slurm's PMI (Debian's: "OMPI was not built with SLURM's PMI
# support"); srun's PMIx plugin can, where Slurm has it; otherwise the runner's own mpirun (within the
# allocation). MPI_LAUNCHER given to sbatch overrides.
if [ -z "${MPI_LAUNCHER:-}" ] && srun --mpi=list 2>&1 | grep -q pmix; then
  export MPI_LAUNCHER="srun --mpi=pmix --exclusive --ntasks"
fi

# build once (LAMMPS is cached under ~/.cache/isopack; see tools/setup.sh), then run the campaign
./isopack build
./isopack study --jobs "$JOBS" --ranks "$RANKS" --quiet "$@"
