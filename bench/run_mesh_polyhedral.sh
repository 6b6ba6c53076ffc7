#!/usr/bin/env bash
# Side-by-side polyhedral-domain meshing benchmark (the manual's "Polyhedral
# Domains" section): Tessa (bench_mesh_polyhedral: read_surface,
# make_polyhedral_domain, make_mesh) and, when it was built, CGAL Mesh_3
# (bench_cgal_mesh_polyhedral: Polyhedral_mesh_domain_3 without features) mesh
# the surfaces of Debian's libcgal-demo data under the same criteria (the same
# absolute sizes), refinement and the default optimization timed apart, on
# one thread, each library in its own process. Builds nothing; extracts the
# data with scripts/cgal-data.sh (idempotent) when it is missing.
#
#   bench/run_mesh_polyhedral.sh [BUILD_DIR]     (default: <repo>/build/bench)
#
# Cases (facet angle 25 and radius-edge ratio 3, the manual's, throughout;
# sizes are absolute lengths, the models about 1.4 to 1.6 across):
#   elephant     elephant.off (2.8k triangles) with the manual's criteria:
#                facet size 0.15, facet distance 0.008, no cell size. A tiny
#                mesh (about 760 vertices, 0.1 s for CGAL): it checks the
#                manual's figures more than it measures speed.
#   bunny        bunny00.off (75k triangles), facet size = cell size 0.01,
#                facet distance 0.0005 (the manual's size / distance ratio
#                of about 20): about 150k vertices, 10 s of refinement for
#                CGAL (and up to as much again for each of its optimizers).
#   elephant_1m  refined_elephant.off (89k triangles), facet size = cell size
#                0.0032, facet distance 0.00016: about 1M vertices (0.0035
#                gave 790k for both libraries), minutes for CGAL (run once by
#                default: BENCH_REPEAT_LARGE).
# The sizes of the last two were chosen by CGAL's vertex counts: the
# vertices grow as size^-3 once the cell size binds.
#
# Tessa runs make_mesh with its default MeshOptions (the optimizers inside
# make_mesh; its refinement seconds are make_mesh's wall time less
# mesh.times.optimize). CGAL runs make_mesh_3 with no_perturb/no_exude, then
# perturb_mesh_3 and exude_mesh_3 with make_mesh_3's defaults (sliver_bound 0,
# time_limit = the refinement's wall time), timed apart. Neither domain has
# an error bound to match (both intersect the triangles themselves).
#
# Environment:
#   BENCH_CASES         cases (default "elephant bunny"; add elephant_1m)
#   BENCH_REPEAT        runs of each program per case (default 3)
#   BENCH_REPEAT_LARGE  runs for elephant_1m (default 1)
#   TESSA_DATA          the data cache (default <repo>/build/cgal-data, see
#                       scripts/cgal-data.sh)
#   BENCH_TESSA_ARGS    passed to bench_mesh_polyhedral only
#   BENCH_CGAL_ARGS     passed to bench_cgal_mesh_polyhedral only
#                       (e.g. "--no-optimize" for both: refinement only)
#   BENCH_LOG           a file to append every run's key=value line to (and
#                       the meshcheck lines), for figures the table leaves out
#   BENCH_MESHCHECK=0   skip the meshcheck step (default 1: both final meshes
#                       of each case are written in the first run, untimed,
#                       and BENCH_MESHCHECK_TOOL, default
#                       ../shared/tools/meshcheck.py beside the checkout, run
#                       with /usr/bin/python3 and --surface INPUT.off, gives
#                       the Hausdorff distance; it needs python3-scipy)
#
# The programs run alternately (tessa, cgal, tessa, cgal, ...) and the table
# shows medians; each ratio is the median of the ratios of runs made back to
# back (each pair saw about the same machine), as in run_mesh_implicit.sh.
#
# Columns per case: vertices of the final mesh, refinement seconds and
# vertices per second (vertices after refinement / its wall time), the
# default optimization's seconds, bytes per vertex (peak RSS growth over the
# whole meshing / final vertices), the dihedral angles of the final mesh (min,
# max, share of tetrahedra with one under 10 degrees; bench_implicit.hpp's
# measure for both), and the two-sided Hausdorff distance between the mesh's
# boundary and the input surface, relative to the input's bounding-box
# diagonal (meshcheck's sampled hausdorff_mesh_to_ref_rel and
# hausdorff_ref_to_mesh_rel, the larger). The ratio row gives tessa/cgal:
# vertices, refinement speed, optimization time, memory, Hausdorff. Goals:
# refinement speed >= 5x CGAL's on every case, >= 8x at 1M vertices (a case
# whose CGAL mesh has 500k vertices or more); memory per vertex <= CGAL's;
# Hausdorff <= CGAL's; the final min dihedral >= 15 (every input here is
# smooth) and >= CGAL's; optimization time <= 1/3 of CGAL's.
set -u

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$script_dir/.." && pwd)
build_dir=${1:-"$repo/build/bench"}
read -r -a cases <<<"${BENCH_CASES:-elephant bunny}"
repeat=${BENCH_REPEAT:-3}
repeat_large=${BENCH_REPEAT_LARGE:-1}
read -r -a tessa_extra <<<"${BENCH_TESSA_ARGS:-}"
read -r -a cgal_extra <<<"${BENCH_CGAL_ARGS:-}"
meshcheck=${BENCH_MESHCHECK:-1}
log=${BENCH_LOG:-}
check_tool=${BENCH_MESHCHECK_TOOL:-"$repo/../shared/tools/meshcheck.py"}
python=/usr/bin/python3

