#!/bin/bash
# Do identify's intervals hold for a run it was not fitted on? For each of the six DFKI
# logs: the procedure's choice on the six (window 0.03 s, filter 0.15 s, friction and the
# link terms with a 10 % prior) fitted on the other five, and the left-out log's own
# friction fitted on it alone (the links as the five-log fit left them). Counts how often
# the five-log fit's ci95 and its between_logs new_log_ci95 hold the left-out value
# (values on a bound and the knee of 143906, which holds it still, left out).
# Usage: calibration/dfki_new_log_cover.sh [OUT=/tmp/dfki_new_log_cover]   (needs build/biped, python3)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
D=${DFKI:-$ROOT/../shared/data/dfki-double-pendulum}
OUT=${1:-/tmp/dfki_new_log_cover}
FRICTION=ankle.damping,ankle.coulomb,knee.damping,knee.coulomb
LINKS=shank.com,shank.inertia,trunk.com,trunk.inertia
RUNS=(143339 143524 143601 143704 143747 143906)
COMMON=(--columns "$ROOT/calibration/dfki_c1_columns.yaml" --method equation --window 0.03 --filter 0.15
        --no-validation)
for held in "${RUNS[@]}"; do
  logs=()
  for r in "${RUNS[@]}"; do [ "$r" != "$held" ] && logs+=(--log "$D/c1_sysid_20230629-$r.csv"); done
  dir="$OUT/heldout_$held"
  mkdir -p "$dir"
  "$B" identify --model "$ROOT/models/dfki_c1.yaml" "${logs[@]}" "${COMMON[@]}" --fit "$FRICTION,$LINKS" \
    --prior-sigma links=0.1 --out "$dir/five.yaml" --report "$dir/five" > "$dir/five.log" 2>&1 ||
    { cat "$dir/five.log"; exit 1; }
  "$B" identify --model "$dir/five.yaml" --log "$D/c1_sysid_20230629-$held.csv" "${COMMON[@]}" \
    --fit "$FRICTION" --out "$dir/own.yaml" --report "$dir/own" > "$dir/own.log" 2>&1 ||
    { cat "$dir/own.log"; exit 1; }
done
python3 - "$OUT" "${RUNS[@]}" <<'PY'
import json, math, sys
out, runs = sys.argv[1], sys.argv[2:]
names = ["ankle.damping", "ankle.coulomb", "knee.damping", "knee.coulomb"]
print("| held out | parameter | its own value | five-log value | ci95 | holds | new_log_ci95 | holds | with its own error |")
print("|---|---|---|---|---|---|---|---|---|")
n = plain = new = new_own = 0
for h in runs:
    five = json.load(open(f"{out}/heldout_{h}/five/identify.json"))
    own = json.load(open(f"{out}/heldout_{h}/own/identify.json"))["parameters"]
    spread = five["between_logs"]["parameters"]
    for k in names:
        o, p, s = own[k], five["parameters"][k], spread[k]
        if o.get("at_bound") or (h == "143906" and k.startswith("knee")):
            continue
        lo, hi = p["ci95"]
        nlo, nhi = s["new_log_ci95"]
        half = 1.96 * math.sqrt(p["std_error"] ** 2 + s["between_sd"] ** 2 + o["std_error"] ** 2)
        a, b, c = lo <= o["value"] <= hi, nlo <= o["value"] <= nhi, abs(o["value"] - p["value"]) <= half
        n, plain, new, new_own = n + 1, plain + a, new + b, new_own + c
        yn = lambda x: "yes" if x else "**no**"
        print(f"| {h} | {k} | {o['value']:.3f} ± {o['std_error']:.3f} | {p['value']:.3f} | {lo:.3f}–{hi:.3f} | {yn(a)} "
              f"| {nlo:.3f}–{nhi:.3f} | {yn(b)} | {yn(c)} |")
print(f"\nOf {n} left-out values: ci95 holds {plain}, new_log_ci95 {new}, with the left-out value's own error {new_own}.")
PY
