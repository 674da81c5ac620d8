#!/bin/bash
# The DFKI procedure fitted on three logs and scored on the other three, both ways
# (143339 143524 143704 against 143601 143747 143906): each held-out log once under both
# scorers, beside their four parameter files (model_1.0, 1.1, 2.0, 3.0 as
# models/dfki_c1*.yaml), and the mean over the held-out logs.
# Usage: calibration/dfki_split.sh [OUT=/tmp/dfki_split]   (needs build/biped, python3)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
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
    "$B" identify --model "$ROOT/models/dfki_c1.yaml" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
      --log "${files[0]}" --method equation --fit ankle.damping --no-validation --out "$dir/unused.yaml" \
      --holdout "$D/c1_sysid_20230629-$h.csv" --compare "$dir/calibrated.yaml" \
      --compare "$ROOT/models/dfki_c1_model1_1.yaml" --compare "$ROOT/models/dfki_c1_model2.yaml" \
      --compare "$ROOT/models/dfki_c1_model3.yaml" --report "$dir/score_$h" > "$dir/score_$h.log" 2>&1
  done
done
python3 - "$OUT" "${FIRST[*]}" "${SECOND[*]}" <<'PY'
import json, sys
out, first, second = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
names = [("ours", "calibrated.yaml"), ("model_1.0", None), ("model_1.1", "dfki_c1_model1_1.yaml"),
         ("model_2.0", "dfki_c1_model2.yaml"), ("model_3.0", "dfki_c1_model3.yaml")]
def pick(models, key):
    if key is None:
        return [v for k, v in models.items() if k.startswith("prior")][0]
    return [v for k, v in models.items() if k.endswith(key)][0]
print("| fitted on | held out | scorer | " + " | ".join(n for n, _ in names) + " | ours / best of theirs |")
print("|---|---|---|" + "---|" * (len(names) + 1))
for side, held in (("first", second), ("second", first)):
    for sc in ("biped", "dfki"):
        sums = [0.0] * len(names)
        for h in held:
            m = json.load(open(f"{out}/fit_{side}/score_{h}/identify.json"))["holdout"]["models"]
            vals = [pick(m, k)[sc]["rmse"] for _, k in names]
            sums = [a + b for a, b in zip(sums, vals)]
            print(f"| {side} three | {h} | {sc} | " + " | ".join(f"{v:.4f}" for v in vals) +
                  f" | {vals[0] / min(vals[1:]):.3f} |")
        means = [s / len(held) for s in sums]
        best_theirs = min(means[1:])
        print(f"| {side} three | **mean** | {sc} | " + " | ".join(f"**{v:.4f}**" for v in means) +
              f" | **{means[0] / best_theirs:.3f}** |")
PY
