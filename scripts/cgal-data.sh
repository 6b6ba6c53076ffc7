#!/usr/bin/env bash
# Extracts the CGAL demo data the benchmarks use (bench/run_mesh_polyhedral.sh
# and the coming image benchmark) from Debian's libcgal-demo archive into a
# cache directory outside git, and prints that directory. Idempotent: files
# already there are kept, the archive is read only when one is missing.
# Nothing of the data is committed (CGAL's data carries its own licences).
#
#   bash scripts/cgal-data.sh [DIR]
#
# DIR: the cache (default $TESSA_DATA, else <repo>/build/cgal-data, beside the
# build directory). The files keep the archive's layout below data/:
# DIR/meshes/elephant.off, DIR/images/liver.inr.gz, ...
# The archive: $CGAL_DATA_ARCHIVE, default /usr/share/doc/libcgal-dev/data.tar.gz
# (bash scripts/install-deps.sh --bench installs libcgal-demo, which ships it).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir=${1:-${TESSA_DATA:-"$repo/build/cgal-data"}}
archive=${CGAL_DATA_ARCHIVE:-/usr/share/doc/libcgal-dev/data.tar.gz}

# Paths inside the archive, below data/.
files=(
  meshes/elephant.off          # the manual's polyhedral example, 2.8k triangles
  meshes/bunny00.off           # 75k triangles
  meshes/refined_elephant.off  # 89k triangles
  meshes/patch-01.off meshes/patch-13.off meshes/patch-20.off
  meshes/patch-21.off meshes/patch-23.off meshes/patch-30.off
  meshes/horizons.off meshes/horizons-domain.off
  meshes/lion-head.off         # the manual's surface remeshing example
  images/liver.inr.gz images/skull_2.9.inr
)

missing=()
for f in "${files[@]}"; do
  [[ -s "$dir/$f" ]] || missing+=("data/$f")
done
if ((${#missing[@]})); then
  if [[ ! -r "$archive" ]]; then
    echo "cgal-data.sh: no '$archive' (apt-get install --no-install-recommends libcgal-demo, or bash scripts/install-deps.sh --bench)" >&2
    exit 2
  fi
  mkdir -p "$dir"
  # Into a temporary directory first, so that an interrupted run leaves no
  # truncated file that a later run would take as extracted.
  tmp=$(mktemp -d "$dir/.extract.XXXXXX")
  trap 'rm -rf "$tmp"' EXIT
  tar -xzf "$archive" -C "$tmp" "${missing[@]}"
  for f in "${missing[@]}"; do
    mkdir -p "$dir/$(dirname "${f#data/}")"
    mv "$tmp/$f" "$dir/${f#data/}"
  done
fi
echo "$dir"
