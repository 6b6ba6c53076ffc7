#!/usr/bin/env bash
# Side-by-side implicit-domain meshing benchmark (the manual's "Implicit
# Function" table): Tessa (bench_mesh_implicit) and, when it was built, CGAL
# Mesh_3 (bench_cgal_mesh_implicit) mesh the unit sphere with facet_angle 30,
# cell_radius_edge_ratio 2 and facet_size = cell_size = s, refinement only, on
# one thread, each library in its own process so that peak RSS belongs to one
# library. Builds nothing.
#
#   bench/run_mesh_implicit.sh [BUILD_DIR]     (default: <repo>/build/bench)
#
# Environment:
#   BENCH_SIZES         sizes s (default "0.2 0.1 0.05 0.025 0.0125")
#   BENCH_REPEAT        runs of each program per size (default 3)
#   BENCH_REPEAT_LARGE  runs per size below BENCH_LARGE_BELOW (default 1: CGAL
#                       takes minutes at 0.0125)
#   BENCH_LARGE_BELOW   (default 0.02)
#   BENCH_EXTRA_ARGS    passed to both programs, e.g. "--facet-distance 0.01"
#   BENCH_MESHCHECK=1   also write both meshes at size BENCH_MESHCHECK_SIZE
#                       (default 0.05; untimed, in the first run) and print
#                       what BENCH_MESHCHECK_TOOL (default
#                       ../shared/tools/meshcheck.py beside the checkout, run with
#                       /usr/bin/python3 and --sphere 1) says of them.
#
# The programs run alternately (tessa, cgal, tessa, cgal, ...) and the table
# shows medians; the speed ratio is the median of the ratios of runs made back
# to back (each pair saw about the same machine), as in run_triangulation.sh.
#
# Columns: vertices, boundary facets, cells in the complex, seconds (wall time
# of the meshing call), vertices/s (wall, and from CPU time, which tells
# whether the machine was busy), bytes/vertex (peak RSS growth / vertices).
# The ratio row puts tessa/cgal in each count column, the speed ratio
# (tessa v/s / cgal v/s) under vertices/s and the memory ratio under
# bytes/vertex, then the goals: speed >= 5 at s = 0.025, vertices within
# +-10% of CGAL's, memory <= 1.
set -u

script_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build_dir=${1:-"$script_dir/../build/bench"}
read -r -a sizes <<<"${BENCH_SIZES:-0.2 0.1 0.05 0.025 0.0125}"
repeat=${BENCH_REPEAT:-3}
repeat_large=${BENCH_REPEAT_LARGE:-1}
large_below=${BENCH_LARGE_BELOW:-0.02}
read -r -a extra <<<"${BENCH_EXTRA_ARGS:-}"
meshcheck=${BENCH_MESHCHECK:-0}
check_size=${BENCH_MESHCHECK_SIZE:-0.05}
check_tool=${BENCH_MESHCHECK_TOOL:-"$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/../shared/tools/meshcheck.py"}
python=/usr/bin/python3

tessa_bin="$build_dir/bench_mesh_implicit"
cgal_bin="$build_dir/bench_cgal_mesh_implicit"
if [[ ! -x "$tessa_bin" && ! -x "$cgal_bin" ]]; then
  echo "run_mesh_implicit.sh: no benchmark binaries in '$build_dir' (build the bench targets first)" >&2
  exit 2
fi
[[ -x "$tessa_bin" ]] || echo "note: $tessa_bin not built; CGAL only" >&2
[[ -x "$cgal_bin" ]] || echo "note: $cgal_bin not built (CGAL not found); Tessa only" >&2

mesh_dir=""
if [[ "$meshcheck" == 1 ]]; then
  mesh_dir=$(mktemp -d "${TMPDIR:-/tmp}/run_mesh_implicit.XXXXXX")
  trap 'rm -rf "$mesh_dir"' EXIT
fi

# Numeric comparisons of sizes given as text ("0.05" == "5e-2").
num_lt() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 < b + 0) }'; }
num_eq() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a + 0 == b + 0) }'; }

