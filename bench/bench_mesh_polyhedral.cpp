// Benchmark of Tessa's whole pipeline on a polyhedral domain (the manual's
// "Polyhedral Domains" case): read_surface, make_polyhedral_domain (one
// closed surface bounding one solid), then make_mesh under the criteria of
// bench_polyhedral.hpp with its default optimization, and one key=value
// line: counts, refinement and optimization seconds, speed, peak memory per
// vertex and the dihedral figures (bench_implicit.hpp's measure, the one the
// CGAL side uses too). run_mesh_polyhedral.sh runs it next to
// bench_cgal_mesh_polyhedral in separate processes. Public API only.
//
//   bench_mesh_polyhedral --input F.off --facet-size S [--facet-angle 25]
//       [--facet-distance D] [--radius-edge 3] [--cell-size C] [--no-optimize]
//       [--out file.mesh]
//
// One make_mesh call with the default MeshOptions (the user-facing path, as
// bench_mesh_optimize's default mode): refine_seconds is its wall time less
// mesh.times.optimize, the optimizers' seconds, stops and the minimum dihedral
// angle after refinement come from mesh.optimization, and refine_vertices is
// the final count less the vertices the perturber inserted. domain_seconds is
// make_polyhedral_domain, outside the refinement's time.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "bench_polyhedral.hpp"
#include "tessa/polyhedral.hpp"
#include "tessa/surface.hpp"
#include "tessa/tessa.hpp"

namespace {

tessa_bench::DihedralStats mesh_dihedral_stats(const tessa::Mesh& mesh) {
  tessa_bench::DihedralStats stats;
  for (const auto& t : mesh.tetrahedra) {
    std::array<tessa_bench::Coords, 4> p;
    for (int i = 0; i < 4; ++i) {
      const tessa::Vec3& v = mesh.vertices[t[i]];
      p[i] = {v.x, v.y, v.z};
    }
    stats.add(p);
  }
  return stats;
}

}  // namespace

int main(int argc, char** argv) {
  const tessa_bench::PolyhedralOptions options = tessa_bench::parse_polyhedral_options(argc, argv);

  tessa_bench::PolyhedralResult r;
  r.lib = "tessa";
  r.options = options;

  try {
    tessa::PolyhedralInput input;
    input.surfaces.push_back(
        {tessa::read_surface(options.input), tessa_bench::base_name(options.input), {0, 0}, {}});
    r.input_points = input.surfaces[0].surface.points.size();
    r.input_triangles = input.surfaces[0].surface.triangles.size();

    const auto td = std::chrono::steady_clock::now();
    const std::unique_ptr<tessa::Domain> domain = tessa::make_polyhedral_domain(std::move(input));
    r.domain_seconds = tessa_bench::seconds_since(td);

    tessa::MeshCriteria criteria;
    criteria.facet.angle = options.facet_angle;
    criteria.facet.size = options.facet_size;
    if (options.facet_distance > 0) criteria.facet.distance = options.facet_distance;
    criteria.cell.radius_edge_ratio = options.radius_edge;
    if (options.cell_size > 0) criteria.cell.size = options.cell_size;

    // Threads: TESSA_NUM_THREADS (run_mesh_polyhedral.sh sets 1; the goals are
    // per thread). The optimizers: MeshOptions' defaults.
    tessa::MeshOptions mesh_options;
    if (!options.optimize) mesh_options.optimize = tessa::OptimizeOptions::none();

    r.rss_before = tessa_bench::current_rss_bytes();
    const double cpu0 = tessa_bench::process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const tessa::Mesh mesh = tessa::make_mesh(*domain, criteria, mesh_options);
    const double seconds = tessa_bench::seconds_since(t0);
    const double cpu_seconds = tessa_bench::process_cpu_seconds() - cpu0;
    r.peak_rss = tessa_bench::peak_rss_bytes();  // before any untimed work below

    r.vertices = mesh.vertices.size();
    r.complex_vertices =
        tessa_bench::count_used_vertices(mesh.vertices.size(), mesh.tetrahedra, mesh.triangles);
    r.facets = mesh.triangles.size();
    r.cells = mesh.tetrahedra.size();
    r.quality = mesh_dihedral_stats(mesh);

    r.refine_seconds = seconds - mesh.times.optimize;
    uint64_t inserted = 0;
    if (options.optimize) {
      r.optimize = mesh.optimization.empty() ? "not_available" : "ok";
      r.pre_exude_seconds = r.perturb_seconds = r.exude_seconds = 0;
      for (const tessa::OptimizerReport& rep : mesh.optimization) {
        inserted += rep.inserted;
        if (std::isnan(r.refine_quality.min_dihedral))
          r.refine_quality.min_dihedral = rep.min_dihedral_before;
        if (rep.name == "pre-exude") {
          r.pre_exude_seconds += rep.seconds;
        } else if (rep.name == "perturb") {
          r.perturb_seconds += rep.seconds;
          r.perturb_stop = tessa::to_string(rep.stop);
        } else if (rep.name == "exude") {
          r.exude_seconds += rep.seconds;
          r.exude_stop = tessa::to_string(rep.stop);
        }
      }
      if (r.optimize == "ok") r.optimize_seconds = mesh.times.optimize;
    } else {
      r.refine_quality = tessa_bench::Quality(r.quality);
      r.refine_cpu_seconds = cpu_seconds;
    }
    r.refine_vertices = r.vertices - inserted;

    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "make_mesh_seconds=%.6f make_mesh_cpu_seconds=%.6f mesh_initialize_seconds=%.6f "
                  "mesh_refine_seconds=%.6f mesh_optimize_seconds=%.6f perturb_inserted=%llu "
                  "stop=%s",
                  seconds, cpu_seconds, mesh.times.initialize, mesh.times.refine,
                  mesh.times.optimize, (unsigned long long)inserted,
                  tessa::to_string(mesh.stop_reason));
    std::string extra = buf;
    if (!options.out.empty()) {
      tessa::write_medit(options.out, mesh);
      extra += " out=" + options.out;
    }
    tessa_bench::print_polyhedral_result(r, extra);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_mesh_polyhedral: %s\n", e.what());
    return 2;
  }
}
