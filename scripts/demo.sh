#!/usr/bin/env bash
# make demo: the main job end to end on the bundled defaults. Prints where its
# outputs are. Usage: scripts/demo.sh [BUILD_DIR]
set -euo pipefail
BUILD=${1:-build}
BIPED="$BUILD/biped"
OUT=${DEMO_OUT:-out/demo}
mkdir -p "$OUT"

echo "== LQR balancing the paper's biped through double -> single -> double support (Simbody)"
"$BIPED" simulate --model models/paper_biped_ramp.yaml --controller lqr --duration 8 \
  --initial 0.05,-0.03,0,0 --out "$OUT/lqr_ramp.csv" --plots "$OUT/lqr_ramp"

echo
echo "demo outputs in $OUT/: lqr_ramp.csv and lqr_ramp/*.svg"
