#!/usr/bin/env bash
# make test-slurm: runs a sweep as a Slurm job array (scripts/sweep.sbatch, one cell per
# task, sbatch --wait) on the one-node Slurm of scripts/slurm-local.sh, merges it with
# `biped sweep --collect`, runs the same sweep locally and checks the two tables are
# byte-identical. Starts Slurm if it is not running (and stops it again afterwards).
# Usage: scripts/test-slurm.sh [SWEEP.yaml] (default models/sweeps/paper_alpha_gamma.yaml)
set -euo pipefail
cd "$(dirname "$0")/.."
SPEC=${1:-models/sweeps/paper_alpha_gamma.yaml}
OUT=${BIPED_SLURM_OUT:-build/test-slurm}
BIPED=${BIPED:-build/biped}
[ -x "$BIPED" ] || { echo "test-slurm: $BIPED not built (make build)" >&2; exit 1; }
eval "$(scripts/slurm-local.sh env)"
if ! scripts/slurm-local.sh status; then
  scripts/slurm-local.sh start
  trap 'scripts/slurm-local.sh stop' EXIT
fi
rm -rf "$OUT"
mkdir -p "$OUT"
N=$("$BIPED" sweep "$SPEC" --count)
start=$(date +%s%N)
# --wait: returns when every task has ended, non-zero if any failed.
sbatch --wait --quiet --chdir="$PWD" --array=0-$((N - 1)) --output="$OUT/slurm-%A_%a.out" \
  scripts/sweep.sbatch "$SPEC" "$OUT/array"
array_ms=$(( ($(date +%s%N) - start) / 1000000 ))
"$BIPED" sweep --collect "$OUT/array" >/dev/null
start=$(date +%s%N)
"$BIPED" sweep "$SPEC" --out "$OUT/local" >/dev/null
local_ms=$(( ($(date +%s%N) - start) / 1000000 ))
for f in results.csv results.md; do
  if ! cmp -s "$OUT/local/$f" "$OUT/array/$f"; then
    echo "test-slurm: $f differs between the job array and the local run:" >&2
    diff "$OUT/local/$f" "$OUT/array/$f" >&2 || true
    exit 1
  fi
done
echo "test-slurm: $N cells as a Slurm job array in $((array_ms / 1000)).$((array_ms % 1000 / 100)) s" \
  "(local run $((local_ms / 1000)).$((local_ms % 1000 / 100)) s); results.csv and results.md byte-identical"