tessa_bin="$build_dir/bench_mesh_polyhedral"
cgal_bin="$build_dir/bench_cgal_mesh_polyhedral"
if [[ ! -x "$tessa_bin" && ! -x "$cgal_bin" ]]; then
  echo "run_mesh_polyhedral.sh: no benchmark binaries in '$build_dir' (build the bench targets first)" >&2
  exit 2
fi
[[ -x "$tessa_bin" ]] || echo "note: $tessa_bin not built; CGAL only" >&2
[[ -x "$cgal_bin" ]] || echo "note: $cgal_bin not built (CGAL not found); Tessa only" >&2

data_dir=$(bash "$repo/scripts/cgal-data.sh") || exit 2

mesh_dir=""
if [[ "$meshcheck" == 1 ]]; then
  mesh_dir=$(mktemp -d "${TMPDIR:-/tmp}/run_mesh_polyhedral.XXXXXX")
  trap 'rm -rf "$mesh_dir"' EXIT
fi

status=0
results=()   # one key=value line per run
checked=()   # case:lib:input:mesh of the meshes written for meshcheck
for c in "${cases[@]}"; do
  n=$repeat
  case "$c" in
    elephant)
      input=elephant.off
      criteria=(--facet-size 0.15 --facet-distance 0.008) ;;
    bunny)
      input=bunny00.off
      criteria=(--facet-size 0.01 --facet-distance 0.0005 --cell-size 0.01) ;;
    elephant_1m)
      input=refined_elephant.off
      criteria=(--facet-size 0.0032 --facet-distance 0.00016 --cell-size 0.0032)
      n=$repeat_large ;;
    *) echo "run_mesh_polyhedral.sh: unknown case '$c'" >&2; exit 2 ;;
  esac
  input="$data_dir/meshes/$input"
  for ((rep = 1; rep <= n; ++rep)); do
    for bin in "$tessa_bin" "$cgal_bin"; do
      [[ -x "$bin" ]] || continue
      lib=tessa
      extra=("${tessa_extra[@]}")
      if [[ "$bin" == "$cgal_bin" ]]; then
        lib=cgal
        extra=("${cgal_extra[@]}")
      fi
      args=(--input "$input" --facet-angle 25 --radius-edge 3 "${criteria[@]}" "${extra[@]}")
      if [[ -n "$mesh_dir" && $rep == 1 ]]; then
        args+=(--out "$mesh_dir/$c.$lib.mesh")
        checked+=("$c:$lib:$input:$mesh_dir/$c.$lib.mesh")
      fi
      echo "running $(basename "$bin") ${args[*]}  ($rep/$n)" >&2
      # One thread: Tessa reads TESSA_NUM_THREADS; CGAL runs Sequential_tag.
      if line=$(TESSA_NUM_THREADS=1 "$bin" "${args[@]}" | grep '^lib='); then
        results+=("case=$c $line")
        [[ -n "$log" ]] && printf 'case=%s %s\n' "$c" "$line" >>"$log"
      else
        echo "run_mesh_polyhedral.sh: $(basename "$bin") failed for case $c" >&2
        status=1
      fi
    done
  done
done

