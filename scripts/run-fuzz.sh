#!/usr/bin/env bash
# Builds the libFuzzer target of every file reader (tests/fuzz, clang, ASan +
# UBSan) and runs each for a bounded time, one worker, on a scratch copy of its
# seeds (tests/fuzz/corpus/<reader>/ and the bad inputs tests/io/bad_<reader>/)
# so that the repository is left as it was. Fails on any finding: a crash, a
# sanitizer report, a leak, a timeout, too much memory. Usage:
#   bash scripts/run-fuzz.sh [BUILD_DIR]     (TESSA_FUZZ_SECONDS: per target, default 60)
# TESSA_FUZZ_SECONDS_<READER> (e.g. TESSA_FUZZ_SECONDS_SURFACE) sets one
# target's time.
# A finding is saved as BUILD_DIR/findings/<reader>-crash-... (or leak-,
# timeout-, oom-); replay it with BUILD_DIR/tests/fuzz/<reader>_fuzz FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-fuzz}
seconds=${TESSA_FUZZ_SECONDS:-60}
# The surface target covers four readers (OFF, STL, OBJ, PLY) in its one slot, the image
# target the four image formats.
readers=(medit surface image)

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DTESSA_FUZZ=ON -DTESSA_BUILD_TESTS=OFF -DTESSA_BUILD_EXAMPLES=OFF -DTESSA_BUILD_BENCH=OFF > /dev/null
cmake --build "$build" -j"$(nproc)" --target "${readers[@]/%/_fuzz}"

scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$build/findings"
for r in "${readers[@]}"; do
  mkdir "$scratch/$r" "$scratch/$r-bad"
  cp tests/fuzz/corpus/"$r"/* "$scratch/$r/"
  if [[ -d tests/io/bad_$r ]]; then cp tests/io/bad_"$r"/* "$scratch/$r-bad/"; fi
  own=TESSA_FUZZ_SECONDS_${r^^}
  t=${!own:-$seconds}
  echo "== $r: ${t}s"
  # New inputs go to the first folder; -timeout: seconds for one input.
  "$build/tests/fuzz/${r}_fuzz" -max_total_time="$t" -rss_limit_mb=2048 -timeout=10 -workers=1 \
    -dict=tests/fuzz/corpus/"$r".dict -artifact_prefix="$build/findings/$r-" \
    -print_final_stats=1 "$scratch/$r" "$scratch/$r-bad"
done
