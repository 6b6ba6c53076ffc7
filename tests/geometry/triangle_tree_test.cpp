// The triangle AABB tree against brute force over every triangle, on an
// icosphere and a subdivided cube: first hits of segments and rays, crossing
// counts, closest points, exact inside tests (truth from the mesh itself), the
// degenerate cases (through vertices and edges, in a face's plane, on the
// surface) and determinism.
#include "geometry/triangle_tree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "common/surfaces.hpp"
#include "geometry/predicates.hpp"
#include "tessa/error.hpp"

namespace tessa::geometry {
namespace {

using Triangle = TriangleTree::Triangle;

struct Soup {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
};

// Orients every triangle so that `centre` lies on its negative side (outward
// normals for a surface star-shaped around centre).
void orient_outward(Soup& s, const Vec3& centre) {
  for (Triangle& t : s.triangles) {
    if (orient3d(s.points[t[0]], s.points[t[1]], s.points[t[2]], centre) > 0) {
      std::swap(t[1], t[2]);
    }
  }
}

// Icosahedron subdivided `levels` times, vertices on the unit sphere, outward.
Soup icosphere(int levels) {
  TriangleSurface s = test::icosphere(levels);
  return {std::move(s.points), std::move(s.triangles)};
}

// The cube [-1, 1]^3, each face a 2x2 grid of squares cut into two triangles
// (vertices at {-1, 0, 1}^3 on the surface).
Soup cube() {
  Soup s;
  std::map<std::array<int, 3>, uint32_t> id;
  auto vertex = [&](std::array<int, 3> c) {
    const auto it = id.find(c);
    if (it != id.end()) return it->second;
    s.points.push_back({double(c[0]), double(c[1]), double(c[2])});
    return id[c] = static_cast<uint32_t>(s.points.size() - 1);
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (int side : {-1, 1}) {
      const int i = (axis + 1) % 3, j = (axis + 2) % 3;
      for (int u = -1; u < 1; ++u) {
        for (int v = -1; v < 1; ++v) {
          auto at = [&](int du, int dv) {
            std::array<int, 3> c{};
            c[axis] = side;
            c[i] = u + du;
            c[j] = v + dv;
            return vertex(c);
          };
          s.triangles.push_back({at(0, 0), at(1, 0), at(1, 1)});
          s.triangles.push_back({at(0, 0), at(1, 1), at(0, 1)});
        }
      }
    }
  }
  orient_outward(s, {0, 0, 0});
  return s;
}

Side cube_truth(const Vec3& p) {
  const double m = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  return m < 1.0 ? Side::kInside : (m == 1.0 ? Side::kOnSurface : Side::kOutside);
}

// Truth for a convex surface oriented outwards, from the mesh itself: inside
// when strictly below every triangle's plane, on the surface when on a closed
// triangle and below the others. (Only valid when the mesh is convex, which
// the tests check first.)
Side convex_truth(const Soup& s, const Vec3& p) {
  bool on = false;
  for (const Triangle& t : s.triangles) {
    const int o = orient3d(s.points[t[0]], s.points[t[1]], s.points[t[2]], p);
    if (o > 0) return Side::kOutside;
    if (o == 0) on = on || point_on_triangle(p, s.points[t[0]], s.points[t[1]], s.points[t[2]]);
  }
  return on ? Side::kOnSurface : Side::kInside;
}

bool is_convex(const Soup& s) {
  for (const Triangle& t : s.triangles) {
    for (const Vec3& p : s.points) {
      if (orient3d(s.points[t[0]], s.points[t[1]], s.points[t[2]], p) > 0) return false;
    }
  }
  return true;
}

// Brute force over one tree per triangle: the reference hit is the smallest
// (t, id) among the single-triangle answers, which run the same exact test
// and the same parameter formula as the tree.
class Brute {
 public:
  explicit Brute(const Soup& s) : soup_(s) {
    for (const Triangle& t : s.triangles) {
      single_.emplace_back(std::vector<Vec3>{s.points[t[0]], s.points[t[1]], s.points[t[2]]},
                           std::vector<Triangle>{{0, 1, 2}});
    }
  }
  std::optional<SurfaceHit> first_hit(const Vec3& a, const Vec3& b, bool ray) const {
    std::optional<SurfaceHit> best;
    for (uint32_t i = 0; i < single_.size(); ++i) {
      auto h = ray ? single_[i].ray_first_hit(a, b) : single_[i].first_hit(a, b);
      if (h && (!best || h->t < best->t)) {
        best = h;
        best->triangle = i;
      }
    }
    return best;
  }
  size_t count(const Vec3& a, const Vec3& b) const {
    size_t n = 0;
    for (const Triangle& t : soup_.triangles) {
      n += segment_meets_triangle(a, b, soup_.points[t[0]], soup_.points[t[1]], soup_.points[t[2]]);
    }
    return n;
  }
  ClosestPoint closest(const Vec3& p) const {
    ClosestPoint best{0, {}, INFINITY};
    for (uint32_t i = 0; i < single_.size(); ++i) {
      const ClosestPoint c = *single_[i].closest_point(p);
      if (c.squared_distance < best.squared_distance) best = {i, c.point, c.squared_distance};
    }
    return best;
  }

