# Benchmarks print figures; they are not tests. Programs that link CGAL (GPL)
# build only when Debian's libcgal-dev is found and never reach the library.
add_executable(bench_triangulation bench_triangulation.cpp)
target_link_libraries(bench_triangulation PRIVATE tessa_internal)

# The CGAL peer of bench_triangulation (same points, same output fields):
# only when CGAL is installed, and linked to nothing of Tessa. CGAL's headers
# are not ours to keep warning-free, hence -Wno-error for this target alone.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(bench_cgal_triangulation bench_cgal_triangulation.cpp)
  target_link_libraries(bench_cgal_triangulation PRIVATE CGAL::CGAL)
  target_compile_options(bench_cgal_triangulation PRIVATE -Wno-error)
endif()
add_executable(bench_predicates bench_predicates.cpp)
target_link_libraries(bench_predicates PRIVATE tessa_internal)

# Implicit-domain meshing (the manual's "Implicit Function" table): Tessa's
# make_mesh and, when CGAL is installed, CGAL Mesh_3 on the same function and
# criteria (bench_implicit.hpp); run_mesh_implicit.sh runs both.
add_executable(bench_mesh_implicit bench_mesh_implicit.cpp)
target_link_libraries(bench_mesh_implicit PRIVATE tessa_internal)
if(CGAL_FOUND)
  add_executable(bench_cgal_mesh_implicit bench_cgal_mesh_implicit.cpp)
  target_link_libraries(bench_cgal_mesh_implicit PRIVATE CGAL::CGAL)
  target_compile_options(bench_cgal_mesh_implicit PRIVATE -Wno-error)
endif()

# Mesh optimization (perturbation and exudation after refinement): Tessa's
# make_mesh or standalone optimizers and, when CGAL is installed,
# perturb_mesh_3 and exude_mesh_3 with make_mesh_3's defaults, on the cases of
# bench_optimize.hpp; run_mesh_optimize.sh runs both.
add_executable(bench_mesh_optimize bench_mesh_optimize.cpp)
target_link_libraries(bench_mesh_optimize PRIVATE tessa_internal)
if(CGAL_FOUND)
  add_executable(bench_cgal_mesh_optimize bench_cgal_mesh_optimize.cpp)
  target_link_libraries(bench_cgal_mesh_optimize PRIVATE CGAL::CGAL)
  target_compile_options(bench_cgal_mesh_optimize PRIVATE -Wno-error)
endif()
