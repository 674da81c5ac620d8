#!/bin/bash
# Leave-one-log-out over the six DFKI logs: for each log, the procedure
# (calibration/dfki_procedure.sh) on the other five, then the left-out log scored once
# under both scorers beside their four parameter files (model_1.0, 1.1, 2.0, 3.0 as
# models/dfki_c1*.yaml); a row per log and the means.
# Usage: calibration/dfki_leave_one_out.sh [OUT=/tmp/dfki_loo]   (needs build/biped, python3)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
D=${DFKI:-$ROOT/../shared/data/dfki-double-pendulum}
OUT=${1:-/tmp/dfki_loo}
mkdir -p "$OUT"
RUNS=(143339 143524 143601 143704 143747 143906)
for held in "${RUNS[@]}"; do
  fit=()
  for r in "${RUNS[@]}"; do [ "$r" != "$held" ] && fit+=("$D/c1_sysid_20230629-$r.csv"); done
  dir="$OUT/heldout_$held"
  "$ROOT/calibration/dfki_procedure.sh" "${fit[@]}" "$dir" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
  "$B" identify --model "$ROOT/models/dfki_c1.yaml" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
    --log "${fit[0]}" --method equation --fit ankle.damping --no-validation --out "$dir/unused.yaml" \
    --holdout "$D/c1_sysid_20230629-$held.csv" --compare "$dir/calibrated.yaml" \
    --compare "$ROOT/models/dfki_c1_model1_1.yaml" --compare "$ROOT/models/dfki_c1_model2.yaml" \
    --compare "$ROOT/models/dfki_c1_model3.yaml" --report "$dir/score" > "$dir/score.log" 2>&1
done
python3 - "$OUT" "${RUNS[*]}" <<'PY'
import json, sys
out, runs = sys.argv[1], sys.argv[2].split()
names = [("ours", "calibrated.yaml"), ("model_1.0", None), ("model_1.1", "dfki_c1_model1_1.yaml"),
         ("model_2.0", "dfki_c1_model2.yaml"), ("model_3.0", "dfki_c1_model3.yaml")]
def pick(models, key):
    if key is None:
        return [v for k, v in models.items() if k.startswith("prior")][0]
    return [v for k, v in models.items() if k.endswith(key)][0]
print("| held out | scorer | " + " | ".join(n for n, _ in names) + " | ours / best of theirs | settings chosen |")
print("|---|---|" + "---|" * (len(names) + 2))
for sc in ("biped", "dfki"):
    sums, wins = [0.0] * len(names), 0
    for h in runs:
        d = f"{out}/heldout_{h}"
        m = json.load(open(f"{d}/score/identify.json"))["holdout"]["models"]
        s = json.load(open(f"{d}/report/identify.json"))["settings"]
        vals = [pick(m, k)[sc]["rmse"] for _, k in names]
        sums = [a + b for a, b in zip(sums, vals)]
        wins += vals[0] < min(vals[1:])
        fit = s["fit"].replace("ankle.damping,ankle.coulomb,knee.damping,knee.coulomb", "friction")
        print(f"| {h} | {sc} | " + " | ".join(f"{v:.4f}" for v in vals) +
              f" | {vals[0] / min(vals[1:]):.3f} | window {s['window']:g} s, filter {s['filter']:g} s, {fit} |")
    means = [x / len(runs) for x in sums]
    print(f"| **mean** | {sc} | " + " | ".join(f"**{v:.4f}**" for v in means) +
          f" | **{means[0] / min(means[1:]):.3f}** | below every file on {wins} of {len(runs)} |")
PY
