#!/bin/bash
# Slurm job of the seed's full-size channel on N nodes: the bed packed at 1 rank (minutes), the
# 400 s coupled flow on every core of the job. Submit from the repository root:
#   sbatch --nodes=4 --ntasks-per-node=16 cases/seed_channel/seed_channel.slurm
# The projected wall time for a core count: cases/seed_channel/project_cost.py.
#SBATCH --job-name=movbed-seed
#SBATCH --time=7-00:00:00
#SBATCH --exclusive
#SBATCH --output=seed_channel_%j.log
set -euo pipefail
# module load openmpi hdf5 hypre   # as your cluster names them; movbed built with scripts/build.sh
root=${SLURM_SUBMIT_DIR:-$PWD}
out=${OUT:-$root/build/cases/seed_channel}
export NP=$SLURM_NTASKS LAUNCH="srun --ntasks=$SLURM_NTASKS"
# fluid fields every 10 s of flow (133,200 DEM steps of 75 us, a multiple of 'every')
export FLOW_VARS="-var field_every 133200"
"$root/cases/seed_channel/run.sh" "$out"
