#!/bin/bash
# The even-step delay study of docs/identify.md: a robot whose ankle acts 10 ms after the
# logged command (even 200 Hz rows, all columns, 20 s, sprung and damped passive knee,
# LQR + a 1.5 N m multisine, 0.002 rad), N seeds; each log fitted (ankle.delay included)
# with output error's sandwich covariance and with the white-residual one; prints the
# coverage and z-scores of every parameter for both.
# Usage: calibration/delay_study.sh [SEEDS=12] [OUT=/tmp/delay_study] [identify options...]
# (from anywhere; needs build/biped and python3)
set -euo pipefail
cd "$(dirname "$0")/.."
B=${BIPED:-$PWD/build/biped}
N=${1:-12}
OUT=${2:-/tmp/delay_study}
shift $(( $# < 2 ? $# : 2 ))
M=models/paper_biped.yaml
TRUTH="--set ankle.stiffness=2.5 --set ankle.damping=0.15 --set knee.stiffness=1.0 --set knee.damping=0.03 --set ankle.delay=0.01"
mkdir -p "$OUT"
for s in $(seq 1 "$N"); do
  $B record --model $M $TRUTH --duration 20 --rate 200 --excitation multisine --amplitude 1.5 --noise 0.002 \
    --seed "$s" --out "$OUT/e$s.csv" > /dev/null
  for cov in sandwich plain; do
    $B identify --model $M --log "$OUT/e$s.csv" --fit ankle.stiffness,ankle.damping,knee.stiffness,knee.damping,ankle.delay \
      --oe-covariance $cov "$@" --out "$OUT/e$s.$cov.yaml" --report "$OUT/e$s.$cov" > "$OUT/e$s.$cov.txt" 2>&1
  done
done
python3 - "$OUT" "$N" <<'PY'
import json, sys
out, n = sys.argv[1], int(sys.argv[2])
truth = {"ankle.stiffness": 2.5, "ankle.damping": 0.15, "knee.stiffness": 1.0, "knee.damping": 0.03, "ankle.delay": 0.01}
for cov in ("sandwich", "plain"):
    print(f"== output error covariance {cov}, {n} seeds, ankle acting 10 ms late, even 200 Hz rows")
    for s in range(1, n + 1):
        P = json.load(open(f"{out}/e{s}.{cov}/identify.json"))["parameters"]
        print(f"seed {s:2d}: " + ", ".join(f"{p} {P[p]['value']:.5g} +- {P[p]['std_error']:.2g}" for p in truth))
    for p, t in truth.items():
        z, cover, within = [], 0, 0
        for s in range(1, n + 1):
            e = json.load(open(f"{out}/e{s}.{cov}/identify.json"))["parameters"][p]
            z.append((e["value"] - t) / e["std_error"])
            cover += e["ci95"][0] <= t <= e["ci95"][1]
            within += abs(e["value"] - t) <= (1e-3 if p.endswith("delay") else 0.1 * t)
        m = sum(z) / n; sd = (sum((x - m) ** 2 for x in z) / max(1, n - 1)) ** 0.5
        print(f"  {p:16s} 95 % interval covers the truth {cover:2d}/{n}, z mean {m:+.2f}, spread {sd:.2f}"
              + (f", within 1 ms {within}/{n}" if p.endswith("delay") else f", within 10 % {within}/{n}"))
PY
