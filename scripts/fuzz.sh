#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (build-fuzz/) and runs each for a while.
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]   (default 60 s, all targets)
# A crash leaves its input in build-fuzz/crashes/; add it under tests/data/fuzz/ so the
# regression test replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER=${1:-60}
shift || true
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
for t in "${targets[@]}"; do
  name=${t#fuzz_}
  work="$BUILD/corpus/$name"
  mkdir -p "$work"
  cp -n tests/fuzz/corpus/"$name"/* "$work"/ 2>/dev/null || true
  log="$BUILD/$t.log"
  if ! "$BUILD/fuzz/$t" -max_total_time="$SECONDS_PER" -rss_limit_mb=2048 -print_final_stats=1 \
       -artifact_prefix="$BUILD/crashes/$t-" "$work" >"$log" 2>&1; then
    echo "fuzz: $t FOUND A CRASH (see $log and $BUILD/crashes/)" >&2
    tail -30 "$log" >&2
    exit 1
  fi
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $t: $execs executions in ${SECONDS_PER} s, no crash"
done