 private:
  const Soup& soup_;
  std::vector<TriangleTree> single_;
};

Vec3 random_point(std::mt19937_64& rng, double r) {
  std::uniform_real_distribution<double> u(-r, r);
  return {u(rng), u(rng), u(rng)};
}

void expect_same_hit(const std::optional<SurfaceHit>& got, const std::optional<SurfaceHit>& want) {
  ASSERT_EQ(got.has_value(), want.has_value());
  if (!got) return;
  EXPECT_EQ(got->triangle, want->triangle);
  EXPECT_EQ(got->t, want->t);
  EXPECT_EQ(got->point, want->point);
}

void check_against_brute(const Soup& s, double r, uint64_t seed) {
  const TriangleTree tree(s.points, s.triangles);
  const Brute brute(s);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 400; ++i) {
    const Vec3 a = random_point(rng, r), b = random_point(rng, r);
    SCOPED_TRACE(i);
    expect_same_hit(tree.first_hit(a, b), brute.first_hit(a, b, false));
    expect_same_hit(tree.ray_first_hit(a, b - a), brute.first_hit(a, b - a, true));
    EXPECT_EQ(tree.count_crossings(a, b), brute.count(a, b));
    const auto c = tree.closest_point(a);
    const ClosestPoint want = brute.closest(a);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->squared_distance, want.squared_distance);
    EXPECT_EQ(c->triangle, want.triangle);
    EXPECT_EQ(c->point, want.point);
  }
}

TEST(TriangleTree, BuildIsBalanced) {
  const Soup s = icosphere(4);  // 5120 triangles
  const TriangleTree tree(s.points, s.triangles);
  EXPECT_EQ(tree.triangle_count(), s.triangles.size());
  // Median splits: depth ceil(log2(n / leaf)) + 1.
  const int bound = int(std::ceil(std::log2(double(s.triangles.size()) / 4.0))) + 1;
  EXPECT_LE(tree.depth(), bound);
  EXPECT_LT(tree.node_count(), 2 * s.triangles.size());
}

TEST(TriangleTree, RejectsBadIndices) {
  EXPECT_THROW(TriangleTree({{0, 0, 0}, {1, 0, 0}}, {{0, 1, 2}}), InputError);
  EXPECT_THROW(TriangleTree({{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}}, {{0, 1, 2}}), InputError);
}

TEST(TriangleTree, EmptySoup) {
  const TriangleTree tree({}, {});
  EXPECT_FALSE(tree.first_hit({0, 0, 0}, {1, 1, 1}).has_value());
  EXPECT_FALSE(tree.closest_point({0, 0, 0}).has_value());
  EXPECT_EQ(tree.side({0, 0, 0}), Side::kOutside);
}

TEST(TriangleTree, IcosphereMatchesBruteForce) {
  check_against_brute(icosphere(3), 1.5, 1);
}

