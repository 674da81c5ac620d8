#!/usr/bin/env bash
# Whole-process speed of the CLI, side by side with another build of biped (e.g. the
# code before a change), in one run, each command once per binary, one thread:
#   1. simulate --plant analytic, LQR, 200 000 rows (4000 s at 20 ms): steps per second
#      (that the bytes read back exactly is tests/io/csv_test.cc, CsvRoundTrip),
#   2. evaluate POLICY, 200 episodes of 10 s on Simbody,
#   3. scenario walking_cycle, 100 randomized runs on Simbody, LQR.
# Usage: scripts/bench_cli.sh BEFORE_BIPED [POLICY]
#   BIPED=path (default build/biped) is the binary under test; POLICY defaults to
#   models/training/default_policy.qtable and must be readable by both binaries.
# Prints a Markdown table (seconds, and before / after ratios).
set -euo pipefail
BEFORE=${1:?usage: bench_cli.sh BEFORE_BIPED [POLICY]}
POLICY=${2:-models/training/default_policy.qtable}
AFTER=${BIPED:-build/biped}
MODEL=models/paper_biped.yaml
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# Wall seconds of one command (stdout/stderr to files under $T).
wall() {
  local name=$1
  shift
  local s e
  s=$(date +%s%N)
  "$@" >"$T/$name.out" 2>"$T/$name.err" || { echo "bench_cli: $name failed:" >&2; cat "$T/$name.err" >&2; exit 1; }
  e=$(date +%s%N)
  awk -v a="$s" -v b="$e" 'BEGIN { printf "%.3f", (b - a) / 1e9 }'
}

declare -A sec
# Each command on both binaries back to back, so that both see the same machine load.
for who in before after; do
  bin=$BEFORE; [ "$who" = after ] && bin=$AFTER
  sec[sim_$who]=$(wall "sim_$who" "$bin" simulate --model "$MODEL" --plant analytic --controller lqr \
    --duration 3999.98 --initial 0.05,0,0,0 --out "$T/sim_$who.csv")
done
for who in before after; do
  bin=$BEFORE; [ "$who" = after ] && bin=$AFTER
  sec[eval_$who]=$(wall "eval_$who" "$bin" evaluate --model "$MODEL" --policy "$POLICY" --episodes 200 \
    --threads 1 --json "$T/eval_$who.json")
done
for who in before after; do
  bin=$BEFORE; [ "$who" = after ] && bin=$AFTER
  sec[walk_$who]=$(wall "walk_$who" "$bin" scenario --model "$MODEL" --controller lqr \
    --scenario models/scenarios/walking_cycle.yaml --runs 100 --seed 1 --threads 1 --out "$T/walk_$who")
done
rows=$(($(wc -l <"$T/sim_after.csv") - 1))
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
rate() { awk -v n="$1" -v s="$2" 'BEGIN { printf "%.0f", n / s }'; }
echo "| command | before [s] | after [s] | before / after |"
echo "|---|---|---|---|"
echo "| simulate --plant analytic, $rows rows | ${sec[sim_before]} ($(rate "$rows" "${sec[sim_before]}") steps/s) | ${sec[sim_after]} ($(rate "$rows" "${sec[sim_after]}") steps/s) | $(ratio "${sec[sim_before]}" "${sec[sim_after]}") |"
echo "| evaluate, 200 episodes (Simbody) | ${sec[eval_before]} | ${sec[eval_after]} | $(ratio "${sec[eval_before]}" "${sec[eval_after]}") |"
echo "| scenario walking_cycle --runs 100 (Simbody, LQR) | ${sec[walk_before]} | ${sec[walk_after]} | $(ratio "${sec[walk_before]}" "${sec[walk_after]}") |"
grep -h "success" "$T/eval_before.out" "$T/eval_after.out" | sed 's/^/evaluate: /' || true
for who in before after; do
  printf 'walking_cycle %s: survival %s\n' "$who" "$(grep -o '"survival_rate": *[0-9.]*' "$T/walk_$who/metrics.json" | head -1 | sed 's/.*: *//')"
done
