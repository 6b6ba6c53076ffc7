#!/usr/bin/env bash
# Installs what Tessa needs to build and test, from Debian 12's packages only.
# Usage: bash scripts/install-deps.sh [--bench]   (--bench adds CGAL and its demo data for bench/)
set -euo pipefail
pkgs=(cmake g++ make libgtest-dev libgmp-dev clang-format libmuparser-dev python3-meshio python3-numpy libcli11-dev)
# The readers' fuzz targets (scripts/run-fuzz.sh): clang, and the runtimes of
# -fsanitize=fuzzer,address,undefined (only recommended by clang, so named).
pkgs+=(clang libclang-rt-14-dev)
if [[ "${1:-}" == "--bench" ]]; then
  # libcgal-demo ships the data the polyhedral and image benchmarks mesh
  # (scripts/cgal-data.sh extracts it).
  pkgs+=(libcgal-dev libcgal-demo valgrind)
  # meshcheck.py --surface (the polyhedral benchmark's Hausdorff distance).
  pkgs+=(python3-scipy)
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
