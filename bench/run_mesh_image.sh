#!/usr/bin/env bash
# Side-by-side image-domain meshing benchmark (the manual's "3D Images"
# section): Tessa (bench_mesh_image: read_image, make_labeled_image_domain or
# make_gray_image_domain, make_mesh) and, when it was built, CGAL Mesh_3
# (bench_cgal_mesh_image: Labeled_mesh_domain_3's
# create_labeled_image_mesh_domain or create_gray_image_mesh_domain) mesh
# the same .inr files under the same criteria, refinement and the default
# optimization timed apart, on one thread, each library in its own process.
# Builds nothing; extracts CGAL's images with scripts/cgal-data.sh
# (idempotent) and writes the synthetic image once per run with
# bench_make_image into a temporary directory.
#
#   bench/run_mesh_image.sh [BUILD_DIR]     (default: <repo>/build/bench)
#
# Cases (facet angle 30 and radius-edge ratio 3 throughout; sizes in mm):
#   liver    liver.inr.gz (438 x 353 x 165 voxels of 0.62 x 0.62 x 1.33 mm,
#            uint8 labels) with the manual's mesh_3D_image criteria: facet
#            size 6, facet distance 4, cell size 8.
#   skull    skull_2.9.inr (64^3 float voxels of 3.9 x 3.9 x 3.7 mm), gray:
#            inside where the trilinear value is above 2.9, 0 beyond the
#            image, with the manual's mesh_3D_gray_image criteria: facet size
#            6, facet distance 2, cell size 8.
#   synth16, synth8, synth4
#            bench_make_image's labeled abdomen (512 x 512 x 172 voxels of
#            0.78 x 0.78 x 1.6 mm, the size and spacing of the 3D-IRCADb scans
#            of the manual's performance table; labels 1, 2, 3, 4, 127 with
#            triple lines and a cut by the image boundary) with facet size =
#            cell size = S for S = 16, 8, 4 and facet distance S / 4 (4, 2,
#            1 mm: above half the 1.6 mm slice spacing at every size, so that
#            neither library chases the voxel stairs of a label boundary,
#            and a finer approximation than the manual's liver's 4 at size 6).
#            synth4 is the largest case (about 130k vertices for CGAL).
#
# Tessa runs make_mesh with its default MeshOptions (the optimizers inside
# make_mesh; its refinement seconds are make_mesh's wall time less
# mesh.times.optimize). CGAL runs make_mesh_3 with no_perturb/no_exude, then
# perturb_mesh_3 and exude_mesh_3 with make_mesh_3's defaults (sliver_bound 0,
# time_limit = the refinement's wall time), timed apart. Both domains keep
# their default relative error bound (1e-3) and neither smooths the labels.
#
# Environment:
#   BENCH_CASES         cases (default "liver skull synth16 synth8 synth4")
#   BENCH_REPEAT        runs of each program per case (default 3)
#   BENCH_REPEAT_LARGE  runs for synth4 (default 1)
#   TESSA_DATA          the data cache (default <repo>/build/cgal-data, see
#                       scripts/cgal-data.sh)
#   BENCH_SYNTHETIC     an existing synthetic image to use instead of writing
#                       one (e.g. for a CGAL-only run without bench_make_image)
#   BENCH_TESSA_ARGS    passed to bench_mesh_image only
#   BENCH_CGAL_ARGS     passed to bench_cgal_mesh_image only
#                       (e.g. "--no-optimize" for both: refinement only)
#   BENCH_LOG           a file to append every run's key=value line to (and
#                       the meshcheck lines), for figures the table leaves out
#   BENCH_MESHCHECK=0   skip the meshcheck step (default 1: both final meshes
#                       of each case are written in the first run, untimed,
#                       and BENCH_MESHCHECK_TOOL, default
#                       ../shared/tools/meshcheck.py beside the checkout, run
#                       with /usr/bin/python3, says whether each is valid)
#
# The programs run alternately (tessa, cgal, tessa, cgal, ...) and the table
# shows medians; each ratio is the median of the ratios of runs made back to
# back (each pair saw about the same machine), as in run_mesh_polyhedral.sh.
#
# Columns per case: vertices and tetrahedra of the final mesh, refinement
# seconds and vertices per second (vertices after refinement / its wall
# time), the default optimization's seconds, peak RSS (MiB) and bytes per
# vertex (peak RSS growth over the whole meshing / final vertices), the
# dihedral angles of the final mesh (min, max; bench_implicit.hpp's measure
# for both), the label agreement (share of tetrahedra whose centroid's voxel
# agrees with their subdomain; bench_image.hpp) and how the mesh's labels
# compare with the image's (exact, subset: a label too small to mesh, or
# foreign). The ratio row gives tessa/cgal: vertices, refinement time (CGAL's
# seconds / Tessa's: the speed-up), refinement speed, optimization time,
# memory per vertex. Goals: refinement >= 5x CGAL's speed at the largest case
# (synth4); memory per vertex <= CGAL's; the final min dihedral >= 15 and >=
# CGAL's on every case; labels exactly the image's values (no foreign label,
# and on the synthetic cases every label of the image).
set -u

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$script_dir/.." && pwd)
build_dir=${1:-"$repo/build/bench"}
read -r -a cases <<<"${BENCH_CASES:-liver skull synth16 synth8 synth4}"
repeat=${BENCH_REPEAT:-3}
repeat_large=${BENCH_REPEAT_LARGE:-1}
read -r -a tessa_extra <<<"${BENCH_TESSA_ARGS:-}"
read -r -a cgal_extra <<<"${BENCH_CGAL_ARGS:-}"
meshcheck=${BENCH_MESHCHECK:-1}
log=${BENCH_LOG:-}
check_tool=${BENCH_MESHCHECK_TOOL:-"$repo/../shared/tools/meshcheck.py"}
python=/usr/bin/python3