# meshcheck: "meshcheck CASE LIB valid=... hausdorff_rel=..." per mesh.
checks=()
if ((${#checked[@]})); then
  for entry in "${checked[@]}"; do
    IFS=: read -r c lib input file <<<"$entry"
    if [[ ! -s "$file" ]]; then
      echo "meshcheck $c $lib: no mesh written" >&2
      status=1
      continue
    fi
    echo "meshcheck $c $lib ..." >&2
    line=$("$python" "$script_dir/meshcheck_summary.py" "$check_tool" "$c $lib" "$file" \
      --surface "$input") || status=1
    checks+=("$line")
    [[ -n "$log" ]] && printf '%s\n' "$line" >>"$log"
  done
fi

{
  printf '%s\n' "${results[@]}"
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
    hd[c, l] = field($0, "hausdorff_rel"); valid[c, l] = field($0, "valid")
    closed[c, l] = field($0, "closed_manifold")
    mline[++nm] = $0
    next
  }
  {
    c = field($0, "case"); l = field($0, "lib")
    if (!(c in seen)) { seen[c] = 1; order[++nc] = c }
    r = ++runs[c, l]; have[c, l] = 1
    nk = split("vertices refine_vertices refine_seconds vertices_per_second optimize_seconds bytes_per_vertex min_dihedral max_dihedral share_below_10", keys, " ")
    for (i = 1; i <= nk; ++i) collect(c, l, keys[i], field($0, keys[i]))
    if (r == 1) { input[c] = field($0, "input"); status[c, l] = field($0, "optimize") }
    vps[c, l, r] = field($0, "vertices_per_second"); opt[c, l, r] = field($0, "optimize_seconds")
    if (l == "cgal" && runs[c, "tessa"] >= r) {
      addpair(c, "speed", ratio(vps[c, "tessa", r], vps[c, l, r]))
      if (num(opt[c, "tessa", r]) && num(opt[c, l, r])) addpair(c, "optimize", ratio(opt[c, "tessa", r], opt[c, l, r]))
    }
  }
  END {
    hdr = sprintf("%-12s %-6s %9s %9s %11s %9s %9s %8s %8s %9s %10s %4s  %s", "case", "lib", "vertices", "refine s",
                  "refine v/s", "optim s", "bytes/v", "min dih", "max dih", "share<10", "hausdorff", "runs", "check")
    print hdr
    for (i = 1; i <= nc; ++i) {
      c = order[i]
      for (j = 1; j <= 2; ++j) {
        l = (j == 1 ? "tessa" : "cgal")
        if (!have[c, l]) continue
        chk = ((c, l) in valid) ? "valid=" valid[c, l] " closed=" closed[c, l] : "-"
        if (status[c, l] != "ok") chk = chk " optimize=" status[c, l]
        printf "%-12s %-6s %9s %9s %11s %9s %9s %8s %8s %9s %10s %4d  %s\n", c, l, fmt("%d", med(c, l, "vertices")),
               fmt("%.3f", med(c, l, "refine_seconds")), fmt("%.0f", med(c, l, "vertices_per_second")),
               fmt("%.3f", med(c, l, "optimize_seconds")), fmt("%.1f", med(c, l, "bytes_per_vertex")),
               fmt("%.2f", med(c, l, "min_dihedral")), fmt("%.2f", med(c, l, "max_dihedral")),
               fmt("%.6f", med(c, l, "share_below_10")), fmt("%.3e", hd[c, l]), runs[c, l], chk
      }
      if (!(have[c, "tessa"] && have[c, "cgal"])) continue
      speed = pmed(c, "speed"); optr = pmed(c, "optimize")
      mem = ratio(med(c, "tessa", "bytes_per_vertex"), med(c, "cgal", "bytes_per_vertex"))
      hr = ratio(hd[c, "tessa"], hd[c, "cgal"])
      printf "%-12s %-6s %9s %9s %11s %9s %9s %8s %8s %9s %10s\n", c, "ratio",
             fmt("%.3fx", ratio(med(c, "tessa", "vertices"), med(c, "cgal", "vertices"))), "", fmt("%.2fx", speed),
             fmt("%.3fx", optr), fmt("%.3fx", mem), "", "", "", fmt("%.3fx", hr)
      big = med(c, "cgal", "vertices") >= 500000
      want = big ? 8 : 5
      tmin = med(c, "tessa", "min_dihedral"); cmin = med(c, "cgal", "min_dihedral")
      target = cmin > 15 ? cmin : 15
      printf "%-12s goals: refinement speed %s >= %dx: %s; memory %s <= 1: %s; hausdorff %s <= 1: %s;\n", c,
             fmt("%.2fx", speed), want, (speed != "" && speed >= want ? "met" : "MISSED"),
             fmt("%.3f", mem), (mem != "" && mem <= 1 ? "met" : "MISSED"),
             fmt("%.3f", hr), (hr != "" && hr <= 1 ? "met" : "MISSED")
      printf "%-12s        min dihedral %s >= %.2f (15, CGAL %s): %s; optimize time %s <= 1/3: %s\n", c,
             fmt("%.2f", tmin), target, fmt("%.2f", cmin), (tmin != "" && tmin >= target ? "met" : "MISSED"),
             fmt("%.3fx", optr), (optr != "" && optr <= 1 / 3 ? "met" : "MISSED")
    }
    print "ratios: tessa/cgal; speed and optimize time = median over back-to-back pairs, the rest of medians; hausdorff relative to the input bounding-box diagonal"
    if (nm) print ""
    for (i = 1; i <= nm; ++i) print mline[i]
  }')
exit $status
