#!/bin/bash
# Friction fitted on each DFKI log alone, everything else as in MODEL (e.g. the six-log
# procedure's calibrated.yaml): whether the joints' friction is one set of numbers across
# the runs. Equation error at the window and filter given (default: 0.03 s, 0.15 s), each
# log's constant torque offsets fitted beside the friction so that a sensor's zero does
# not pass for it. A row per log with value ± standard error, and the friction torque at
# a common speed (ankle 1.5 rad/s, knee 3 rad/s, about the logs' median speeds), whose
# standard error takes the damping's and the Coulomb term's correlation into account.
# PARTS=N (default 1) fits each log's N consecutive parts apart instead: whether the
# friction drifts within a run.
# Usage: calibration/dfki_per_log.sh MODEL [OUT=/tmp/dfki_per_log]   (needs build/biped, python3)
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 MODEL [OUT]" >&2; exit 2; }
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
D=${DFKI:-$ROOT/../shared/data/dfki-double-pendulum}
MODEL=$1
OUT=${2:-/tmp/dfki_per_log}
PARTS=${PARTS:-1}
mkdir -p "$OUT"
FRICTION=ankle.damping,ankle.coulomb,knee.damping,knee.coulomb
RUNS=(143339 143524 143601 143704 143747 143906)
NAMES=()
for r in "${RUNS[@]}"; do
  log="$D/c1_sysid_20230629-$r.csv"
  if [ "$PARTS" = 1 ]; then
    NAMES+=("$r")
    logs=("$log")
  else
    python3 - "$log" "$OUT/$r" "$PARTS" <<'PY'
import sys
src, prefix, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
lines = open(src).read().splitlines()
rows = lines[1:]
k = len(rows) // n
for i in range(n):
    with open(f"{prefix}_part{i + 1}.csv", "w") as f:
        f.write("\n".join([lines[0]] + rows[i * k:(i + 1) * k]) + "\n")
PY
    logs=()
    for ((i = 1; i <= PARTS; i++)); do NAMES+=("${r}_part$i"); logs+=("$OUT/${r}_part$i.csv"); done
  fi
  for l in "${logs[@]}"; do
    n=$(basename "$l" .csv); n=${n#c1_sysid_20230629-}
    "$B" identify --model "$MODEL" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
      --log "$l" --method equation --window "${WINDOW:-0.03}" --filter "${FILTER:-0.15}" \
      --fit "$FRICTION" --log-offsets per_log --out "$OUT/$n.yaml" --report "$OUT/$n" > "$OUT/$n.log" 2>&1 ||
      { cat "$OUT/$n.log"; exit 1; }
  done
done
python3 - "$OUT" "$MODEL" "${NAMES[@]}" <<'PY'
import json, math, sys
out, model, runs = sys.argv[1], sys.argv[2], sys.argv[3:]
names = ["ankle.damping", "ankle.coulomb", "knee.damping", "knee.coulomb"]
speeds = {"ankle": 1.5, "knee": 3.0}  # rad/s

def smoothing(joint):
    # The model file's coulomb_velocity of the joint (not fitted here).
    section = None
    for line in open(model):
        if line and not line[0].isspace():
            section = line.split(":")[0]
        elif section == joint and line.strip().startswith("coulomb_velocity:"):
            return float(line.split(":")[1].split("#")[0])
    return 0.01

def at_speed(p, corr, joint):
    i, k = names.index(joint + ".damping"), names.index(joint + ".coulomb")
    v = speeds[joint]
    g = {i: v, k: math.tanh(v / smoothing(joint))}
    value = sum(p[names[j]]["value"] * gj for j, gj in g.items())
    var = sum(gj * gl * corr[j][l] * p[names[j]]["std_error"] * p[names[l]]["std_error"]
              for j, gj in g.items() for l, gl in g.items())
    se = math.sqrt(var)
    return f"{value:.3f} ± {se:.3f}" + (" (weak)" if 1.96 * se > 0.5 * abs(value) else "")

print("| log | " + " | ".join(names) + " | ankle at 1.5 rad/s | knee at 3 rad/s |")
print("|---|" + "---|" * (len(names) + 2))
for r in runs:
    j = json.load(open(f"{out}/{r}/identify.json"))
    p, corr = j["parameters"], j["correlation"]
    cells = []
    for n in names:
        e = p[n]
        flag = " (bound)" if e.get("at_bound") else " (weak)" if e.get("weakly_determined") else ""
        cells.append(f"{e['value']:.3f} ± {e['std_error']:.3f}{flag}")
    cells += [at_speed(p, corr, "ankle"), at_speed(p, corr, "knee")]
    print(f"| {r} | " + " | ".join(cells) + " |")
PY