tessa_bin="$build_dir/bench_mesh_image"
cgal_bin="$build_dir/bench_cgal_mesh_image"
make_bin="$build_dir/bench_make_image"
if [[ ! -x "$tessa_bin" && ! -x "$cgal_bin" ]]; then
  echo "run_mesh_image.sh: no benchmark binaries in '$build_dir' (build the bench targets first)" >&2
  exit 2
fi
[[ -x "$tessa_bin" ]] || echo "note: $tessa_bin not built; CGAL only" >&2
[[ -x "$cgal_bin" ]] || echo "note: $cgal_bin not built (CGAL not found); Tessa only" >&2

data_dir=$(bash "$repo/scripts/cgal-data.sh") || exit 2

work_dir=$(mktemp -d "${TMPDIR:-/tmp}/run_mesh_image.XXXXXX")
trap 'rm -rf "$work_dir"' EXIT

# The synthetic image, written once (about 45 MB) when a case needs it.
synthetic=${BENCH_SYNTHETIC:-}
need_synthetic=0
skipped=0
for c in "${cases[@]}"; do [[ "$c" == synth* ]] && need_synthetic=1; done
if ((need_synthetic)) && [[ -z "$synthetic" ]]; then
  synthetic="$work_dir/synthetic.inr"
  echo "writing the synthetic image ..." >&2
  if [[ ! -x "$make_bin" ]] || ! "$make_bin" --out "$synthetic" >&2; then
    # The other cases still run; the exit status says something was left out.
    echo "run_mesh_image.sh: no synthetic image ($make_bin not built or failed; set BENCH_SYNTHETIC): skipping the synth cases" >&2
    kept=()
    for c in "${cases[@]}"; do [[ "$c" == synth* ]] || kept+=("$c"); done
    cases=("${kept[@]}")
    skipped=1
  fi
fi

