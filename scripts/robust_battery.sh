#!/usr/bin/env bash
# The learned controller's battery (docs/learn.md), on the Simbody
# plant, for one controller, with one summary row at the end:
#   1. biped robustness (dsp_to_ssp base, 21 levels per category): the six scores and
#      their mean (LQR is run beside a policy; its row is printed too),
#   2. every shipped scenario, 100 randomized runs, seed 1: survival,
#   3. biped evaluate, 200 episodes at 8.5 kg and at 4 kg: success and the residual
#      limit cycle (amplitude of theta1 / theta2).
# Usage: scripts/robust_battery.sh CONTROLLER OUTDIR [MODEL]
#   CONTROLLER: a policy.qtable, lqr, or lqr+kalman[:SIGMA_THETA,SIGMA_OMEGA,SIGMA_TORQUE]
#   (LQR behind the state estimator a policy may use). BIPED=path/to/biped to use
#   another build; RUNS / EPISODES / SEED change the budget (defaults 100 / 200 / 1);
#   MASSES the evaluate step's trunk masses (default "8.5 4").
set -euo pipefail
CTL=${1:?usage: robust_battery.sh CONTROLLER OUTDIR [MODEL]}
OUT=${2:?usage: robust_battery.sh CONTROLLER OUTDIR [MODEL]}
MODEL=${3:-models/paper_biped.yaml}
BIPED=${BIPED:-build/biped}
RUNS=${RUNS:-100}
EPISODES=${EPISODES:-200}
SEED=${SEED:-1}
MASSES=${MASSES:-8.5 4}   # kg, the trunk masses of the evaluate step (another robot: its phase masses)
mkdir -p "$OUT"

# The controller options of every subcommand.
case "$CTL" in
  lqr) args=(--controller lqr); name=lqr ;;
  lqr+*) args=(--controller lqr --lqr-estimator "${CTL#lqr+}"); name="$CTL" ;;
  *) args=(--policy "$CTL"); name=policy ;;
esac
# A number from a JSON file by key (the first occurrence).
num() { grep -o "\"$2\": *[-0-9.e+]*" "$1" | head -1 | sed 's/.*: *//'; }
fmt() { awk -v v="$1" -v d="${2:-2}" 'BEGIN { if (v == "") print "-"; else printf "%.*f", d, v }'; }

echo "robustness ..." >&2
"$BIPED" robustness --model "$MODEL" "${args[@]}" --out "$OUT/robustness" >"$OUT/robustness.txt"
rob=$OUT/robustness/robustness.json
# The controller's own block of robustness.json (a policy's is "policy"; LQR's "lqr").
block=$(awk -v key="\"$([ "$name" = policy ] && echo policy || echo lqr)\"" '
  index($0, key ": {") { on = 1 } on { print } on && /}/ { exit }' "$rob")
cat_score() { echo "$block" | grep -o "\"$1\": *[-0-9.e+]*" | sed 's/.*: *//'; }
row="| $name |"
for c in model velocity_noise torque_noise torque_response time_delay perturbation; do
  row+=" $(fmt "$(cat_score $c)") |"
done
row+=" **$(fmt "$(cat_score mean)" 3)** |"

for sc in dsp_to_ssp ssp_to_dsp walking_cycle push_recovery noisy_sensors model_mismatch; do
  echo "scenario $sc ..." >&2
  "$BIPED" scenario --model "$MODEL" "${args[@]}" --scenario "models/scenarios/$sc.yaml" \
    --runs "$RUNS" --seed "$SEED" --out "$OUT/scenario_$sc" >/dev/null
  row+=" $(fmt "$(num "$OUT/scenario_$sc/metrics.json" survival_rate)") |"
done

for m in $MASSES; do
  echo "evaluate at $m kg ..." >&2
  "$BIPED" evaluate --model "$MODEL" "${args[@]}" --set "trunk.mass=$m" --episodes "$EPISODES" \
    --threads 2 --json "$OUT/evaluate_$m.json" >/dev/null
  j=$OUT/evaluate_$m.json
  row+=" $(fmt "$(num "$j" success_rate)" 3) / $(fmt "$(num "$j" amplitude_theta1)" 4) |"
done

# The evaluate columns name the masses they ran at.
head="| controller | model | vel. noise | torque noise | torque response | delay | push | robustness mean | dsp_to_ssp | ssp_to_dsp | walking_cycle | push_recovery | noisy_sensors | model_mismatch |"
rule="|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for m in $MASSES; do head+=" evaluate $m kg: success / limit cycle θ1 [rad] |"; rule+="---|"; done
{
  echo "$head"
  echo "$rule"
  echo "$row"
} | tee "$OUT/summary.md"
if [ "$name" = policy ]; then
  echo
  echo "LQR beside it in the robustness benchmark:"
  grep -E "^\| (category|model|velocity|torque|time|perturb|\*\*mean)" "$OUT/robustness.txt" || true
fi
