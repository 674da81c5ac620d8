#!/usr/bin/env bash
# One sweep cell per Slurm array task, then merge once all are done:
#   N=$(build/biped sweep models/sweeps/paper_alpha_gamma.yaml --count)
#   sbatch --array=0-$((N-1)) scripts/sweep.sbatch models/sweeps/paper_alpha_gamma.yaml out/sweep
#   build/biped sweep --collect out/sweep        # after the array has finished
# Each task writes only its own out/sweep/cells/cell_NNNN.json (atomically), so tasks
# need a shared filesystem but no coordination.
#SBATCH --job-name=biped-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
set -euo pipefail
SPEC=${1:?sweep file}
OUT=${2:?output directory}
exec build/biped sweep "$SPEC" --out "$OUT" --index "$SLURM_ARRAY_TASK_ID"
