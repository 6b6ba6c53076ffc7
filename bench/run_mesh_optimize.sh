#!/usr/bin/env bash
# Side-by-side mesh optimization benchmark: Tessa (bench_mesh_optimize) and,
# when it was built, CGAL Mesh_3 (bench_cgal_mesh_optimize) mesh each case by
# refinement, then run the default optimization, perturbation then exudation
# (Tessa's exudes first too), on one thread, each library in its own process.
# Builds nothing.
#
#   bench/run_mesh_optimize.sh [BUILD_DIR]     (default: <repo>/build/bench)
#
# Cases (bench/bench_optimize.hpp):
#   sphere        the unit sphere, facet_angle 30, cell_radius_edge_ratio 2,
#                 facet_size = cell_size = s (BENCH_SPHERE_SIZE, default 0.05:
#                 about 25k vertices).
#   torus_sphere  the manual's torus + sphere multi-domain (every sign vector
#                 but "++"; Tessa's built-in shape torus_sphere) with the
#                 manual's criteria: facet angle 30, size s, distance s/10,
#                 radius-edge 2, cell size 2s (BENCH_TORUS_SPHERE_SIZE, default
#                 0.2, the manual's).
#
# Tessa runs make_mesh with its default MeshOptions (the optimizers inside
# make_mesh, the user-facing path; its per-optimizer seconds come from
# mesh.optimization). CGAL runs make_mesh_3 with no_perturb/no_exude/no_odt/
# no_lloyd, then perturb_mesh_3 and exude_mesh_3 with make_mesh_3's defaults
# (sliver_bound 0, time_limit = the refinement's wall time), timed apart.
# While Tessa's optimizers are not built its rows say "optimize: not
# available" and show the refinement only.
#
# Environment:
#   BENCH_CASES              cases (default "sphere torus_sphere")
#   BENCH_SPHERE_SIZE        s of the sphere case (default 0.05)
#   BENCH_TORUS_SPHERE_SIZE  s of the torus_sphere case (default 0.2)
#   BENCH_REPEAT             runs of each program per case (default 3)
#   BENCH_TESSA_ARGS         passed to bench_mesh_optimize only, e.g.
#                            "--separate" (standalone perturb_mesh/exude_mesh),
#                            "--perturb-sliver-bound 12", "--exude-time-limit 1",
#                            "--odt", "--no-optimize" (see its --help)
#   BENCH_CGAL_ARGS          passed to bench_cgal_mesh_optimize only (the same
#                            optimizer options but --separate)
#   BENCH_MESHCHECK=1        also write every final mesh in the first run
#                            (untimed) and print what BENCH_MESHCHECK_TOOL
#                            (default ../shared/tools/meshcheck.py beside the
#                            checkout, run with /usr/bin/python3, --sphere 1 for
#                            the sphere) says of it: dihedral min/max, share of
#                            tetrahedra under 10 degrees, validity, closure.
#
# The programs run alternately (tessa, cgal, tessa, cgal, ...) and the tables
# show medians; the time ratio is the median of the ratios of runs made back
# to back (each pair saw about the same machine), as in run_mesh_implicit.sh.
#
# Table 1: vertices, tetrahedra in the complex, seconds of refinement, of
# Tessa's first exudation (before the perturbation; ExuderOptions::pre_exude,
# BENCH_TESSA_ARGS=--no-pre-exude turns it off), perturbation, exudation and
# of the whole optimization, then the dihedral
# angles (degrees, all six of every tetrahedron in the complex) of the final
# mesh: min, max, and the share of tetrahedra with one under 10 degrees, and
# how the optimizers ran ("ok (make_mesh)", "ok (separate)"). The
# ratio row gives optimize seconds tessa/cgal and the goals: Tessa's minimum
# dihedral angle >= CGAL's, and >= 15 where CGAL's is under 15; Tessa's
# optimization time <= 1/3 of CGAL's.
# Tessa's refine seconds are make_mesh's wall time less mesh.times.optimize;
# CGAL's the wall time of the refining make_mesh_3.
# Table 2: min / max / share < 10 after each stage, and why each optimizer
# stopped (Tessa's default mode knows only the minimum, from
# mesh.optimization; BENCH_TESSA_ARGS=--separate measures every stage). Then
# the histograms of the final meshes (first run; 10-degree bins, all six
# angles).
set -u

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build_dir=${1:-"$script_dir/../build/bench"}
read -r -a cases <<<"${BENCH_CASES:-sphere torus_sphere}"
sphere_size=${BENCH_SPHERE_SIZE:-0.05}
torus_sphere_size=${BENCH_TORUS_SPHERE_SIZE:-0.2}
repeat=${BENCH_REPEAT:-3}
read -r -a tessa_extra <<<"${BENCH_TESSA_ARGS:-}"
read -r -a cgal_extra <<<"${BENCH_CGAL_ARGS:-}"
meshcheck=${BENCH_MESHCHECK:-0}
check_tool=${BENCH_MESHCHECK_TOOL:-"$(cd "$script_dir/.." && pwd)/../shared/tools/meshcheck.py"}
python=/usr/bin/python3

