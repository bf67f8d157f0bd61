#!/bin/bash
# The paper's Table 4 sweep (configs/sweep-table4.yaml: 10 variants of the full 12,500-particle
# model) on a Slurm cluster: one MPI rank per pipeline run, 2 cores per rank.
#
#   sbatch scripts/slurm/sweep.sbatch                 # from the repository's root
#   sbatch --export=ALL,SWEEP=configs/sweep-table4-reduced.yaml scripts/slurm/sweep.sbatch
#
# What to set for your cluster:
#   - OUT: an output folder on a filesystem every node sees (NFS, Lustre, GPFS). The ranks share
#     its stage cache (.stages/): stages that several runs need (the terrain, the source) are
#     computed once, under a lock file that every node reads; node-local scratch does not work.
#   - --ntasks: runs at once. Rank 0 runs the sweep's bookkeeping and one run itself, so 5 tasks
#     run the 10 variants in two waves (the best-fit variant of each group is one run, shared).
#   - --cpus-per-task: threads per run; passed on as --threads below. Slurm binds each task to
#     its cores and each run's threads stay inside them.
#   - the modules or paths that put Open MPI and the rockslide build on PATH.
# Rank 0 prints "sweep: k/10 variants" with an ETA to the job's output file and writes
# $OUT/<run_prefix>/table4.{md,csv,json}. If the job is killed (time limit, a node failure),
# submit it again: finished runs are in the cache and only the rest run.
#SBATCH --job-name=rockslide-table4
#SBATCH --ntasks=5
#SBATCH --cpus-per-task=2
#SBATCH --time=02:00:00
#SBATCH --output=rockslide-table4-%j.out
set -euo pipefail

SWEEP=${SWEEP:-configs/sweep-table4.yaml}
OUT=${OUT:-$PWD/outputs}
ROCKSLIDE=${ROCKSLIDE:-$PWD/build/rockslide}
THREADS=${SLURM_CPUS_PER_TASK:-1}

# Progress lines, not a live terminal line, in the job's output file.
export CI=true
# Open MPI's own launcher inside the allocation (it reads Slurm's node list); with a PMIx-enabled
# Slurm, `srun --mpi=pmix "$ROCKSLIDE" sweep ...` does the same.
mpirun -np "${SLURM_NTASKS}" --map-by "slot:PE=${THREADS}" --bind-to core \
  "$ROCKSLIDE" sweep "$SWEEP" --threads "$THREADS" --set "output_dir=$OUT"
