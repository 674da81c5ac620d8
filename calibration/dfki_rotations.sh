#!/bin/bash
# All three rotations of the DFKI procedure: fit on two logs (calibration/dfki_procedure.sh),
# score the third under both scorers beside their model_1.0 and model_2.0.
# Usage: calibration/dfki_rotations.sh [OUT=/tmp/dfki_rotations]   (needs build/biped, python3)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
D=${DFKI:-$ROOT/../shared/data/dfki-double-pendulum}
OUT=${1:-/tmp/dfki_rotations}
mkdir -p "$OUT"
L=(143339 143524 143704)
for k in 0 1 2; do
  held=${L[$k]}; fit=()
  for j in 0 1 2; do [ $j -ne $k ] && fit+=("$D/c1_sysid_20230629-${L[$j]}.csv"); done
  dir="$OUT/heldout_$held"
  "$ROOT/calibration/dfki_procedure.sh" "${fit[0]}" "${fit[1]}" "$dir" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  # Score the held-out log once, beside their models, by the same code (both scorers).
  "$B" identify --model "$ROOT/models/dfki_c1.yaml" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
    --log "${fit[0]}" --method equation --fit ankle.damping --no-validation --out "$dir/unused.yaml" \
    --holdout "$D/c1_sysid_20230629-$held.csv" \
    --compare "$dir/calibrated.yaml" --compare "$ROOT/models/dfki_c1_model2.yaml" --report "$dir/score" > "$dir/score.log" 2>&1
done
python3 - "$OUT" "$ROOT/calibration" <<'PY'
import json, sys
out = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from dfki_tables import chosen  # the settings cell, as the split and LOO tables print it
print("| held out | settings chosen (inside the two fit logs) | biped: ours / model_1.0 / model_2.0 | dfki: ours / model_1.0 / model_2.0 | better than both |")
print("|---|---|---|---|---|")
for held in ("143339", "143524", "143704"):
    d = f"{out}/heldout_{held}"
    s = json.load(open(f"{d}/report/identify.json"))["settings"]
    m = json.load(open(f"{d}/score/identify.json"))["holdout"]["models"]
    ours = m[f"{d}/calibrated.yaml"]; m1 = [v for k, v in m.items() if k.startswith("prior")][0]
    m2 = [v for k, v in m.items() if k.endswith("dfki_c1_model2.yaml")][0]
    cells, ok = [], True
    for sc in ("biped", "dfki"):
        a, b, c = ours[sc]["rmse"], m1[sc]["rmse"], m2[sc]["rmse"]
        ok = ok and a < b and a < c
        cells.append(f"{a:.4f} / {b:.4f} / {c:.4f}")
    print(f"| {held} | {chosen(s)} | {cells[0]} | {cells[1]} | {'yes' if ok else 'NO'} |")
PY
