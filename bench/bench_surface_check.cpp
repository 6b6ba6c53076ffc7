// Benchmark of the surface checks and repair (domain layer, run before a
// polyhedral domain is built): diagnose_surface with and without the
// self-intersection search, the tree's candidate pairs, and repair_surface
// of the same surface inside out, on a torus of about 100k triangles; then
// diagnose_surface on a cube whose faces are grids (every candidate pair of a
// face coplanar) and on a fan around one vertex (all pairs candidates).
// Usage: bench_surface_check [triangles, default 100000].
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "common/surfaces.hpp"
#include "geometry/triangle_tree.hpp"
#include "tessa/surface.hpp"

namespace {

// Torus (R = 3, r = 1) on an nu x nv grid, nu = 3.2 nv (near-square
// triangles), oriented outwards.
tessa::TriangleSurface torus(size_t triangles) {
  const int nv = std::max(3, int(std::sqrt(double(triangles) / 6.4)));
  const int nu = std::max(3, int(double(triangles) / (2.0 * nv)));
  return tessa::test::torus(nu, nv, 3.0, 1.0);
}

// The unit cube, each face an n x n grid of squares cut in two, outward.
tessa::TriangleSurface grid_cube(size_t triangles) {
  return tessa::test::grid_cube(std::max(1, int(std::sqrt(double(triangles) / 12.0))));
}

// A disk of n triangles around its centre (open).
tessa::TriangleSurface fan(int n) {
  tessa::TriangleSurface s;
  s.points.push_back({0, 0, 0});
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    s.points.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int k = 0; k < n; ++k) {
    s.triangles.push_back(
        {0, static_cast<uint32_t>(1 + k), static_cast<uint32_t>(1 + (k + 1) % n)});
  }
  s.patch.assign(s.triangles.size(), 1);
  return s;
}

template <typename F>
double milliseconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100000;
  const tessa::TriangleSurface s = torus(n);
  std::printf("torus: %zu triangles, %zu points\n", s.triangles.size(), s.points.size());
  tessa::SurfaceDiagnosis d;
  std::printf("diagnose_surface, no self-intersections: %8.1f ms\n",
              milliseconds([&] { d = tessa::diagnose_surface(s, false); }));
  const double full = milliseconds([&] { d = tessa::diagnose_surface(s); });
  std::printf("diagnose_surface:                        %8.1f ms (clean: %s)\n", full,
              d.clean(true) ? "yes" : "no");
  size_t pairs = 0;
  std::unique_ptr<tessa::geometry::TriangleTree> tree;
  const double build = milliseconds(
      [&] { tree = std::make_unique<tessa::geometry::TriangleTree>(s.points, s.triangles); });
  const double walk =
      milliseconds([&] { tree->for_each_overlapping_pair([&](uint32_t, uint32_t) { ++pairs; }); });
  std::printf("  of which tree build %.1f ms, %zu candidate pairs in %.1f ms\n", build, pairs,
              walk);
  tessa::TriangleSurface inside_out = s;
  for (auto& t : inside_out.triangles) std::swap(t[1], t[2]);
  tessa::SurfaceRepair r;
  const double repair = milliseconds([&] { r = tessa::repair_surface(inside_out); });
  std::printf("repair_surface, inside out:              %8.1f ms (%s)\n", repair,
              r.summary().c_str());
  const tessa::TriangleSurface cube = grid_cube(n);
  const double cube_ms = milliseconds([&] { d = tessa::diagnose_surface(cube); });
  std::printf("diagnose_surface, grid cube of %zu:    %8.1f ms (clean: %s)\n",
              cube.triangles.size(), cube_ms, d.clean(true) ? "yes" : "no");
  for (int k : {2000, 8000}) {
    const tessa::TriangleSurface f = fan(k);
    const double fan_ms = milliseconds([&] { d = tessa::diagnose_surface(f); });
    std::printf("diagnose_surface, fan of %d:            %8.1f ms\n", k, fan_ms);
  }
}
