#!/bin/bash
# Leave-one-log-out over the six DFKI logs: for each log, the procedure
# (calibration/dfki_procedure.sh) on the other five, then the left-out log scored once
# under both scorers beside their four parameter files (model_1.0, 1.1, 2.0, 3.0 as
# models/dfki_c1*.yaml); a row per log and the means.
# Usage: calibration/dfki_leave_one_out.sh [OUT=/tmp/dfki_loo]   (needs build/biped, python3)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
D=${DFKI:-$ROOT/../shared/data/dfki-double-pendulum}
OUT=${1:-/tmp/dfki_loo}
mkdir -p "$OUT"
RUNS=(143339 143524 143601 143704 143747 143906)
for held in "${RUNS[@]}"; do
  fit=()
  for r in "${RUNS[@]}"; do [ "$r" != "$held" ] && fit+=("$D/c1_sysid_20230629-$r.csv"); done
  dir="$OUT/heldout_$held"
  "$ROOT/calibration/dfki_procedure.sh" "${fit[@]}" "$dir" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  "$ROOT/calibration/dfki_score.sh" "$D/c1_sysid_20230629-$held.csv" "$dir/calibrated.yaml" "${fit[0]}" \
    "$dir/score" > "$dir/score.log" 2>&1
done
python3 "$ROOT/calibration/dfki_tables.py" loo "$OUT" "${RUNS[*]}"
