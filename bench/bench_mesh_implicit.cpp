// Benchmark of Tessa's whole pipeline on an implicit domain (the manual's
// "Implicit Function" case): make_mesh on make_implicit_domain under facet and
// cell criteria, refinement only (no ODT, Lloyd, perturber or exuder), and one
// key=value line: counts, speed and peak memory per vertex.
// run_mesh_implicit.sh runs it next to bench_cgal_mesh_implicit, the same
// measurement for CGAL Mesh_3, in separate processes.
//
//   bench_mesh_implicit --shape sphere --size S [--facet-angle 30]
//       [--radius-edge 2] [--facet-distance D] [--out file.mesh]
//
// `seconds` is the wall time of the make_mesh call, the scope CGAL's
// make_mesh_3 is timed over (initial points, refinement, and here also the
// export to tessa::Mesh); the stage times Tessa measures itself are printed as
// extra fields (refine_seconds = mesh.times.refine).

#include <chrono>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "bench_implicit.hpp"
#include "tessa/tessa.hpp"

int main(int argc, char** argv) {
  const tessa_bench::ImplicitOptions options = tessa_bench::parse_mesh_options(argc, argv);
  const tessa_bench::Shape shape = options.shape;

  tessa_bench::ImplicitResult r;
  r.lib = "tessa";
  r.options = options;

  try {
    const std::unique_ptr<tessa::Domain> domain = tessa::make_implicit_domain(
        [shape](const tessa::Vec3& p) { return tessa_bench::shape_function(shape, p.x, p.y, p.z); },
        tessa::BoundingSphere{{0, 0, 0}, tessa_bench::kBoundingRadius},
        tessa_bench::kRelativeError);

    tessa::MeshCriteria criteria;
    criteria.facet.angle = options.facet_angle;
    criteria.facet.size = options.size;
    if (options.facet_distance > 0) criteria.facet.distance = options.facet_distance;
    criteria.cell.radius_edge_ratio = options.radius_edge;
    criteria.cell.size = options.size;

    // Threads: TESSA_NUM_THREADS (run_mesh_implicit.sh sets 1; the goal is
    // per thread).
    tessa::MeshOptions mesh_options;
    mesh_options.optimize = tessa::OptimizeOptions::none();

    r.rss_before = tessa_bench::current_rss_bytes();
    const double cpu0 = tessa_bench::process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria, mesh_options);
    r.seconds = tessa_bench::seconds_since(t0);
    r.cpu_seconds = tessa_bench::process_cpu_seconds() - cpu0;
    r.peak_rss = tessa_bench::peak_rss_bytes();  // before any untimed work below

    r.vertices = mesh.vertices.size();
    // Distinct vertices of the triangles and tetrahedra (as CGAL's side counts).
    r.complex_vertices =
        tessa_bench::count_used_vertices(mesh.vertices.size(), mesh.tetrahedra, mesh.triangles);
    r.facets = mesh.triangles.size();
    r.cells = mesh.tetrahedra.size();

    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "initialize_seconds=%.6f refine_seconds=%.6f total_seconds=%.6f stop=%s",
                  mesh.times.initialize, mesh.times.refine, mesh.times.total,
                  tessa::to_string(mesh.stop_reason));
    std::string extra = buf;
    if (!options.out.empty()) {
      tessa::write_medit(options.out, mesh);
      extra += " out=" + options.out;
    }
    tessa_bench::print_mesh_result(r, extra);
    return 0;
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "bench_mesh_implicit: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_mesh_implicit: %s\n", e.what());
    return 2;
  }
}
