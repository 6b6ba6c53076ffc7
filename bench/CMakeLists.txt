# Benchmarks print figures; they are not tests. Programs that link CGAL (GPL)
# build only when Debian's libcgal-dev is found and never reach the library.

# A Tessa benchmark program (private headers reachable).
function(tessa_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE tessa_internal)
endfunction()

# A CGAL peer: only when CGAL is installed, and linked to nothing of Tessa.
# CGAL's headers are not ours to keep warning-free, hence -Wno-error for these
# targets alone.
find_package(CGAL QUIET)
option(TESSA_CGAL_BENCH "Build the CGAL peers of the benchmarks when CGAL is found" ON)
function(cgal_bench name)
  if(CGAL_FOUND AND TESSA_CGAL_BENCH)
    add_executable(${name} ${name}.cpp)
    target_link_libraries(${name} PRIVATE CGAL::CGAL)
    target_compile_options(${name} PRIVATE -Wno-error)
  endif()
endfunction()

# Delaunay triangulation of 1M points (same points, same output fields).
tessa_bench(bench_triangulation)
cgal_bench(bench_cgal_triangulation)
tessa_bench(bench_predicates)
# The triangulation demo (was `tessa demo`): random points in the unit cube,
# counts, timing, validity and the predicates' exact-stage counts.
tessa_bench(bench_demo)
# The triangle AABB tree of the coming polyhedral oracle: build time and
# queries/s on a ~100k-triangle torus (a CGAL AABB_tree peer can sit beside it).
tessa_bench(bench_triangle_tree)
# The surface checks and repair on the same kind of torus (diagnose with and
# without the self-intersection search, repair of the torus inside out).
tessa_bench(bench_surface_check)
# Its surfaces are the tests' (tests/common/surfaces.hpp).
target_include_directories(bench_surface_check PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# Implicit-domain meshing (the manual's "Implicit Function" table): Tessa's
# make_mesh and CGAL Mesh_3 on the same function and criteria
# (bench_implicit.hpp); run_mesh_implicit.sh runs both.
tessa_bench(bench_mesh_implicit)
cgal_bench(bench_cgal_mesh_implicit)

# Mesh optimization (perturbation and exudation after refinement): Tessa's
# make_mesh or standalone optimizers and CGAL's perturb_mesh_3 and
# exude_mesh_3 with make_mesh_3's defaults, on the cases of
# bench_optimize.hpp; run_mesh_optimize.sh runs both.
tessa_bench(bench_mesh_optimize)
cgal_bench(bench_cgal_mesh_optimize)

# Polyhedral-domain meshing (the manual's "Polyhedral Domains" section): Tessa's
# make_polyhedral_domain and CGAL's Polyhedral_mesh_domain_3 on the same OFF
# surface (CGAL's demo data, scripts/cgal-data.sh) and criteria, refinement
# and default optimization timed apart (bench_polyhedral.hpp);
# run_mesh_polyhedral.sh runs both.
tessa_bench(bench_mesh_polyhedral)
cgal_bench(bench_cgal_mesh_polyhedral)