TEST(TriangleTree, CubeMatchesBruteForce) {
  check_against_brute(cube(), 2.0, 2);
}

// Segments whose endpoints are dyadic grid points hit the cube's vertices,
// edges and faces exactly, and lie in face planes.
TEST(TriangleTree, CubeGridSegmentsMatchBruteForce) {
  const Soup s = cube();
  const TriangleTree tree(s.points, s.triangles);
  const Brute brute(s);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> g(-4, 4);
  for (int i = 0; i < 1500; ++i) {
    const Vec3 a{g(rng) / 2.0, g(rng) / 2.0, g(rng) / 2.0};
    const Vec3 b{g(rng) / 2.0, g(rng) / 2.0, g(rng) / 2.0};
    SCOPED_TRACE(i);
    expect_same_hit(tree.first_hit(a, b), brute.first_hit(a, b, false));
    if (!(a == b)) {
      expect_same_hit(tree.ray_first_hit(a, b - a), brute.first_hit(a, b - a, true));
    }
    EXPECT_EQ(tree.count_crossings(a, b), brute.count(a, b));
    const Side sa = cube_truth(a), sb = cube_truth(b);
    // Closed convention: a segment that reaches the surface always hits.
    const bool touches = sa == Side::kOnSurface || sb == Side::kOnSurface || sa != sb;
    if (touches) {
      EXPECT_TRUE(tree.first_hit(a, b).has_value());
    }
    if (sa != Side::kOnSurface && sb != Side::kOnSurface) {
      EXPECT_EQ(tree.crosses_odd(a, b), sa != sb);
    }
  }
}

TEST(TriangleTree, CubeDegenerateHits) {
  const Soup s = cube();
  const TriangleTree tree(s.points, s.triangles);
  // From the centre through every surface grid point (vertices, edge points,
  // face points): the hit is that point, at t = 1/2.
  for (int x = -2; x <= 2; ++x) {
    for (int y = -2; y <= 2; ++y) {
      for (int z = -2; z <= 2; ++z) {
        const Vec3 v{x / 2.0, y / 2.0, z / 2.0};
        if (cube_truth(v) != Side::kOnSurface) continue;
        const auto h = tree.first_hit({0, 0, 0}, 2.0 * v);
        ASSERT_TRUE(h.has_value());
        EXPECT_EQ(h->point, v);
        EXPECT_EQ(h->t, 0.5);
        EXPECT_TRUE(tree.crosses_odd({0, 0, 0}, 2.0 * v));
        EXPECT_EQ(tree.side(v), Side::kOnSurface);
        const auto r = tree.ray_first_hit({0, 0, 0}, v);
        ASSERT_TRUE(r.has_value());
        EXPECT_EQ(r->point, v);
        EXPECT_EQ(r->t, 1.0);
      }
    }
  }
  // Along the edge y = z = 1 (in two faces' planes): first touch at x = -1.
  auto h = tree.first_hit({-2, 1, 1}, {2, 1, 1});
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->point, (Vec3{-1, 1, 1}));
  // In the plane z = 1, crossing the top face.
  h = tree.first_hit({-2, 0.25, 1}, {2, 0.25, 1});
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->point, (Vec3{-1, 0.25, 1}));
  // Grazing the corner (1, 1, 1) from outside: touches (closed convention),
  // no change of side.
  h = tree.first_hit({0, 2, 1}, {2, 0, 1});
  ASSERT_TRUE(h.has_value());
  EXPECT_EQ(h->point, (Vec3{1, 1, 1}));
  EXPECT_FALSE(tree.crosses_odd({0, 2, 1}, {2, 0, 1}));
  // Passing beside the cube.
  EXPECT_FALSE(tree.first_hit({-2, 1.0000001, 1}, {2, 1.0000001, 1}).has_value());
  EXPECT_EQ(tree.count_crossings({-2, 1.0000001, 1}, {2, 1.0000001, 1}), 0u);
}

