// Triangle against triangle: the tree's box-overlap pairs against brute force,
// and the exact intersection tests of two closed triangles (disjoint, sharing a
// vertex, sharing an edge) on hand-made cases and, against an exact rational
// reference, on random triangles of a small integer grid, where degeneracies
// are the rule (geometry layer).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "exact_oracle.hpp"
#include "geometry/triangle_intersection.hpp"
#include "geometry/triangle_tree.hpp"

namespace tessa::geometry {
namespace {

using Triangle = TriangleTree::Triangle;

bool boxes_meet(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  for (int k = 0; k < 3; ++k) {
    const double alo = std::min({a[0][k], a[1][k], a[2][k]});
    const double ahi = std::max({a[0][k], a[1][k], a[2][k]});
    const double blo = std::min({b[0][k], b[1][k], b[2][k]});
    const double bhi = std::max({b[0][k], b[1][k], b[2][k]});
    if (ahi < blo || bhi < alo) return false;
  }
  return true;
}

TEST(TrianglePairs, OverlappingPairsMatchBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(0.0, 10.0), size(0.0, 1.5);
  for (const auto split : {TriangleTree::Split::kMedian, TriangleTree::Split::kBinnedSah}) {
    for (int n : {0, 1, 2, 5, 37, 400}) {
      std::vector<Vec3> points;
      std::vector<Triangle> triangles;
      for (int t = 0; t < n; ++t) {
        const Vec3 c{pos(rng), pos(rng), pos(rng)};
        for (int k = 0; k < 3; ++k) points.push_back(c + Vec3{size(rng), size(rng), size(rng)});
        triangles.push_back({uint32_t(3 * t), uint32_t(3 * t + 1), uint32_t(3 * t + 2)});
      }
      // Some touching boxes exactly: the copy of a corner shared.
      if (n > 3) triangles.push_back({0, 4, 8});
      std::set<std::pair<uint32_t, uint32_t>> expected, found;
      for (size_t i = 0; i < triangles.size(); ++i) {
        for (size_t j = i + 1; j < triangles.size(); ++j) {
          auto corners = [&](size_t t) {
            return std::array<Vec3, 3>{points[triangles[t][0]], points[triangles[t][1]],
                                       points[triangles[t][2]]};
          };
          if (boxes_meet(corners(i), corners(j))) expected.emplace(i, j);
        }
      }
      const TriangleTree tree(points, triangles, split);
      tree.for_each_overlapping_pair([&](uint32_t i, uint32_t j) {
        ASSERT_NE(i, j);
        EXPECT_TRUE(found.emplace(std::min(i, j), std::max(i, j)).second) << "twice: " << i << j;
      });
      EXPECT_EQ(found, expected) << n;
    }
  }
}

TEST(TrianglePairs, DisjointIndexCases) {
  const Vec3 a{0, 0, 0}, b{2, 0, 0}, c{0, 2, 0};
  // Far above; crossing; touching at a vertex on the face; on an edge.
  EXPECT_FALSE(triangles_meet(a, b, c, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}));
  EXPECT_TRUE(triangles_meet(a, b, c, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {3, 3, 0.5}));
  EXPECT_TRUE(triangles_meet(a, b, c, {0.5, 0.5, 0}, {0.5, 0.5, 1}, {1, 0.5, 1}));
  EXPECT_TRUE(triangles_meet(a, b, c, {1, 1, 0}, {1, 1, 1}, {2, 2, 1}));
  EXPECT_FALSE(triangles_meet(a, b, c, {1.5, 1.5, 0}, {1.5, 1.5, 1}, {2, 2, 1}));
  // Coplanar: overlapping, one inside the other, apart, touching at a corner.
  EXPECT_TRUE(triangles_meet(a, b, c, {0.5, 0.5, 0}, {3, 0.5, 0}, {0.5, 3, 0}));
  EXPECT_TRUE(triangles_meet(a, b, c, {0.1, 0.1, 0}, {0.5, 0.1, 0}, {0.1, 0.5, 0}));
  EXPECT_FALSE(triangles_meet(a, b, c, {1.5, 1.5, 0}, {3, 1.5, 0}, {1.5, 3, 0}));
  EXPECT_TRUE(triangles_meet(a, b, c, {1, 1, 0}, {3, 1, 0}, {1, 3, 0}));
}

TEST(TrianglePairs, SharedVertexCases) {
  const Vec3 v{0, 0, 0}, p1{2, 0, 0}, p2{0, 2, 0};
  // A fan neighbour bent up; one poking through; coplanar nested; coplanar
  // side by side; coplanar along a common ray (a segment in common).
  EXPECT_FALSE(triangles_meet_beyond_vertex(v, p1, p2, {0, -1, 1}, {-1, 0, 1}));
  EXPECT_TRUE(triangles_meet_beyond_vertex(v, p1, p2, {1, 1, -1}, {1, 1, 1}));
  EXPECT_TRUE(triangles_meet_beyond_vertex(v, p1, p2, {1, 0.2, 0}, {0.2, 1, 0}));
  EXPECT_FALSE(triangles_meet_beyond_vertex(v, p1, p2, {-1, 0, 0}, {0, -1, 0}));
  EXPECT_TRUE(triangles_meet_beyond_vertex(v, p1, p2, {1, 0, 0}, {0, -1, 0}));
  // Only the shared vertex in common, the other touching at v's edge line.
  EXPECT_FALSE(triangles_meet_beyond_vertex(v, p1, p2, {-1, 0, 0}, {-1, -1, 1}));
  // Standing on the first through v: its far edge pierces the first.
  EXPECT_TRUE(triangles_meet_beyond_vertex(v, p1, p2, {0.5, 0.5, -1}, {0.5, 0.5, 1}));
}

TEST(TrianglePairs, SharedEdgeCases) {
  const Vec3 u{0, 0, 0}, v{1, 0, 0};
  EXPECT_TRUE(triangles_meet_beyond_edge(u, v, {0, 1, 0}, {0.5, 0.5, 0}));    // folded
  EXPECT_TRUE(triangles_meet_beyond_edge(u, v, {0, 1, 0}, {5, 7, 0}));        // folded, wide
  EXPECT_FALSE(triangles_meet_beyond_edge(u, v, {0, 1, 0}, {0.5, -0.5, 0}));  // flat
  EXPECT_FALSE(triangles_meet_beyond_edge(u, v, {0, 1, 0}, {0.5, 0.5, 1}));   // bent
}

// Exact reference, independent of the predicates: is the origin in the convex
// hull of `s`? By Caratheodory, iff it is in a point, segment, triangle or
// tetrahedron of affinely independent points of s (GMP rationals).
bool origin_in_hull(const std::vector<oracle::Q3>& s) {
  using oracle::Q3;
  const Q3 o{0, 0, 0};
  auto zero = [](const Q3& a) { return a.x == 0 && a.y == 0 && a.z == 0; };
  auto cross = [](const Q3& a, const Q3& b) { return oracle::cross(a, b); };
  const size_t n = s.size();
  for (size_t i = 0; i < n; ++i) {
    if (zero(s[i])) return true;
    for (size_t j = i + 1; j < n; ++j) {
      if (zero(cross(s[i], s[j])) && oracle::dot(s[i], s[j]) <= 0) return true;
      for (size_t k = j + 1; k < n; ++k) {
        const Q3 nrm = cross(s[j] - s[i], s[k] - s[i]);
        if (zero(nrm)) continue;
        if (oracle::dot(nrm, s[i]) == 0 && oracle::dot(nrm, cross(s[j] - s[i], o - s[i])) >= 0 &&
            oracle::dot(nrm, cross(s[k] - s[j], o - s[j])) >= 0 &&
            oracle::dot(nrm, cross(s[i] - s[k], o - s[k])) >= 0) {
          return true;
        }
        for (size_t l = k + 1; l < n; ++l) {
          const int d = oracle::sign(oracle::det3(s[j] - s[i], s[k] - s[i], s[l] - s[i]));
          if (d == 0) continue;
          const std::array<Q3, 4> t{s[i], s[j], s[k], s[l]};
          bool inside = true;
          for (int f = 0; f < 4 && inside; ++f) {
            std::array<Q3, 4> u = t;
            u[f] = o;
            inside = oracle::sign(oracle::det3(u[1] - u[0], u[2] - u[0], u[3] - u[0])) * d >= 0;
          }
          if (inside) return true;
        }
      }
    }
  }
  return false;
}

// Closed triangles meet iff the origin is in the hull of their differences.
bool reference_meet(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b) {
  std::vector<oracle::Q3> s;
  for (const Vec3& p : a) {
    for (const Vec3& q : b) s.push_back(oracle::q3(p) - oracle::q3(q));
  }
  return origin_in_hull(s);
}

// Two triangles with the corner v in common meet elsewhere iff their cones at
// v share a non-zero direction (both are star-shaped from v), iff the origin
// is in the hull of p1 - v, p2 - v, v - q1, v - q2.
bool reference_meet_beyond_vertex(const Vec3& v, const Vec3& p1, const Vec3& p2, const Vec3& q1,
                                  const Vec3& q2) {
  const oracle::Q3 qv = oracle::q3(v);
  return origin_in_hull(
      {oracle::q3(p1) - qv, oracle::q3(p2) - qv, qv - oracle::q3(q1), qv - oracle::q3(q2)});
}

// Two triangles on the edge uv meet elsewhere iff they are coplanar with
// their far corners on the same side: (v-u) x (p-u) and (v-u) x (q-u) point
// the same way (in rationals, no projection).
bool reference_meet_beyond_edge(const Vec3& u, const Vec3& v, const Vec3& p, const Vec3& q) {
  const oracle::Q3 e = oracle::q3(v) - oracle::q3(u);
  const oracle::Q3 np = oracle::cross(e, oracle::q3(p) - oracle::q3(u));
  const oracle::Q3 nq = oracle::cross(e, oracle::q3(q) - oracle::q3(u));
  const oracle::Q3 c = oracle::cross(np, nq);
  return c.x == 0 && c.y == 0 && c.z == 0 && oracle::dot(np, nq) > 0;
}

// Random triangles on a 3x3x3 grid (touching, coplanar and collinear
// configurations everywhere), against the rational reference.
TEST(TrianglePairs, GridTrianglesMatchTheReference) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coord(0, 2);
  auto point = [&] { return Vec3{double(coord(rng)), double(coord(rng)), double(coord(rng))}; };
  auto proper = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    return !(cross(b - a, c - a) == Vec3{});  // exact on small integers
  };
  auto triangle = [&] {
    for (;;) {
      std::array<Vec3, 3> t{point(), point(), point()};
      if (proper(t[0], t[1], t[2])) return t;
    }
  };
  int met = 0, shared = 0, shared_met = 0, folded = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto a = triangle(), b = triangle();
    bool distinct = true;
    for (const Vec3& p : a) {
      for (const Vec3& q : b) distinct = distinct && !(p == q);
    }
    if (distinct) {
      const bool m = triangles_meet(a[0], a[1], a[2], b[0], b[1], b[2]);
      EXPECT_EQ(m, reference_meet(a, b)) << i;
      EXPECT_EQ(m, triangles_meet(b[2], b[0], b[1], a[1], a[0], a[2])) << i;
      met += m;
    }
    // a[0] shared with b's other corners.
    if (proper(a[0], b[1], b[2]) && !(b[1] == a[1] || b[1] == a[2]) &&
        !(b[2] == a[1] || b[2] == a[2])) {
      const bool m = triangles_meet_beyond_vertex(a[0], a[1], a[2], b[1], b[2]);
      EXPECT_EQ(m, reference_meet_beyond_vertex(a[0], a[1], a[2], b[1], b[2])) << i;
      EXPECT_EQ(m, triangles_meet_beyond_vertex(a[0], b[2], b[1], a[2], a[1])) << i;
      ++shared;
      shared_met += m;
    }
    // The edge a[0] a[1] shared with a third corner of b's.
    if (proper(a[0], a[1], b[2])) {
      const bool m = triangles_meet_beyond_edge(a[0], a[1], a[2], b[2]);
      EXPECT_EQ(m, reference_meet_beyond_edge(a[0], a[1], a[2], b[2])) << i;
      EXPECT_EQ(m, triangles_meet_beyond_edge(a[1], a[0], b[2], a[2])) << i;
      folded += m;
    }
  }
  // Both answers are common.
  EXPECT_GT(met, 100);
  EXPECT_GT(shared_met, 100);
  EXPECT_GT(shared - shared_met, 100);
  EXPECT_GT(folded, 30);
}

}  // namespace
}  // namespace tessa::geometry
