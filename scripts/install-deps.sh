#!/usr/bin/env bash
# Installs what Tessa needs to build and test, from Debian 12's packages only.
# Usage: bash scripts/install-deps.sh [--bench]   (--bench adds what the CGAL benchmarks need)
set -euo pipefail
pkgs=(cmake g++ make libgtest-dev libgmp-dev clang-format libmuparser-dev python3-meshio python3-numpy libcli11-dev zlib1g-dev libnifti2-dev)
# The readers' fuzz targets (scripts/run-fuzz.sh): clang, and the runtimes of
# -fsanitize=fuzzer,address,undefined (only recommended by clang, so named).
pkgs+=(clang libclang-rt-14-dev)
# The manual's surfaces for the polyhedral examples' tests (and the
# benchmarks): libcgal-demo's data archive, which scripts/cgal-data.sh unpacks
# (the package pulls libcgal-dev in; run-tests.sh builds no CGAL program).
pkgs+=(libcgal-demo)
# meshcheck.py --surface (the CLI tests' and the benchmarks' distance to the input).
pkgs+=(python3-scipy)
if [[ "${1:-}" == "--bench" ]]; then
  pkgs+=(libcgal-dev valgrind)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
