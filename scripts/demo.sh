#!/usr/bin/env bash
# make demo: the main job end to end on the bundled defaults, then one report.
#   1. record a log from a "true" robot (the paper's biped with joint friction and
#      springs the nominal model does not know about),
#   2. identify its joints from the log (nominal model as the prior),
#   3. train the Q-learning controller on the calibrated model and its error bars
#      (--uncertainty: the plants of the training episodes are drawn from the
#      identification's values and covariance),
#   4. run the dsp_to_ssp and walking_cycle scenarios on the true robot, 100
#      randomized runs each, with the policy and with LQR,
#   5. the robustness benchmark for both controllers,
#   6. write out/demo/report.html and print where it is.
# A step whose subcommand is not built yet is skipped with a message; later steps
# fall back (nominal model instead of calibrated, LQR only).
# Usage: scripts/demo.sh [BUILD_DIR]; DEMO_OUT=dir to write elsewhere.
set -euo pipefail
BUILD=${1:-build}
BIPED="$BUILD/biped"
OUT=${DEMO_OUT:-out/demo}
RUNS=${DEMO_RUNS:-100}
# Only what this script writes is cleared, so stale results never reach the report.
rm -rf "$OUT"/robot "$OUT"/record "$OUT"/identify "$OUT"/train "$OUT"/scenario_* "$OUT"/robustness \
  "$OUT"/README.md "$OUT"/report.html "$OUT"/lqr_ramp.csv "$OUT"/lqr_ramp
mkdir -p "$OUT/robot"

have() { "$BIPED" "$1" --help >/dev/null 2>&1; }
step() { echo; echo "== $*"; }
skip() { echo "   SKIPPED: $*"; echo "- SKIPPED: $*" >>"$OUT/README.md"; }
note() { echo "$*" >>"$OUT/README.md"; }
run() { echo "   \$ $*"; "$@"; echo "    - \`${*}\`" >>"$OUT/README.md"; }

TRUE="$OUT/robot/true_robot.yaml"
cat >"$TRUE" <<'EOF'
# The "true" robot of the demo: the paper's biped (models/paper_biped.yaml) with an
# ankle spring and damper 30x stronger than the nominal model says, and a knee damper.
# The demo records from it, identifies it, and runs the scenarios on it.
gravity: 9.81
control_dt: 0.02
shank: {length: 0.2, mass: 0.5, com: 0.2, inertia: 0.0}
trunk: {length: 0.2, mass: 8.5, com: 0.2, inertia: 0.0}
ankle: {stiffness: 0.3, damping: 0.03, coulomb: 0.0, armature: 0.0, torque_limit: 10.0}
knee: {stiffness: 0.0, damping: 0.005, coulomb: 0.0, armature: 0.0, torque_limit: 0.0}
phase: {trunk_mass_double_support: 4.0, trunk_mass_single_support: 8.5}
EOF
cat >"$OUT/README.md" <<EOF
# biped demo

The main job end to end: record a log from a "true" robot (robot/true_robot.yaml:
the paper's biped with ankle stiffness 0.3 N m/rad, ankle damping 0.03 N m s/rad and
knee damping 0.005 N m s/rad, where the nominal models/paper_biped.yaml says 0.01,
0.001 and 0), identify its joints, train the Q-learning controller on the calibrated
model and its error bars (each training episode's plant drawn from identify.json's
values and covariance), and run the double -> single support transition and a walking cycle on the
true robot (Simbody plant, $RUNS randomized runs each), with the policy and with LQR
designed on the same calibrated model. Then the robustness benchmark.

Steps run (from the repository root):
EOF

CAL=models/paper_biped.yaml
step "1. record a log from the true robot (30 s at 200 Hz, multisine excitation, sensor noise)"
if have record; then
  mkdir -p "$OUT/record"
  run "$BIPED" record --model "$TRUE" --duration 30 --rate 200 --excitation multisine \
    --noise 0.002 --seed 1 --out "$OUT/record/log.csv"
else
  skip "biped record is not built yet"
fi

step "2. identify the joints (stiffness and damping of ankle and knee) from the log"
if have identify && [ -f "$OUT/record/log.csv" ]; then
  mkdir -p "$OUT/identify"
  run "$BIPED" identify --model models/paper_biped.yaml --log "$OUT/record/log.csv" \
    --out "$OUT/identify/calibrated.yaml" --report "$OUT/identify"
  CAL="$OUT/identify/calibrated.yaml"
else
  skip "biped identify is not built yet (or no log): the scenarios use the nominal model $CAL"
fi

step "3. train the Q-learning controller on the calibrated model and its uncertainty"
POLICY=
if have train; then
  UNC=()
  if [ -f "$OUT/identify/identify.json" ]; then UNC=(--uncertainty "$OUT/identify/identify.json"); fi
  run "$BIPED" train --model "$CAL" "${UNC[@]}" --seed 1 --out "$OUT/train"
  POLICY="$OUT/train/policy.qtable"
else
  skip "biped train is not built yet: the scenarios and the benchmark run LQR only"
fi

step "4. scenarios on the true robot: dsp_to_ssp and walking_cycle, $RUNS randomized runs each"
for sc in dsp_to_ssp walking_cycle; do
  if [ -n "$POLICY" ]; then
    run "$BIPED" scenario --model "$CAL" --plant-model "$TRUE" --policy "$POLICY" \
      --scenario "models/scenarios/$sc.yaml" --runs "$RUNS" --seed 1 --out "$OUT/scenario_${sc}_policy"
  fi
  run "$BIPED" scenario --model "$CAL" --plant-model "$TRUE" --controller lqr \
    --scenario "models/scenarios/$sc.yaml" --runs "$RUNS" --seed 1 --out "$OUT/scenario_${sc}_lqr"
done

step "5. robustness benchmark (six categories x 21 levels) on the calibrated model"
if [ -n "$POLICY" ]; then
  run "$BIPED" robustness --model "$CAL" --policy "$POLICY" --out "$OUT/robustness"
else
  run "$BIPED" robustness --model "$CAL" --controller lqr --out "$OUT/robustness"
fi

step "6. report"
note
note "Survival over $RUNS randomized runs (initial state, noise) on the true robot:"
note
note "| scenario | controller | survival rate |"
note "|---|---|---|"
for d in "$OUT"/scenario_*; do
  rate=$(grep -o '"survival_rate": [0-9.e-]*' "$d/metrics.json" | head -1 | cut -d' ' -f2)
  name=$(basename "$d")
  name=${name#scenario_}
  note "| ${name%_*} | ${name##*_} | $rate |"
done
"$BIPED" report --dir "$OUT" --title "biped demo: record, identify, train, scenarios, robustness"
echo
echo "demo report: $OUT/report.html"
