// Benchmark of the triangle AABB tree (geometry layer, for the coming
// polyhedral oracle): build time and queries per second of first_hit,
// ray_first_hit, count_crossings, closest_point and side on a torus of about
// 100k triangles, so that later work can set CGAL's AABB_tree beside it.
// Usage: bench_triangle_tree [triangles, default 100000] [queries, default 200000].
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <vector>

#include "geometry/predicates.hpp"
#include "geometry/triangle_tree.hpp"

namespace g = tessa::geometry;
using g::Vec3;

namespace {

// Torus (R = 1, r = 0.4) on an n x n parameter grid, 2 n^2 triangles,
// oriented outwards: a closed, non-convex surface.
void torus(size_t triangles, std::vector<Vec3>* points,
           std::vector<g::TriangleTree::Triangle>* tris) {
  const size_t n = std::max<size_t>(3, size_t(std::sqrt(double(triangles) / 2.0)));
  const double two_pi = 2.0 * std::numbers::pi;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const double u = two_pi * double(i) / double(n), v = two_pi * double(j) / double(n);
      points->push_back({(1.0 + 0.4 * std::cos(v)) * std::cos(u),
                         (1.0 + 0.4 * std::cos(v)) * std::sin(u), 0.4 * std::sin(v)});
    }
  }
  auto id = [n](size_t i, size_t j) { return static_cast<uint32_t>((i % n) * n + (j % n)); };
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      tris->push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris->push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
}

template <typename F>
void run(const char* name, size_t queries, F&& f) {
  long sum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < queries; ++i) sum += f(i);
  const auto t1 = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(t1 - t0).count();
  std::printf("%-28s %10.0f queries/s  (%.3f us/query, checksum %ld)\n", name, double(queries) / s,
              1e6 * s / double(queries), sum);
}

void queries_on(const g::TriangleTree& tree, size_t queries);

}  // namespace

int main(int argc, char** argv) {
  const size_t triangles = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 100'000;
  const size_t queries = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 200'000;
  std::vector<Vec3> points;
  std::vector<g::TriangleTree::Triangle> tris;
  torus(triangles, &points, &tris);
  const size_t n = tris.size();

  for (const auto split : {g::TriangleTree::Split::kMedian, g::TriangleTree::Split::kBinnedSah}) {
    const auto t0 = std::chrono::steady_clock::now();
    const g::TriangleTree tree(points, tris, split);
    const auto t1 = std::chrono::steady_clock::now();
    std::printf("torus: %zu triangles, %s split, build %.1f ms, %zu nodes, depth %d\n", n,
                split == g::TriangleTree::Split::kMedian ? "median" : "binned SAH",
                std::chrono::duration<double, std::milli>(t1 - t0).count(), tree.node_count(),
                tree.depth());
    queries_on(tree, queries);
  }
  return 0;
}

namespace {

void queries_on(const g::TriangleTree& tree, size_t queries) {
  // Query points in the torus's bounding box (slightly enlarged); segments of
  // length about 0.2 (like dual segments of a mesh of that size) and long ones.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(-1.5, 1.5), uz(-0.5, 0.5), ud(-0.1, 0.1);
  std::vector<Vec3> a(queries), b(queries), c(queries);
  for (size_t i = 0; i < queries; ++i) {
    a[i] = {ux(rng), ux(rng), uz(rng)};
    b[i] = a[i] + Vec3{ud(rng), ud(rng), ud(rng)};
    c[i] = {ux(rng), ux(rng), uz(rng)};
  }
  g::reset_predicate_stats();
  run("first_hit short segment", queries,
      [&](size_t i) { return long(tree.first_hit(a[i], b[i]).has_value()); });
  run("first_hit long segment", queries,
      [&](size_t i) { return long(tree.first_hit(a[i], c[i]).has_value()); });
  run("ray_first_hit", queries,
      [&](size_t i) { return long(tree.ray_first_hit(a[i], c[i] - a[i]).has_value()); });
  run("count_crossings long", queries,
      [&](size_t i) { return long(tree.count_crossings(a[i], c[i])); });
  run("closest_point", queries, [&](size_t i) {
    const auto q = tree.closest_point(a[i]);
    return long(q->triangle & 1);
  });
  run("side (exact ray parity)", queries,
      [&](size_t i) { return long(tree.side(a[i]) == g::Side::kInside); });
  const g::PredicateStats& s = g::predicate_stats();
  std::printf("orient3d filter/exact %llu/%llu, orient2d filter/exact %llu/%llu\n",
              static_cast<unsigned long long>(s.orient3d_filter),
              static_cast<unsigned long long>(s.orient3d_exact),
              static_cast<unsigned long long>(s.orient2d_filter),
              static_cast<unsigned long long>(s.orient2d_exact));
}

}  // namespace