tessa_bin="$build_dir/bench_mesh_optimize"
cgal_bin="$build_dir/bench_cgal_mesh_optimize"
if [[ ! -x "$tessa_bin" && ! -x "$cgal_bin" ]]; then
  echo "run_mesh_optimize.sh: no benchmark binaries in '$build_dir' (build the bench targets first)" >&2
  exit 2
fi
[[ -x "$tessa_bin" ]] || echo "note: $tessa_bin not built; CGAL only" >&2
[[ -x "$cgal_bin" ]] || echo "note: $cgal_bin not built (CGAL not found); Tessa only" >&2

mesh_dir=""
if [[ "$meshcheck" == 1 ]]; then
  mesh_dir=$(mktemp -d "${TMPDIR:-/tmp}/run_mesh_optimize.XXXXXX")
  trap 'rm -rf "$mesh_dir"' EXIT
fi

status=0
results=()   # one key=value line per run
checked=()   # case:lib:path of the meshes written for meshcheck
for c in "${cases[@]}"; do
  case "$c" in
    sphere) s=$sphere_size ;;
    torus_sphere) s=$torus_sphere_size ;;
    *) echo "run_mesh_optimize.sh: unknown case '$c'" >&2; exit 2 ;;
  esac
  for ((rep = 1; rep <= repeat; ++rep)); do
    for bin in "$tessa_bin" "$cgal_bin"; do
      [[ -x "$bin" ]] || continue
      lib=tessa
      extra=("${tessa_extra[@]}")
      if [[ "$bin" == "$cgal_bin" ]]; then
        lib=cgal
        extra=("${cgal_extra[@]}")
      fi
      args=(--case "$c" --size "$s" "${extra[@]}")
      if [[ -n "$mesh_dir" && $rep == 1 ]]; then
        args+=(--out "$mesh_dir/$c.$lib.mesh")
        checked+=("$c:$lib:$mesh_dir/$c.$lib.mesh")
      fi
      echo "running $(basename "$bin") ${args[*]}  ($rep/$repeat)" >&2
      # One thread: Tessa reads TESSA_NUM_THREADS; CGAL runs Sequential_tag.
      if line=$(TESSA_NUM_THREADS=1 "$bin" "${args[@]}" | grep '^lib='); then
        results+=("$line")
      else
        echo "run_mesh_optimize.sh: $(basename "$bin") failed for case $c" >&2
        status=1
      fi
    done
  done
done

