// The triangulation demo (triangulation layer; was `tessa demo`): inserts N
// random points of the unit cube with Triangulation::insert_bulk, then prints
// the counts, the insertion and validation times, whether the triangulation
// is valid and how often the predicates needed their exact stage.
//
//   bench_demo [--points N] [--seed S]
//
// Exit status: 0 valid, 1 invalid or an error, 2 a bad command line.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <random>
#include <vector>

#include "geometry/predicates.hpp"
#include "triangulation/triangulation.hpp"

namespace {

int demo(size_t n, uint64_t seed) {
  using tessa::triangulation::Triangulation;
  std::mt19937_64 rng(seed);
  std::vector<tessa::Vec3> pts(n);
  const double scale = 1.0 / double(std::mt19937_64::max());
  for (auto& p : pts) p = {double(rng()) * scale, double(rng()) * scale, double(rng()) * scale};
  Triangulation tri;
  tessa::triangulation::Context ctx;
  const auto t0 = std::chrono::steady_clock::now();
  tri.insert_bulk(ctx, pts);
  const auto t1 = std::chrono::steady_clock::now();
  const auto report = tri.validate();
  const auto t2 = std::chrono::steady_clock::now();
  const double secs = std::chrono::duration<double>(t1 - t0).count();
  const auto& st = tessa::geometry::predicate_stats();
  std::printf("points %zu  vertices %zu  finite tetrahedra %zu\n", n, tri.number_of_vertices(),
              tri.number_of_finite_tets());
  std::printf("insertion %.3f s (%.0f points/s)  validation %.3f s: %s\n", secs, double(n) / secs,
              std::chrono::duration<double>(t2 - t1).count(),
              report.ok ? "valid" : report.message.c_str());
  std::printf("insphere: %llu filtered, %llu exact; orient3d: %llu filtered, %llu exact\n",
              (unsigned long long)st.insphere_filter, (unsigned long long)st.insphere_exact,
              (unsigned long long)st.orient3d_filter, (unsigned long long)st.orient3d_exact);
  return report.ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"triangulate random points in the unit cube; print counts, timing and validity",
               "bench_demo"};
  size_t points = 100000;
  uint64_t seed = 1;
  app.add_option("--points", points, "number of points")->capture_default_str();
  app.add_option("--seed", seed, "random seed")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "bench_demo: %s\n", e.what());
    return 2;
  }
  try {
    return demo(points, seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_demo: %s\n", e.what());
    return 1;
  }
}