TEST(TriangleTree, CubeSideOnGrid) {
  const Soup s = cube();
  const TriangleTree tree(s.points, s.triangles);
  // Every point of a grid aligned with the mesh: rays along +x through
  // vertices and edges, points on vertices, edges and faces.
  for (int x = -6; x <= 6; ++x) {
    for (int y = -6; y <= 6; ++y) {
      for (int z = -6; z <= 6; ++z) {
        const Vec3 p{x / 4.0, y / 4.0, z / 4.0};
        SCOPED_TRACE(testing::Message() << p.x << " " << p.y << " " << p.z);
        const Side truth = cube_truth(p);
        EXPECT_EQ(tree.side(p), truth);
        if (truth != Side::kOnSurface) {
          EXPECT_EQ(tree.winding_number(p), truth == Side::kInside);
        }
      }
    }
  }
}

TEST(TriangleTree, IcosphereSideMatchesMesh) {
  const Soup s = icosphere(3);
  ASSERT_TRUE(is_convex(s));
  const TriangleTree tree(s.points, s.triangles);
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::vector<Vec3> queries;
  for (int i = 0; i < 3000; ++i) queries.push_back(random_point(rng, 1.2));
  for (const Vec3& v : s.points) {
    queries.push_back(v);                                     // on the surface
    queries.push_back({u(rng), v.y, v.z});                    // ray through a vertex
    queries.push_back(v * (1.0 + 0x1p-50));                   // just outside
    queries.push_back(v * (1.0 - 0x1p-50));                   // just inside
    queries.push_back({std::nextafter(v.x, 2.0), v.y, v.z});  // a ulp off
  }
  for (const Triangle& t : s.triangles) {
    const Vec3& a = s.points[t[0]];
    const Vec3& b = s.points[t[1]];
    queries.push_back({u(rng), (a.y + b.y) / 2, (a.z + b.z) / 2});  // ray near an edge
    queries.push_back((a + b) / 2.0);                               // near an edge, inside
  }
  int inside = 0, on = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    const Vec3& p = queries[i];
    SCOPED_TRACE(i);
    const Side truth = convex_truth(s, p);
    ASSERT_EQ(tree.side(p), truth);
    if (truth != Side::kOnSurface) {
      EXPECT_EQ(tree.winding_number(p), truth == Side::kInside);
    }
    inside += truth == Side::kInside;
    on += truth == Side::kOnSurface;
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GE(on, int(s.points.size()));
}

// A segment between a point inside and a point outside always reports a
// crossing, including from vertices' neighbourhoods and along rays through
// vertices.
TEST(TriangleTree, InsideToOutsideAlwaysHits) {
  const Soup s = icosphere(3);
  const TriangleTree tree(s.points, s.triangles);
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int i = 0; i < 4000; ++i) {
    Vec3 a = random_point(rng, 1.1), b = random_point(rng, 1.1);
    if (i % 2) a = s.points[i % s.points.size()] * 0.5;       // towards a vertex
    if (i % 4 == 1) b = s.points[i % s.points.size()] * 2.0;  // through that vertex
    const Side sa = convex_truth(s, a), sb = convex_truth(s, b);
    if (sa == Side::kOnSurface || sb == Side::kOnSurface) continue;
    EXPECT_EQ(tree.crosses_odd(a, b), sa != sb);
    if (sa == sb) continue;
    ++checked;
    const auto h = tree.first_hit(a, b);
    ASSERT_TRUE(h.has_value()) << i;
    EXPECT_GE(tree.count_crossings(a, b), 1u);
    EXPECT_LE(squared_distance(h->point, a + h->t * (b - a)), 1e-24);
  }
  EXPECT_GT(checked, 500);
}

