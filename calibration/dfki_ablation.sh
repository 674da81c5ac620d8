#!/bin/bash
# What each term of the DFKI procedure buys, held out across logs: the leave-one-log-out
# of dfki_leave_one_out.sh with the procedure restricted to one fitted set (the window
# and filter still chosen inside the fit logs), the logs' torque offsets off or on and
# the joints' equations weighted separately or pooled; a row per variant with the means
# over the six held-out logs under both scorers.
# Usage: calibration/dfki_ablation.sh [OUT=/tmp/dfki_ablation]   (needs build/biped, python3)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT=${1:-/tmp/dfki_ablation}
F=ankle.damping,ankle.coulomb,knee.damping,knee.coulomb
L=shank.com,shank.inertia,trunk.com,trunk.inertia
G=ankle.torque_gain,knee.torque_gain
ROWS=("friction|$F|none|separate" "friction + delays|$F,ankle.delay,knee.delay|none|separate"
      "friction + links (prior 10 %)|$F,$L|none|separate" "friction + log offsets|$F|per_log|separate"
      "friction + links + log offsets|$F,$L|per_log|separate"
      "friction + links + both links' masses|$F,$L,shank.mass,trunk.mass|none|separate"
      "friction + links + both torque gains|$F,$L,$G|none|separate"
      "friction + links + the knee's armature|$F,$L,knee.armature|none|separate"
      "friction + links, the joints pooled|$F,$L|none|pooled"
      "friction + links + both friction widths|$F,$L,ankle.coulomb_velocity,knee.coulomb_velocity|none|separate")
mkdir -p "$OUT"
for i in "${!ROWS[@]}"; do
  IFS='|' read -r name set offsets weights <<< "${ROWS[$i]}"
  FIT_SETS="$set" LOG_OFFSETS="$offsets" JOINT_WEIGHTS="$weights" \
    "$ROOT/calibration/dfki_leave_one_out.sh" "$OUT/row$i" > "$OUT/row$i.md"
  echo "$name" > "$OUT/row$i.name"
done
python3 "$ROOT/calibration/dfki_tables.py" ablation "$OUT" "${#ROWS[@]}" "143339 143524 143601 143704 143747 143906"
