#!/bin/bash
# Scores one held-out DFKI log once, under both scorers, for a calibrated model beside
# their four parameter files (model_1.0, 1.1, 2.0, 3.0 as models/dfki_c1*.yaml):
# OUTDIR/identify.json, its "holdout" block. Used by dfki_split.sh and
# dfki_leave_one_out.sh.
# Usage: calibration/dfki_score.sh HELDLOG CALIBRATED.yaml ANYFITLOG OUTDIR   (needs build/biped)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
HELD=$1; CAL=$2; FIT=$3; OUT=$4
# The fit of ANYFITLOG is a throwaway: identify needs one to run --holdout.
"$B" identify --model "$ROOT/models/dfki_c1.yaml" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
  --log "$FIT" --method equation --fit ankle.damping --no-validation --out "$OUT.unused.yaml" \
  --holdout "$HELD" --compare "$CAL" \
  --compare "$ROOT/models/dfki_c1_model1_1.yaml" --compare "$ROOT/models/dfki_c1_model2.yaml" \
  --compare "$ROOT/models/dfki_c1_model3.yaml" --report "$OUT"
rm -f "$OUT.unused.yaml"