printf '%s\n' "${results[@]}" | awk -f "$script_dir/bench_stats.awk" -f <(printf '%s\n' '
  function num(x) { return x != "" && x != "na" }
  # Median over the runs of field f of case c and library l; "" when no run has it.
  function med(c, l, f,    k) { k = c SUBSEP l SUBSEP f; return cnt[k] ? median(val, k, cnt[k]) : "" }
  function fmt(spec, x) { return x == "" ? "n/a" : sprintf(spec, x) }
  NF == 0 { next }
  {
    c = field($0, "case"); l = field($0, "lib")
    if (!(c in seen)) { seen[c] = 1; order[++nc] = c }
    r = ++runs[c, l]; have[c, l] = 1
    nf = split("vertices cells refine_seconds pre_exude_seconds perturb_seconds exude_seconds optimize_seconds min_dihedral max_dihedral share_below_10", keys, " ")
    for (i = 1; i <= nf; ++i) collect(c, l, keys[i], field($0, keys[i]))
    for (j = 1; j <= 6; ++j) {
      st = stage[j]
      for (i = 1; i <= 3; ++i) collect(c, l, st "_" q[i], field($0, st "_" q[i]))
    }
    if (r == 1) {
      status[c, l] = field($0, "optimize"); mode[c, l] = field($0, "mode")
      hist[c, l] = field($0, "histogram"); size[c] = field($0, "size")
      for (j = 2; j <= 6; ++j) stop[c, l, stage[j]] = field($0, stage[j] "_stop")
    }
    opt[c, l, r] = field($0, "optimize_seconds")
    if (l == "cgal" && runs[c, "tessa"] >= r && num(opt[c, "tessa", r]) && num(opt[c, l, r]) && opt[c, l, r] + 0 > 0)
      pair[c, ++npair[c]] = opt[c, "tessa", r] / opt[c, l, r]
  }
  function collect(c, l, f, x,    k) { if (!num(x)) return; k = c SUBSEP l SUBSEP f; val[k, ++cnt[k]] = x + 0 }
  BEGIN {
    split("refine odt lloyd pre_exude perturb exude", stage, " ")
    split("min_dihedral max_dihedral share_below_10", q, " ")
  }
  END {
    printf "%-12s %-6s %9s %9s %9s %9s %9s %9s %9s %8s %8s %9s %4s  %s\n", "case", "lib", "vertices", "cells",
           "refine s", "pre-ex s", "perturb s", "exude s", "optim s", "min dih", "max dih", "share<10", "runs", "optimize"
    for (i = 1; i <= nc; ++i) {
      c = order[i]
      for (j = 1; j <= 2; ++j) {
        l = (j == 1 ? "tessa" : "cgal")
        if (!have[c, l]) continue
        printf "%-12s %-6s %9s %9s %9s %9s %9s %9s %9s %8s %8s %9s %4d  %s\n", c, l, fmt("%d", med(c, l, "vertices")),
               fmt("%d", med(c, l, "cells")), fmt("%.3f", med(c, l, "refine_seconds")),
               fmt("%.3f", med(c, l, "pre_exude_seconds")), fmt("%.3f", med(c, l, "perturb_seconds")), fmt("%.3f", med(c, l, "exude_seconds")),
               fmt("%.3f", med(c, l, "optimize_seconds")), fmt("%.2f", med(c, l, "min_dihedral")),
               fmt("%.2f", med(c, l, "max_dihedral")), fmt("%.5f", med(c, l, "share_below_10")), runs[c, l],
               (status[c, l] == "not_available" ? "optimize: not available" : status[c, l]) " (" mode[c, l] ")"
      }
      if (!(have[c, "tessa"] && have[c, "cgal"])) continue
      tmin = med(c, "tessa", "min_dihedral"); cmin = med(c, "cgal", "min_dihedral")
      if (status[c, "tessa"] != "ok" || status[c, "cgal"] != "ok") {
        printf "%-12s %-6s %s\n", c, "ratio", "n/a: optimize " status[c, "tessa"] " (tessa), " status[c, "cgal"] " (cgal)"
        continue
      }
      ratio = npair[c] ? median(pair, c, npair[c]) : ""
      target = cmin < 15 ? 15 : cmin
      printf "%-12s %-6s %59s %9s  goals: min dihedral %.2f vs >= %.2f (CGAL %.2f%s): %s; optimize time <= 1/3: %s\n",
             c, "ratio", "", fmt("%.3fx", ratio), tmin, target, cmin, (cmin < 15 ? " < 15" : ""),
             (tmin >= target ? "met" : "MISSED"), (ratio != "" && ratio <= 1 / 3 ? "met" : "MISSED")
    }
    print "ratio rows: optimize seconds tessa/cgal = median over back-to-back pairs; goals: tessa min dihedral >= cgal, and >= 15 where cgal < 15; tessa optimize time <= 1/3 of cgal"

    printf "\n%-12s %-6s %-9s %8s %8s %9s  %s\n", "case", "lib", "after", "min dih", "max dih", "share<10", "stop (first run)"
    for (i = 1; i <= nc; ++i) {
      c = order[i]
      for (j = 1; j <= 2; ++j) {
        l = (j == 1 ? "tessa" : "cgal")
        if (!have[c, l]) continue
        for (k = 1; k <= 6; ++k) {
          st = stage[k]
          if (k > 1 && stop[c, l, st] == "off") continue
          printf "%-12s %-6s %-9s %8s %8s %9s  %s\n", c, l, st, fmt("%.2f", med(c, l, st "_min_dihedral")),
                 fmt("%.2f", med(c, l, st "_max_dihedral")), fmt("%.5f", med(c, l, st "_share_below_10")),
                 (k > 1 ? stop[c, l, st] : "")
        }
      }
    }

    for (i = 1; i <= nc; ++i) {
      c = order[i]
      printf "\ndihedral histogram, %s s=%s (final mesh, first run; all six angles of each tetrahedron)\n", c, size[c]
      printf "%-9s %10s %7s %10s %7s\n", "degrees", "tessa", "%", "cgal", "%"
      for (j = 1; j <= 2; ++j) {
        l = (j == 1 ? "tessa" : "cgal")
        n[l] = split(have[c, l] ? hist[c, l] : "", bins, ",")
        tot[l] = 0
        for (b = 1; b <= n[l]; ++b) { h[l, b] = bins[b]; tot[l] += bins[b] }
      }
      for (b = 1; b <= 18; ++b) {
        line = sprintf("%3d-%-5d", 10 * (b - 1), 10 * b)
        for (j = 1; j <= 2; ++j) {
          l = (j == 1 ? "tessa" : "cgal")
          if (n[l] >= b && tot[l] > 0) line = line sprintf(" %10d %6.2f%%", h[l, b], 100 * h[l, b] / tot[l])
          else line = line sprintf(" %10s %7s", "-", "")
        }
        print line
      }
    }
  }')

if ((${#checked[@]})); then
  echo
  for entry in "${checked[@]}"; do
    c=${entry%%:*}
    rest=${entry#*:}
    lib=${rest%%:*}
    file=${rest#*:}
    if [[ ! -s "$file" ]]; then
      echo "meshcheck $c $lib: no mesh written" >&2
      status=1
      continue
    fi
    margs=()
    [[ "$c" == sphere ]] && margs=(--sphere 1)
    "$python" "$script_dir/meshcheck_summary.py" "$check_tool" "$c $(printf %-5s "$lib")" "$file" \
      "${margs[@]}" || status=1
  done
fi
exit $status
