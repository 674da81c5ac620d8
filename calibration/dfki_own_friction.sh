#!/bin/bash
# An in-sample reference for the leave-one-log-out (dfki_leave_one_out.sh): each fold's
# model with its friction refitted on the left-out log itself (the links as the fold
# fitted them, the fold's window and filter), then that log scored as before. It is what
# knowing each run's own friction would buy: not held out, and not a bound (the refit is
# by equation error, not by either scorer).
# Usage: calibration/dfki_own_friction.sh LOO_OUT [OUT=/tmp/dfki_own_friction]   (needs build/biped, python3)
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 LOO_OUT [OUT]" >&2; exit 2; }
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
D=${DFKI:-$ROOT/../shared/data/dfki-double-pendulum}
LOO=$1
OUT=${2:-/tmp/dfki_own_friction}
RUNS=(143339 143524 143601 143704 143747 143906)
for r in "${RUNS[@]}"; do
  fold="$LOO/heldout_$r"
  read -r window filter < <(python3 -c "import json,sys; s=json.load(open(sys.argv[1]))['settings']; \
print(s['window'], s['filter'])" "$fold/report/identify.json")
  dir="$OUT/heldout_$r"
  mkdir -p "$dir"
  "$B" identify --model "$fold/calibrated.yaml" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
    --log "$D/c1_sysid_20230629-$r.csv" --method equation --window "$window" --filter "$filter" \
    --fit ankle.damping,ankle.coulomb,knee.damping,knee.coulomb --no-validation \
    --out "$dir/calibrated.yaml" --report "$dir/report" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  "$ROOT/calibration/dfki_score.sh" "$D/c1_sysid_20230629-$r.csv" "$dir/calibrated.yaml" \
    "$D/c1_sysid_20230629-$r.csv" "$dir/score" > "$dir/score.log" 2>&1
done
python3 "$ROOT/calibration/dfki_tables.py" loo "$OUT" "${RUNS[*]}"
