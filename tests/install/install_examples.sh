#!/usr/bin/env bash
# Installs the built project to a temporary prefix, configures examples/ against it in
# a fresh directory (find_package(biped) only), builds the five examples and runs each
# to its stated output. Usage: install_examples.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1; build=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/examples" -B "$work/examples" -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/examples" -j2 >/dev/null
cd "$work"
fail() { echo "install_examples: $*" >&2; exit 1; }

out=$("$work/examples/balance_lqr")
echo "$out"
grep -q '^balanced: yes$' <<<"$out" || fail "balance_lqr did not balance"

out=$("$work/examples/train_evaluate")
echo "$out"
rate=$(sed -n 's/^success rate \([0-9.]*\) over 50 episodes.*/\1/p' <<<"$out")
[ -n "$rate" ] || fail "train_evaluate printed no success rate"
awk -v r="$rate" 'BEGIN { exit !(r >= 0.5) }' || fail "train_evaluate success $rate < 0.5"

out=$("$work/examples/identify_log" "$work/log.csv")
echo "$out"
k=$(sed -n 's/^ankle.stiffness = \([0-9.e+-]*\),.*/\1/p' <<<"$out")
c=$(sed -n 's/^ankle.damping = \([0-9.e+-]*\),.*/\1/p' <<<"$out")
awk -v k="$k" -v c="$c" 'BEGIN { exit !(k > 2.4 && k < 2.6 && c > 0.13 && c < 0.17) }' ||
  fail "identify_log: k=$k c=$c, truth 2.5 / 0.15"
out=$("$work/examples/push_episode")
echo "$out"
grep -q '^recovered: yes$' <<<"$out" || fail "push_episode: LQR did not recover from the push"
# The shipped policy, read around upright: three finite-difference gains and the verdict.
out=$("$work/examples/policy_gains" "$src/models/training/default_policy.qtable" "$src/models/paper_biped.yaml" 8.5)
echo "$out"
[ "$(grep -c '^step .* K = \[.*lag margin' <<<"$out")" = 3 ] && grep -q '^one linear law: \(yes\|no\)' <<<"$out" ||
  fail "policy_gains: no gains read from the shipped policy"
echo "install_examples: all five examples ran to their stated output"
