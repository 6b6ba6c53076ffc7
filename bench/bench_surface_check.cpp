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

#include "geometry/triangle_tree.hpp"
#include "tessa/surface.hpp"

namespace {

// Torus (R = 3, r = 1) on an nu x nv grid, nu = 3.2 nv (near-square
// triangles), oriented outwards.
tessa::TriangleSurface torus(size_t triangles) {
  const int nv = std::max(3, int(std::sqrt(double(triangles) / 6.4)));
  const int nu = std::max(3, int(double(triangles) / (2.0 * nv)));
  tessa::TriangleSurface s;
  for (int i = 0; i < nu; ++i) {
    const double u = 2 * std::numbers::pi * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double v = 2 * std::numbers::pi * j / nv, r = 3 + std::cos(v);
      s.points.push_back({r * std::cos(u), r * std::sin(u), std::sin(v)});
    }
  }
  auto id = [&](int i, int j) { return static_cast<uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  s.patch.assign(s.triangles.size(), 1);
  return s;
}

// The unit cube, each face an n x n grid of squares cut in two, outward.
tessa::TriangleSurface grid_cube(size_t triangles) {
  const int n = std::max(1, int(std::sqrt(double(triangles) / 12.0)));
  tessa::TriangleSurface s;
  std::map<std::array<int, 3>, uint32_t> ids;
  auto id = [&](std::array<int, 3> g) {
    const auto [it, fresh] = ids.emplace(g, static_cast<uint32_t>(s.points.size()));
    if (fresh) s.points.push_back({g[0] / double(n), g[1] / double(n), g[2] / double(n)});
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          auto g = [&](int a, int b) {
            std::array<int, 3> p{};
            p[axis] = side * n;
            p[(axis + 1) % 3] = a;
            p[(axis + 2) % 3] = b;
            return id(p);
          };
          const uint32_t a = g(i, j), b = g(i + 1, j), c = g(i + 1, j + 1), d = g(i, j + 1);
          if (side == 1) {
            s.triangles.push_back({a, b, c});
            s.triangles.push_back({a, c, d});
          } else {
            s.triangles.push_back({a, c, b});
            s.triangles.push_back({a, d, c});
          }
        }
      }
    }
  }
  s.patch.assign(s.triangles.size(), 1);
  return s;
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
