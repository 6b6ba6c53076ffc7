#!/usr/bin/env bash
# Configures, builds and runs every test. Usage:
#   bash scripts/run-tests.sh [BUILD_DIR]      (TESSA_SANITIZE=1 for ASan+UBSan)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
flags=(-DCMAKE_BUILD_TYPE=Release)
if [[ "${TESSA_SANITIZE:-0}" == 1 ]]; then
  flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DTESSA_SANITIZE=ON -DTESSA_BUILD_BENCH=OFF)
fi
# The manual's surfaces for the polyhedral examples (libcgal-demo's data).
data=$(bash scripts/cgal-data.sh "$build/cgal-data")
# The CGAL peers of bench/ take minutes to compile and are no test.
cmake -S . -B "$build" "${flags[@]}" -DTESSA_DATA_DIR="$data" -DTESSA_CGAL_BENCH=OFF > /dev/null
cmake --build "$build" -j"$(nproc)"
# Formatting is mechanical: every source file must be clang-format clean.
if command -v clang-format > /dev/null; then
  git ls-files '*.cpp' '*.hpp' | xargs -r clang-format --dry-run -Werror
fi
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
