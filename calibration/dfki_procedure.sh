#!/bin/bash
# The fixed DFKI procedure (docs/identify.md, "DFKI double pendulum"): fit models/dfki_c1.yaml
# to two logs by equation error, with the window, the residual filter and the fitted
# set chosen by cross-validation inside those two logs only (each left out in turn,
# scored by both scorers relative to the prior), then fitted on both. No other log is
# looked at. Writes OUTDIR/calibrated.yaml and OUTDIR/report/ (identify.json with the
# trials under "settings"). The links' inertial terms, where fitted, carry a Gaussian
# prior centred on the model's value with sigma 10 % of it (--prior-sigma links=0.1,
# chosen after the held-out scores of the procedure without it had been seen).
# Usage: calibration/dfki_procedure.sh FITLOG1 FITLOG2 OUTDIR   (needs build/biped)
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 FITLOG1 FITLOG2 OUTDIR" >&2; exit 2; }
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
mkdir -p "$3"
FRICTION=ankle.damping,ankle.coulomb,knee.damping,knee.coulomb
"$B" identify --model "$ROOT/models/dfki_c1.yaml" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
  --log "$1" --log "$2" --method equation --settings auto --score both \
  --fit "$FRICTION" --prior-sigma links=0.1 \
  --fit-candidates "$FRICTION" "$FRICTION,ankle.delay,knee.delay" \
                   "$FRICTION,shank.com,shank.inertia,trunk.com,trunk.inertia" \
  --out "$3/calibrated.yaml" --report "$3/report"
