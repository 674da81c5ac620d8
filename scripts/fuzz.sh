#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/) and runs each for a while.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (default 60 s, all targets)
# FUZZ_RUNS=N stops a target after N executions if that comes first (0: no limit).
# Prints the executions of every target and writes them to $BUILD/fuzz-stats.tsv.
# A crash leaves its input in build-fuzz/crashes/; add it under tests/data/fuzz/ so the
# regression test replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER=${1:-60}
shift || true
RUNS=${FUZZ_RUNS:-0}
[ "$RUNS" -gt 0 ] || RUNS=-1
BUILD=${FUZZ_BUILD:-build-fuzz}
if ! command -v clang++ >/dev/null; then echo "fuzz: clang++ not installed" >&2; exit 77; fi
(
  flock 9
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    CC=clang CXX=clang++ cmake -S . -B "$BUILD" -DBIPED_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  fi
  cmake --build "$BUILD" -j2 --target fuzz_all >/dev/null
) 9>/tmp/biped-build.lock
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in tests/fuzz/fuzz_*.cc; do targets+=("$(basename "$f" .cc)"); done
fi
mkdir -p "$BUILD/crashes"
stats="$BUILD/fuzz-stats.tsv"
printf 'target\texecutions\tseconds\texec_per_s\tcorpus\n' >"$stats"
for t in "${targets[@]}"; do
  name=${t#fuzz_}
  work="$BUILD/corpus/$name"
  mkdir -p "$work"
  cp -n tests/fuzz/corpus/"$name"/* "$work"/ 2>/dev/null || true
  log="$BUILD/$t.log"
  start=$(date +%s%N)
  if ! "$BUILD/fuzz/$t" -max_total_time="$SECONDS_PER" -runs="$RUNS" -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$BUILD/crashes/$t-" "$work" >"$log" 2>&1; then
    echo "fuzz: $t FOUND A CRASH (see $log and $BUILD/crashes/)" >&2
    tail -30 "$log" >&2
    exit 1
  fi
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  corpus=$(ls "$work" | wc -l)
  printf '%s\t%s\t%d.%03d\t%d\t%s\n' "$t" "$execs" $((ms / 1000)) $((ms % 1000)) \
    $(( execs * 1000 / (ms > 0 ? ms : 1) )) "$corpus" >>"$stats"
  echo "fuzz: $t: $execs executions in $((ms / 1000)) s, no crash (corpus $corpus inputs)"
done
