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

# Image-domain meshing (the manual's "3D Images" section): Tessa's
# make_labeled_image_domain / make_gray_image_domain and CGAL's
# Labeled_mesh_domain_3 image domains on the same .inr file (CGAL's liver and
# skull, scripts/cgal-data.sh, and the synthetic abdomen of bench_make_image)
# and criteria, refinement and default optimization timed apart
# (bench_image.hpp); run_mesh_image.sh runs both.
tessa_bench(bench_make_image)
tessa_bench(bench_mesh_image)
# Until the image readers (src/io) and domains (src/domain) are in the
# library, the two Tessa programs would not link: leave them out of `all`
# (building them by name still fails at the link) rather than break the build.
get_target_property(_tessa_sources tessa SOURCES)
list(FILTER _tessa_sources INCLUDE REGEX "image[^/]*\\.cpp$")
if(NOT _tessa_sources)
  message(STATUS "No image sources in the Tessa library yet: bench_make_image and "
                 "bench_mesh_image are not in `all`")
  set_target_properties(bench_make_image bench_mesh_image PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
cgal_bench(bench_cgal_mesh_image)
# CGAL::Image_3 is CGAL's ImageIO (zlib for .inr.gz).
if(TARGET bench_cgal_mesh_image)
  find_package(CGAL QUIET COMPONENTS ImageIO)
  if(TARGET CGAL::CGAL_ImageIO)
    target_link_libraries(bench_cgal_mesh_image PRIVATE CGAL::CGAL_ImageIO)
  else()
    message(STATUS "CGAL ImageIO not found: bench_cgal_mesh_image not built")
    set_target_properties(bench_cgal_mesh_image PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endif()