status=$skipped
results=()   # one key=value line per run
checked=()   # case:lib:mesh of the meshes written for meshcheck
for c in "${cases[@]}"; do
  n=$repeat
  case "$c" in
    liver)
      input="$data_dir/images/liver.inr.gz"
      criteria=(--facet-size 6 --facet-distance 4 --cell-size 8) ;;
    skull)
      input="$data_dir/images/skull_2.9.inr"
      criteria=(--gray --iso 2.9 --value-outside 0 --facet-size 6 --facet-distance 2 --cell-size 8) ;;
    synth16 | synth8 | synth4)
      s=${c#synth}
      input=$synthetic
      criteria=(--facet-size "$s" --facet-distance "$(awk -v s="$s" 'BEGIN { print s / 4 }')"
                --cell-size "$s")
      [[ "$c" == synth4 ]] && n=$repeat_large ;;
    *) echo "run_mesh_image.sh: unknown case '$c'" >&2; exit 2 ;;
  esac
  for ((rep = 1; rep <= n; ++rep)); do
    for bin in "$tessa_bin" "$cgal_bin"; do
      [[ -x "$bin" ]] || continue
      lib=tessa
      extra=("${tessa_extra[@]}")
      if [[ "$bin" == "$cgal_bin" ]]; then
        lib=cgal
        extra=("${cgal_extra[@]}")
      fi
      args=(--input "$input" --facet-angle 30 --radius-edge 3 "${criteria[@]}" "${extra[@]}")
      if [[ "$meshcheck" == 1 && $rep == 1 ]]; then
        args+=(--out "$work_dir/$c.$lib.mesh")
        checked+=("$c:$lib:$work_dir/$c.$lib.mesh")
      fi
      echo "running $(basename "$bin") ${args[*]}  ($rep/$n)" >&2
      # One thread: Tessa reads TESSA_NUM_THREADS; CGAL runs Sequential_tag.
      if line=$(TESSA_NUM_THREADS=1 "$bin" "${args[@]}" | grep '^lib='); then
        results+=("case=$c $line")
        [[ -n "$log" ]] && printf 'case=%s %s\n' "$c" "$line" >>"$log"
      else
        echo "run_mesh_image.sh: $(basename "$bin") failed for case $c" >&2
        status=1
      fi
    done
  done
done

