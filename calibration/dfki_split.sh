#!/bin/bash
# The DFKI procedure fitted on three logs and scored on the other three, both ways
# (143339 143524 143704 against 143601 143747 143906): each held-out log once under both
# scorers, beside their four parameter files (model_1.0, 1.1, 2.0, 3.0 as
# models/dfki_c1*.yaml), and the mean over the held-out logs.
# Usage: calibration/dfki_split.sh [OUT=/tmp/dfki_split]   (needs build/biped, python3)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
D=${DFKI:-$ROOT/../shared/data/dfki-double-pendulum}
OUT=${1:-/tmp/dfki_split}
mkdir -p "$OUT"
FIRST=(143339 143524 143704)
SECOND=(143601 143747 143906)
logs() { for r in "$@"; do echo "$D/c1_sysid_20230629-$r.csv"; done; }
for side in first second; do
  if [ $side = first ]; then fit=("${FIRST[@]}"); held=("${SECOND[@]}"); else fit=("${SECOND[@]}"); held=("${FIRST[@]}"); fi
  dir="$OUT/fit_$side"
  mapfile -t files < <(logs "${fit[@]}")
  "$ROOT/calibration/dfki_procedure.sh" "${files[@]}" "$dir" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  for h in "${held[@]}"; do
    "$ROOT/calibration/dfki_score.sh" "$D/c1_sysid_20230629-$h.csv" "$dir/calibrated.yaml" "${files[0]}" \
      "$dir/score_$h" > "$dir/score_$h.log" 2>&1
  done
done
python3 "$ROOT/calibration/dfki_tables.py" split "$OUT" "${FIRST[*]}" "${SECOND[*]}"