// Degenerate triangles (collinear, repeated vertices) in the soup: never hit,
// no effect on side(), and closest_point still agrees with brute force.
TEST(TriangleTree, DegenerateTriangles) {
  Soup s = icosphere(2);
  const uint32_t n = static_cast<uint32_t>(s.points.size());
  s.points.push_back({0.2, 0.2, 0.2});
  s.points.push_back({0.4, 0.4, 0.4});
  s.points.push_back({0.6, 0.6, 0.6});
  s.triangles.push_back({n, n + 1, n + 2});  // collinear
  s.triangles.push_back({n, n, n + 2});      // repeated vertex
  s.triangles.push_back({n, n, n});          // a point
  const TriangleTree tree(s.points, s.triangles);
  const Brute brute(s);
  EXPECT_EQ(tree.side({0.4, 0.4, 0.4}), Side::kInside);
  EXPECT_EQ(tree.count_crossings({0.4, 0, 0.4}, {0.4, 0.8, 0.4}), 0u);
  std::mt19937_64 rng(6);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = i % 2 ? random_point(rng, 1.2) : Vec3{0.4, 0.4, 0.4} + random_point(rng, 0.3);
    const auto c = tree.closest_point(p);
    const ClosestPoint want = brute.closest(p);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(c->squared_distance, want.squared_distance);
    EXPECT_EQ(c->triangle, want.triangle);
  }
  // Closest point on a collinear triangle is on its segment.
  const Vec3 q = closest_point_on_triangle({1, 0, 0}, {0, 0, 0}, {1, 1, 0}, {2, 2, 0});
  EXPECT_NEAR(q.x, 0.5, 1e-15);
  EXPECT_NEAR(q.y, 0.5, 1e-15);
}

// The split only changes the speed: a binned-SAH tree answers exactly as the
// median tree (both equal brute force), and its depth stays logarithmic.
TEST(TriangleTree, SahTreeAnswersAsMedianTree) {
  const Soup s = icosphere(4);
  const TriangleTree median(s.points, s.triangles, TriangleTree::Split::kMedian);
  const TriangleTree sah(s.points, s.triangles, TriangleTree::Split::kBinnedSah);
  EXPECT_LE(sah.depth(),
            int(std::ceil(std::log(double(s.triangles.size())) / std::log(16.0 / 15.0))) + 1);
  std::mt19937_64 rng(8);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 a = random_point(rng, 1.5), b = random_point(rng, 1.5);
    SCOPED_TRACE(i);
    expect_same_hit(sah.first_hit(a, b), median.first_hit(a, b));
    expect_same_hit(sah.ray_first_hit(a, b - a), median.ray_first_hit(a, b - a));
    EXPECT_EQ(sah.count_crossings(a, b), median.count_crossings(a, b));
    const auto c1 = sah.closest_point(a), c2 = median.closest_point(a);
    EXPECT_EQ(c1->triangle, c2->triangle);
    EXPECT_EQ(c1->squared_distance, c2->squared_distance);
    EXPECT_EQ(sah.side(a), median.side(a));
  }
  // And on the cube's exact grid (ties everywhere).
  const Soup c = cube();
  const TriangleTree cm(c.points, c.triangles),
      cs(c.points, c.triangles, TriangleTree::Split::kBinnedSah);
  for (int i = 0; i < 500; ++i) {
    std::uniform_int_distribution<int> g(-4, 4);
    const Vec3 a{g(rng) / 2.0, g(rng) / 2.0, g(rng) / 2.0};
    const Vec3 b{g(rng) / 2.0, g(rng) / 2.0, g(rng) / 2.0};
    expect_same_hit(cs.first_hit(a, b), cm.first_hit(a, b));
    EXPECT_EQ(cs.closest_point(a)->triangle, cm.closest_point(a)->triangle);
    EXPECT_EQ(cs.side(a), cm.side(a));
  }
}

TEST(TriangleTree, Deterministic) {
  const Soup s = icosphere(3);
  const TriangleTree t1(s.points, s.triangles), t2(s.points, s.triangles);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 500; ++i) {
    const Vec3 a = random_point(rng, 1.5), b = random_point(rng, 1.5);
    expect_same_hit(t1.first_hit(a, b), t2.first_hit(a, b));
    const auto c1 = t1.closest_point(a), c2 = t2.closest_point(a);
    EXPECT_EQ(c1->triangle, c2->triangle);
    EXPECT_EQ(c1->point, c2->point);
    EXPECT_EQ(t1.side(a), t2.side(a));
  }
}

}  // namespace
}  // namespace tessa::geometry
