#!/bin/bash
# The fixed DFKI procedure (docs/identify.md, "DFKI double pendulum"): fit models/dfki_c1.yaml
# to two or more logs by equation error, with the window, the residual filter and the
# fitted set chosen by leave-one-log-out cross-validation inside those logs only (each
# left out in turn, scored by both scorers relative to the prior), then fitted on all of
# them. No other log is looked at. Writes OUTDIR/calibrated.yaml and OUTDIR/report/ (identify.json with the
# trials under "settings"). The links' inertial terms, where fitted, carry a Gaussian
# prior centred on the model's value, its sigma 3 %, 10 % or 30 % of it, chosen by the
# same cross-validation (--prior-sigma-candidates).
# Usage: calibration/dfki_procedure.sh FITLOG1 FITLOG2 [FITLOG...] OUTDIR   (needs build/biped;
# THREADS=N fits at once, default 2: the result does not depend on it). For the ablation
# (dfki_ablation.sh) FIT_SETS="SET;SET...", PRIORS="links=REL ..." and
# LOG_OFFSETS=none|per_log|auto, JOINT_WEIGHTS=separate|pooled|auto, WINDOWS="S ..." and
# FILTERS="S ..." replace the candidates;
# the procedure is the defaults.
set -euo pipefail
[ $# -ge 3 ] || { echo "usage: $0 FITLOG1 FITLOG2 [FITLOG...] OUTDIR" >&2; exit 2; }
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
B=${BIPED:-$ROOT/build/biped}
OUT=${!#}
LOGS=()
for f in "${@:1:$#-1}"; do LOGS+=(--log "$f"); done
mkdir -p "$OUT"
FRICTION=ankle.damping,ankle.coulomb,knee.damping,knee.coulomb
LINKS=shank.com,shank.inertia,trunk.com,trunk.inertia
IFS=';' read -r -a SETS <<< "${FIT_SETS:-$FRICTION;$FRICTION,ankle.delay,knee.delay;$FRICTION,$LINKS}"
# The prior's path as seen from here: it is written into calibrated.yaml's header.
MODEL="$(realpath --relative-to=. "$ROOT/models/dfki_c1.yaml")"
"$B" identify --model "$MODEL" --columns "$ROOT/calibration/dfki_c1_columns.yaml" \
  "${LOGS[@]}" --method equation --settings auto --score both --threads "${THREADS:-2}" \
  --fit "$FRICTION" --prior-sigma-candidates ${PRIORS:-links=0.03 links=0.1 links=0.3} \
  --log-offsets "${LOG_OFFSETS:-none}" --joint-weights "${JOINT_WEIGHTS:-separate}" \
  --window-candidates ${WINDOWS:-0.03 0.05 0.08} --filter-candidates ${FILTERS:-0.05 0.1 0.15} \
  --fit-candidates "${SETS[@]}" \
  --out "$OUT/calibrated.yaml" --report "$OUT/report"
