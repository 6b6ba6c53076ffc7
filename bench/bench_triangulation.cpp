// Benchmark of Tessa's bulk Delaunay insertion (triangulation layer): inserts
// N generated points (bench_points.hpp) with Triangulation::insert_bulk and
// prints one key=value line: speed and peak memory per tetrahedron.
// run_triangulation.sh runs it next to bench_cgal_triangulation, the same
// measurement for CGAL, in separate processes.
//
//   bench_triangulation --dist cube|sphere --n N [--seed S] [--validate]

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_points.hpp"
#include "tessa/error.hpp"
#include "triangulation/triangulation.hpp"

int main(int argc, char** argv) {
  using tessa::triangulation::Triangulation;
  using tessa::triangulation::Vec3;
  const tessa_bench::Options options = tessa_bench::parse_options(argc, argv);

  tessa_bench::Result r;
  r.lib = "tessa";
  r.options = options;
  std::vector<Vec3> points;
  points.reserve(options.n);
  tessa_bench::PointsHash hash;
  tessa_bench::generate_points(options.dist, options.n, options.seed,
                               [&](double x, double y, double z) {
                                 points.push_back({x, y, z});
                                 hash.add(x, y, z);
                               });
  r.points_hash = hash.h;

  try {
    Triangulation t;
    tessa::triangulation::Context ctx;
    r.rss_before = tessa_bench::current_rss_bytes();  // the points are resident now
    const double cpu0 = tessa_bench::process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    // The returned ids are part of the result: kept alive until the peak is read.
    const std::vector<tessa::triangulation::VertexId> ids = t.insert_bulk(ctx, points);
    r.seconds = tessa_bench::seconds_since(t0);
    r.cpu_seconds = tessa_bench::process_cpu_seconds() - cpu0;
    r.peak_rss = tessa_bench::peak_rss_bytes();
    r.vertices = t.number_of_vertices();
    r.finite_tets = t.number_of_finite_tets();

    std::string extra = "hidden=" + std::to_string(t.number_of_hidden()) +
                        " locate_fallbacks=" + std::to_string(ctx.locate_fallbacks()) +
                        " memory_bytes=" + std::to_string(t.memory_bytes());
    bool valid = true;
    if (options.validate) {
      const auto t1 = std::chrono::steady_clock::now();
      const tessa::triangulation::ValidityReport report = t.validate();
      valid = report.ok;
      char buf[64];
      std::snprintf(buf, sizeof buf, " validate_seconds=%.3f", tessa_bench::seconds_since(t1));
      extra += std::string(" valid=") + (valid ? "true" : "false") + buf;
      if (!valid) std::fprintf(stderr, "validate: %s\n", report.message.c_str());
    }
    tessa_bench::print_result(r, extra);
    (void)ids;
    return valid ? 0 : 1;
  } catch (const tessa::Error& e) {
    std::fprintf(stderr, "bench_triangulation: %s\n", e.what());
    return 2;
  }
}
