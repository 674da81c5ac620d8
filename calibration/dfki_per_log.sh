#!/bin/bash
# Friction fitted on each DFKI log alone, everything else as in MODEL (e.g. the six-log
# procedure's calibrated.yaml): whether the joints' friction is one set of numbers across
# the runs. Equation error at the window and filter given (default: 0.03 s, 0.15 s), each
# log's constant torque offsets left out; a row per log with value ± standard error.
# Usage: calibration/dfki_per_log.sh MODEL [OUT=/tmp/dfki_per_log]   (needs build/biped, python3)
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 MODEL [OUT]" >&2; exit 2; }
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
D=${DFKI:-$ROOT/../shared/data/dfki-double-pendulum}
MODEL=$1
OUT=${2:-/tmp/dfki_per_log}
mkdir -p "$OUT"
FRICTION=ankle.damping,ankle.coulomb,knee.damping,knee.coulomb
RUNS=(143339 143524 143601 143704 143747 143906)
for r in "${RUNS[@]}"; do
  "$B" identify --model "$MODEL" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
    --log "$D/c1_sysid_20230629-$r.csv" --method equation --window "${WINDOW:-0.03}" --filter "${FILTER:-0.15}" \
    --fit "$FRICTION" --log-offsets per_log --out "$OUT/$r.yaml" --report "$OUT/$r" > "$OUT/$r.log" 2>&1 ||
    { cat "$OUT/$r.log"; exit 1; }
done
python3 - "$OUT" "${RUNS[@]}" <<'PY'
import json, sys
out, runs = sys.argv[1], sys.argv[2:]
names = ["ankle.damping", "ankle.coulomb", "knee.damping", "knee.coulomb"]
print("| log | " + " | ".join(names) + " |")
print("|---|" + "---|" * len(names))
for r in runs:
    p = json.load(open(f"{out}/{r}/identify.json"))["parameters"]
    cells = []
    for n in names:
        e = p[n]
        flag = " (bound)" if e.get("at_bound") else " (weak)" if e.get("weakly_determined") else ""
        cells.append(f"{e['value']:.3f} ± {e['std_error']:.3f}{flag}")
    print(f"| {r} | " + " | ".join(cells) + " |")
PY