status=0
results=()   # one key=value line per run
checked=()   # lib=path of the meshes written for meshcheck
for s in "${sizes[@]}"; do
  n=$repeat
  if num_lt "$s" "$large_below"; then n=$repeat_large; fi
  for ((rep = 1; rep <= n; ++rep)); do
    for bin in "$tessa_bin" "$cgal_bin"; do
      [[ -x "$bin" ]] || continue
      lib=tessa
      [[ "$bin" == "$cgal_bin" ]] && lib=cgal
      args=(--shape sphere --size "$s" --facet-angle 30 --radius-edge 2 "${extra[@]}")
      if [[ -n "$mesh_dir" && $rep == 1 ]] && num_eq "$s" "$check_size"; then
        args+=(--out "$mesh_dir/$lib.mesh")
        checked+=("$lib=$mesh_dir/$lib.mesh")
      fi
      echo "running $(basename "$bin") ${args[*]}  ($rep/$n)" >&2
      # One thread: Tessa reads TESSA_NUM_THREADS; CGAL runs Sequential_tag.
      if line=$(TESSA_NUM_THREADS=1 "$bin" "${args[@]}" | grep '^lib='); then
        results+=("$line")
      else
        echo "run_mesh_implicit.sh: $(basename "$bin") failed for size $s" >&2
        status=1
      fi
    done
  done
done

printf '%s\n' "${results[@]}" | awk -f "$script_dir/bench_stats.awk" -f <(printf '%s\n' '
  function ratio(a, b) { return b > 0 ? a / b : 0 }
  NF == 0 { next }
  {
    s = field($0, "size"); l = field($0, "lib")
    if (!(s in seen)) { seen[s] = 1; order[++ns] = s }
    k = s SUBSEP l
    r = ++runs[s, l]
    vps[k, r] = field($0, "vertices_per_second")
    cpu = field($0, "cpu_seconds")
    cvps[k, r] = cpu > 0 ? field($0, "vertices") / cpu : 0
    sec[k, r] = field($0, "seconds")
    bpv[k, r] = field($0, "bytes_per_vertex")
    nv[k, r] = field($0, "vertices"); nf[k, r] = field($0, "facets"); nc[k, r] = field($0, "cells")
    if (l == "cgal" && runs[s, "tessa"] >= r) {
      pair[s, r] = ratio(vps[s SUBSEP "tessa", r], vps[k, r])
      npair[s] = r
    }
    have[s, l] = 1
  }
  END {
    printf "%-8s %-6s %10s %9s %10s %9s %11s %11s %12s  %s\n", "s", "lib", "vertices", "facets", "cells",
           "seconds", "vertices/s", "cpu v/s", "bytes/vertex", "runs"
    for (i = 1; i <= ns; ++i) {
      s = order[i]
      for (j = 1; j <= 2; ++j) {
        l = (j == 1 ? "tessa" : "cgal")
        if (!have[s, l]) continue
        k = s SUBSEP l; m = runs[s, l]
        V[l] = median(nv, k, m); F[l] = median(nf, k, m); C[l] = median(nc, k, m)
        S[l] = median(sec, k, m); P[l] = median(vps, k, m); B[l] = median(bpv, k, m)
        printf "%-8s %-6s %10d %9d %10d %9.3f %11.0f %11.0f %12.1f  %d\n", s, l, V[l], F[l], C[l], S[l], P[l],
               median(cvps, k, m), B[l], m
      }
      if (!(have[s, "tessa"] && have[s, "cgal"])) continue
      speed = npair[s] ? median(pair, s, npair[s]) : 0
      vr = ratio(V["tessa"], V["cgal"]); mem = ratio(B["tessa"], B["cgal"])
      verdict = sprintf("vertices %s +-10%%, memory %s 1", (vr >= 0.9 && vr <= 1.1 ? "within" : "OUTSIDE"),
                        (mem <= 1 ? "<=" : ">"))
      if (s + 0 == 0.025) verdict = sprintf("speed %s 5x, %s", (speed >= 5 ? ">=" : "<"), verdict)
      printf "%-8s %-6s %9.3fx %8.3fx %9.3fx %9s %10.2fx %11s %11.2fx  %s\n", s, "ratio", vr,
             ratio(F["tessa"], F["cgal"]), ratio(C["tessa"], C["cgal"]), "", speed, "", mem, verdict
      ratios = 1
    }
    if (ratios)
      print "ratio rows: counts and memory = tessa/cgal (medians); speed = median over back-to-back pairs of tessa/cgal vertices per second; goal speed >= 5x at s = 0.025"
  }')

if ((${#checked[@]})); then
  for entry in "${checked[@]}"; do
    lib=${entry%%=*}
    file=${entry#*=}
    if [[ ! -s "$file" ]]; then
      echo "meshcheck s=$check_size $lib: no mesh written" >&2
      status=1
      continue
    fi
    "$python" "$script_dir/meshcheck_summary.py" "$check_tool" "s=$check_size $(printf %-5s "$lib")" "$file" \
      --sphere 1 || status=1
  done
fi
exit $status
