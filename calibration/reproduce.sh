#!/bin/bash
# Regenerates the example logs and fitted results in calibration/ with the commands of
# docs/identify.md. Usage: calibration/reproduce.sh (from anywhere; needs build/biped).
set -euo pipefail
cd "$(dirname "$0")/.."
B=${BIPED:-build/biped}
D=${DFKI:-../shared/data/dfki-double-pendulum}
C=calibration
FIT=ankle.stiffness,ankle.damping,knee.damping
REC="$B record --model models/paper_biped.yaml --set ankle.stiffness=2.5 --set ankle.damping=0.15 --set knee.damping=0.03 --duration 30 --rate 200 --excitation chirp --noise 0.002 --seed 1"

# 1. The three 30 s cases: 200 Hz, 0.002 rad; with rates, positions only, and with 1 %
#    glitched rows.
$REC --out $C/paper_k2.5_seed1.csv
cut -d, -f1-3,6-8 $C/paper_k2.5_seed1.csv > $C/paper_k2.5_seed1_positions.csv
$REC --outliers 0.01 --out $C/paper_k2.5_seed1_outliers.csv
for log in paper_k2.5_seed1 paper_k2.5_seed1_positions paper_k2.5_seed1_outliers; do
  $B identify --model models/paper_biped.yaml --log $C/$log.csv --fit $FIT \
     --out $C/${log}_calibrated.yaml --report $C/${log}_report
done

# 2. Real hardware: DFKI double pendulum C.1, the fixed procedure on two logs
#    (settings by cross-validation inside them), 143704 held out.
if [ -d "$D" ]; then
  $C/dfki_procedure.sh $D/c1_sysid_20230629-143339.csv $D/c1_sysid_20230629-143524.csv $C/dfki_c1
fi