# meshcheck: "meshcheck CASE LIB valid=..." per mesh.
checks=()
if ((${#checked[@]})); then
  for entry in "${checked[@]}"; do
    IFS=: read -r c lib file <<<"$entry"
    if [[ ! -s "$file" ]]; then
      echo "meshcheck $c $lib: no mesh written" >&2
      status=1
      continue
    fi
    echo "meshcheck $c $lib ..." >&2
    line=$("$python" "$script_dir/meshcheck_summary.py" "$check_tool" "$c $lib" "$file") || status=1
    checks+=("$line")
    [[ -n "$log" ]] && printf '%s\n' "$line" >>"$log"
  done
fi

{
  ((${#results[@]})) && printf '%s\n' "${results[@]}"
  ((${#checks[@]})) && printf '%s\n' "${checks[@]}"
} | awk -f "$script_dir/bench_stats.awk" -f <(printf '%s\n' '
  function num(x) { return x != "" && x != "na" }
  function med(c, l, f,    k) { k = c SUBSEP l SUBSEP f; return cnt[k] ? median(val, k, cnt[k]) : "" }
  function collect(c, l, f, x,    k) { if (!num(x)) return; k = c SUBSEP l SUBSEP f; val[k, ++cnt[k]] = x + 0 }
  function fmt(spec, x) { return x == "" ? "n/a" : sprintf(spec, x) }
  function ratio(a, b) { return a != "" && b != "" && b + 0 > 0 ? a / b : "" }
  function pmed(c, f) { return npair[c, f] ? median(pair, c SUBSEP f, npair[c, f]) : "" }
  function addpair(c, f, x) { if (x != "") pair[c, f, ++npair[c, f]] = x }
  NF == 0 { next }
  $1 == "meshcheck" {
    c = $2; l = $3
    valid[c, l] = field($0, "valid"); mline[++nm] = $0
    next
  }
  {
    c = field($0, "case"); l = field($0, "lib")
    if (!(c in seen)) { seen[c] = 1; order[++nc] = c }
    r = ++runs[c, l]; have[c, l] = 1
    nk = split("vertices cells refine_seconds vertices_per_second optimize_seconds peak_rss_bytes bytes_per_vertex min_dihedral max_dihedral label_agreement", keys, " ")
    for (i = 1; i <= nk; ++i) collect(c, l, keys[i], field($0, keys[i]))
    if (r == 1) { status[c, l] = field($0, "optimize"); labels[c, l] = field($0, "labels") }
    else if (field($0, "labels") != labels[c, l]) labels[c, l] = labels[c, l] "/" field($0, "labels")
    vps[c, l, r] = field($0, "vertices_per_second"); opt[c, l, r] = field($0, "optimize_seconds")
    sec[c, l, r] = field($0, "refine_seconds")
    if (l == "cgal" && runs[c, "tessa"] >= r) {
      addpair(c, "speed", ratio(vps[c, "tessa", r], vps[c, l, r]))
      addpair(c, "time", ratio(sec[c, l, r], sec[c, "tessa", r]))
      if (num(opt[c, "tessa", r]) && num(opt[c, l, r])) addpair(c, "optimize", ratio(opt[c, "tessa", r], opt[c, l, r]))
    }
  }
  END {
    printf "%-8s %-6s %8s %9s %9s %10s %8s %8s %8s %8s %8s %9s %-7s %4s  %s\n", "case", "lib", "vertices", "tets",
           "refine s", "refine v/s", "optim s", "peak MiB", "bytes/v", "min dih", "max dih", "label agr", "labels",
           "runs", "check"
    largest = ""
    for (i = 1; i <= nc; ++i) if (order[i] == "synth4") largest = "synth4"
    if (largest == "") for (i = 1; i <= nc; ++i) if (order[i] ~ /^synth/) largest = order[i]
    for (i = 1; i <= nc; ++i) {
      c = order[i]
      for (j = 1; j <= 2; ++j) {
        l = (j == 1 ? "tessa" : "cgal")
        if (!have[c, l]) continue
        chk = ((c, l) in valid) ? "valid=" valid[c, l] : "-"
        if (status[c, l] != "ok") chk = chk " optimize=" status[c, l]
        peak = med(c, l, "peak_rss_bytes")
        printf "%-8s %-6s %8s %9s %9s %10s %8s %8s %8s %8s %8s %9s %-7s %4d  %s\n", c, l,
               fmt("%d", med(c, l, "vertices")), fmt("%d", med(c, l, "cells")),
               fmt("%.3f", med(c, l, "refine_seconds")), fmt("%.0f", med(c, l, "vertices_per_second")),
               fmt("%.3f", med(c, l, "optimize_seconds")), fmt("%.1f", peak == "" ? "" : peak / 1048576),
               fmt("%.1f", med(c, l, "bytes_per_vertex")), fmt("%.2f", med(c, l, "min_dihedral")),
               fmt("%.2f", med(c, l, "max_dihedral")), fmt("%.4f", med(c, l, "label_agreement")), labels[c, l],
               runs[c, l], chk
      }
      if (!(have[c, "tessa"] && have[c, "cgal"])) continue
      speed = pmed(c, "speed"); tr = pmed(c, "time"); optr = pmed(c, "optimize")
      mem = ratio(med(c, "tessa", "bytes_per_vertex"), med(c, "cgal", "bytes_per_vertex"))
      printf "%-8s %-6s %8s %9s %9s %10s %8s %8s %8s\n", c, "ratio",
             fmt("%.3fx", ratio(med(c, "tessa", "vertices"), med(c, "cgal", "vertices"))),
             fmt("%.3fx", ratio(med(c, "tessa", "cells"), med(c, "cgal", "cells"))), fmt("%.2fx", tr),
             fmt("%.2fx", speed), fmt("%.3fx", optr), "", fmt("%.3fx", mem)
      tmin = med(c, "tessa", "min_dihedral"); cmin = med(c, "cgal", "min_dihedral")
      target = cmin > 15 ? cmin : 15
      tl = labels[c, "tessa"]
      lab_ok = tl == "exact" || (tl == "subset" && c !~ /^synth/)
      line = sprintf("%-8s goals: min dihedral %s >= %.2f (15, CGAL %s): %s; memory %s <= 1: %s; labels %s: %s", c,
                     fmt("%.2f", tmin), target, fmt("%.2f", cmin), (tmin != "" && tmin >= target ? "met" : "MISSED"),
                     fmt("%.3f", mem), (mem != "" && mem <= 1 ? "met" : "MISSED"), tl, (lab_ok ? "met" : "MISSED"))
      if (c == largest)
        line = line sprintf("; speed %s >= 5x (largest case): %s", fmt("%.2fx", speed),
                            (speed != "" && speed >= 5 ? "met" : "MISSED"))
      print line
    }
    print "ratios: tessa/cgal but refine s (cgal/tessa: the speed-up); speed and times = median over back-to-back pairs, the rest of medians"
    print "label agr: share of tets whose centroid agrees with the image (labeled: nearest voxel = subdomain; gray: trilinear value > iso)"
    if (nm) print ""
    for (i = 1; i <= nm; ++i) print mline[i]
  }')
exit $status
