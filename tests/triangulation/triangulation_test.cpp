// Tests of the regular triangulation: insertion on random, spherical and fully
// degenerate inputs, hidden points, removal and moves, adjacency and dual
// queries, each checked by validate() and, on small inputs, by brute force.
#include "triangulation/triangulation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "geometry/constructions.hpp"
#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
#include "triangulation/random_points.hpp"

namespace tessa::triangulation {

struct TriangulationTestAccess {
  static auto& points(Triangulation& t) { return t.points_; }
  // Vertex i and neighbour slot f of tetrahedron c.
  static uint32_t& vertex(Triangulation& t, TetId c, int i) { return t.records_[c].v[i]; }
  static uint32_t& neighbor(Triangulation& t, TetId c, int f) {
    return t.records_[c].adj[f].packed;
  }
};

namespace {

using geometry::Vec3;
using Tet = std::array<VertexId, 4>;

using test::random_cube;
using test::random_sphere;

std::vector<Vec3> grid(int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) p.push_back({double(i), double(j), double(k)});
  return p;
}

// Finite tetrahedra as sorted vertex tuples.
std::set<Tet> tet_set(const Triangulation& t) {
  std::set<Tet> s;
  t.for_each_finite_tet([&](TetId c) {
    Tet v = {t.vertex(c, 0), t.vertex(c, 1), t.vertex(c, 2), t.vertex(c, 3)};
    std::sort(v.begin(), v.end());
    s.insert(v);
  });
  return s;
}

// Finite tetrahedra as sorted tuples of points (independent of vertex ids).
std::set<std::array<std::array<double, 3>, 4>> geometric_tet_set(const Triangulation& t) {
  std::set<std::array<std::array<double, 3>, 4>> s;
  t.for_each_finite_tet([&](TetId c) {
    std::array<std::array<double, 3>, 4> v;
    for (int i = 0; i < 4; ++i) {
      const Vec3& p = t.point(t.vertex(c, i));
      v[i] = {p.x, p.y, p.z};
    }
    std::sort(v.begin(), v.end());
    s.insert(v);
  });
  return s;
}

double volume(const Triangulation& t) {
  double vol = 0;
  t.for_each_finite_tet([&](TetId c) {
    const Vec3 &a = t.point(t.vertex(c, 0)), &b = t.point(t.vertex(c, 1)),
               &d = t.point(t.vertex(c, 2)), &e = t.point(t.vertex(c, 3));
    vol += dot(cross(b - a, d - a), e - a) / 6.0;
  });
  return vol;
}

// Brute force: every finite tetrahedron's orthogonal sphere is empty of every
// other active vertex (with the same perturbation as the triangulation).
void expect_globally_regular(const Triangulation& t) {
  t.for_each_finite_tet([&](TetId c) {
    for (VertexId v = 0; v < t.vertex_capacity(); ++v) {
      if (!t.is_active(v) || t.index_of(c, v) >= 0) continue;
      ASSERT_FALSE(t.in_conflict(c, t.point(v), t.weight(v), v))
          << "vertex " << v << " in conflict with tetrahedron " << c;
    }
  });
}

// Brute force regular triangulation of points in general position: every
// 4-subset whose orthogonal sphere no other point conflicts with.
std::set<Tet> brute_force(const std::vector<Vec3>& p, const std::vector<double>& w) {
  std::set<Tet> s;
  const size_t n = p.size();
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b)
      for (size_t c = b + 1; c < n; ++c)
        for (size_t d = c + 1; d < n; ++d) {
          size_t i[4] = {a, b, c, d};
          const int o = geometry::orient3d(p[a], p[b], p[c], p[d]);
          if (o == 0) continue;
          if (o < 0) std::swap(i[2], i[3]);
          bool empty = true;
          for (size_t e = 0; e < n && empty; ++e) {
            if (e == a || e == b || e == c || e == d) continue;
            empty = geometry::power_test(p[i[0]], w[i[0]], p[i[1]], w[i[1]], p[i[2]], w[i[2]],
                                         p[i[3]], w[i[3]], p[e], w[e]) < 0;
          }
          if (empty) s.insert({VertexId(a), VertexId(b), VertexId(c), VertexId(d)});
        }
  return s;
}

TEST(Triangulation, RandomCube) {
  const auto pts = random_cube(20000, 7);
  Triangulation t;
  Context ctx;
  const auto ids = t.insert_bulk(ctx, pts);
  ASSERT_EQ(ids.size(), pts.size());
  std::set<VertexId> distinct(ids.begin(), ids.end());
  EXPECT_EQ(distinct.size(), pts.size());
  for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(t.point(ids[i]), pts[i]);
  EXPECT_EQ(t.dimension(), 3);
  EXPECT_EQ(t.number_of_vertices(), pts.size());
  const auto r = t.validate();
  EXPECT_TRUE(r.ok) << r.message;
  // About 6.5 tetrahedra per vertex in a random Delaunay triangulation.
  EXPECT_GT(t.number_of_finite_tets(), 6 * pts.size());
  EXPECT_LT(t.number_of_finite_tets(), 7 * pts.size());
  EXPECT_EQ(ctx.locate_fallbacks(), 0u);
}

TEST(Triangulation, PointsOnSphere) {
  const auto pts = random_sphere(5000, 3);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts);
  EXPECT_EQ(t.number_of_vertices(), pts.size());
  const auto r = t.validate();
  EXPECT_TRUE(r.ok) << r.message;
}

TEST(Triangulation, IncrementalMatchesBulk) {
  const auto pts = random_cube(2000, 11);
  Triangulation a, b;
  Context ca, cb;
  a.insert_bulk(ca, pts, {}, 1, Triangulation::BulkIds::input);
  for (const auto& p : pts) b.insert(cb, p);
  EXPECT_TRUE(b.validate().ok);
  // Same ids (input order) and a unique regular triangulation: same tetrahedra.
  EXPECT_EQ(tet_set(a), tet_set(b));
}

TEST(Triangulation, GridIsFullyDegenerateYetValid) {
  const auto pts = grid(8);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts);
  EXPECT_EQ(t.number_of_vertices(), pts.size());
  const auto r = t.validate();
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_NEAR(volume(t), 7.0 * 7 * 7, 1e-9);
  expect_globally_regular(t);
  EXPECT_GT(geometry::predicate_stats().sos_perturbed, 0u);
}

TEST(Triangulation, GridSameResultForAnyInsertionOrder) {
  // SoS by vertex id: the perturbed triangulation is unique, so inserting the
  // same ids in another order gives the same tetrahedra.
  const auto pts = grid(5);
  Triangulation a, b;
  Context ca, cb;
  a.insert_bulk(ca, pts, {}, 1, Triangulation::BulkIds::input);
  b.insert_bulk(cb, pts, {}, 99, Triangulation::BulkIds::input);
  EXPECT_EQ(tet_set(a), tet_set(b));
}

TEST(Triangulation, CosphericalPoints) {
  // All integer points with x^2 + y^2 + z^2 = 50, exactly cospherical.
  std::vector<Vec3> pts;
  for (int x = -7; x <= 7; ++x)
    for (int y = -7; y <= 7; ++y)
      for (int z = -7; z <= 7; ++z)
        if (x * x + y * y + z * z == 50) pts.push_back({double(x), double(y), double(z)});
  ASSERT_GT(pts.size(), 50u);
  pts.push_back({0, 0, 0});
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts);
  EXPECT_EQ(t.number_of_vertices(), pts.size());
  const auto r = t.validate();
  EXPECT_TRUE(r.ok) << r.message;
  expect_globally_regular(t);
}

TEST(Triangulation, DuplicatePoints) {
  auto pts = random_cube(500, 5);
  const size_t n = pts.size();
  for (size_t i = 0; i < 100; ++i) pts.push_back(pts[i * 3]);
  Triangulation t;
  Context ctx;
  const auto ids = t.insert_bulk(ctx, pts);
  EXPECT_EQ(t.number_of_vertices(), n);
  for (size_t i = 0; i < 100; ++i) {
    // One of the two copies is the vertex; the other maps to it.
    EXPECT_EQ(ids[n + i], ids[i * 3]);
    EXPECT_TRUE(t.is_active(ids[n + i]));
  }
  EXPECT_TRUE(t.validate().ok);
  // Incremental duplicates are reported with the existing vertex.
  const InsertResult r = t.insert(ctx, pts[7]);
  EXPECT_EQ(r.status, InsertStatus::duplicate);
  EXPECT_EQ(r.vertex, ids[7]);
  EXPECT_EQ(t.number_of_vertices(), n);
}

TEST(Triangulation, WeightedMatchesBruteForceWithHiddenPoints) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const auto pts = random_cube(40, seed);
    std::mt19937_64 rng(seed * 77);
    std::uniform_real_distribution<double> u(0.0, 0.05);
    std::vector<double> w(pts.size());
    for (auto& x : w) x = u(rng);
    Triangulation t;
    Context ctx;
    const auto ids = t.insert_bulk(ctx, pts, w, 1, Triangulation::BulkIds::input);
    const auto r = t.validate();
    ASSERT_TRUE(r.ok) << r.message;
    const auto bf = brute_force(pts, w);
    EXPECT_EQ(tet_set(t), bf) << "seed " << seed;
    std::set<VertexId> bf_vertices;
    for (const auto& tet : bf) bf_vertices.insert(tet.begin(), tet.end());
    size_t hidden = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      const bool vertex = t.is_active(VertexId(i));
      EXPECT_EQ(vertex, bf_vertices.count(VertexId(i)) == 1) << "point " << i;
      if (!vertex) {
        ++hidden;
        EXPECT_EQ(ids[i], kNoVertex);
        EXPECT_EQ(t.state(VertexId(i)), VertexState::hidden);
      }
    }
    EXPECT_EQ(hidden, t.number_of_hidden());
    EXPECT_EQ(t.number_of_vertices(), pts.size() - hidden);
  }
}

TEST(Triangulation, HeavyPointHidesItsNeighbours) {
  const auto pts = random_cube(300, 9);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts);
  const InsertResult r = t.insert(ctx, {0.5, 0.5, 0.5}, 0.1);
  EXPECT_EQ(r.status, InsertStatus::inserted);
  EXPECT_GT(r.hidden_vertices, 0u);
  EXPECT_EQ(t.number_of_vertices(), pts.size() + 1 - r.hidden_vertices);
  EXPECT_TRUE(t.validate().ok);
  expect_globally_regular(t);
  // A light point near a heavy one is hidden and not stored.
  const size_t cap = t.vertex_capacity();
  const InsertResult h = t.insert(ctx, {0.5, 0.5, 0.501}, 0.0);
  EXPECT_EQ(h.status, InsertStatus::hidden);
  EXPECT_EQ(h.vertex, kNoVertex);
  EXPECT_EQ(t.vertex_capacity(), cap);
  EXPECT_TRUE(t.validate().ok);
}

TEST(Triangulation, PointsOutsideTheHullAndOnItsPlanes) {
  // Grid first, then points on the extensions of its faces and outside.
  auto pts = grid(3);
  for (int i = -1; i <= 3; ++i)
    for (int j = -1; j <= 3; ++j) {
      pts.push_back({double(i), double(j), 2.0});   // on the top face plane
      pts.push_back({double(i), double(j), -1.0});  // below
    }
  Triangulation t;
  Context ctx;
  for (const auto& p : pts) t.insert(ctx, p);
  const auto r = t.validate();
  EXPECT_TRUE(r.ok) << r.message;
  expect_globally_regular(t);
}

TEST(Triangulation, RemoveEveryVertexInRandomOrder) {
  for (int kind = 0; kind < 3; ++kind) {
    std::vector<Vec3> pts =
        kind == 0 ? random_cube(60, 4) : (kind == 1 ? grid(4) : random_sphere(50, 2));
    std::vector<double> w;
    if (kind == 0) {
      std::mt19937_64 rng(5);
      std::uniform_real_distribution<double> u(0.0, 0.01);
      for (size_t i = 0; i < pts.size(); ++i) w.push_back(u(rng));
    }
    Triangulation t;
    Context ctx;
    t.insert_bulk(ctx, pts, w);
    std::vector<VertexId> alive;
    for (VertexId v = 0; v < t.vertex_capacity(); ++v)
      if (t.is_active(v)) alive.push_back(v);
    std::mt19937_64 rng(kind + 1);
    std::shuffle(alive.begin(), alive.end(), rng);
    while (alive.size() > 4) {
      const VertexId v = alive.back();
      alive.pop_back();
      try {
        t.remove(ctx, v);
      } catch (const InputError&) {
        // Only allowed when the rest would be flat.
        std::vector<Vec3> rest;
        for (VertexId u : alive) rest.push_back(t.point(u));
        bool flat = true;
        for (size_t i = 3; i < rest.size() && flat; ++i)
          flat = geometry::orient3d(rest[0], rest[1], rest[2], rest[i]) == 0;
        EXPECT_TRUE(flat);
        break;
      }
      const auto r = t.validate();
      ASSERT_TRUE(r.ok) << "kind " << kind << " after removing " << v << ": " << r.message;
      EXPECT_EQ(t.number_of_vertices(), alive.size());
      // The same as triangulating the remaining points afresh (same id order).
      std::vector<VertexId> sorted = alive;
      std::sort(sorted.begin(), sorted.end());
      std::vector<Vec3> rest;
      std::vector<double> rw;
      for (VertexId u : sorted) {
        rest.push_back(t.point(u));
        if (!w.empty()) rw.push_back(t.weight(u));
      }
      Triangulation fresh;
      Context fresh_ctx;
      fresh.insert_bulk(fresh_ctx, rest, rw, 1, Triangulation::BulkIds::input);
      if (fresh.dimension() == 3) {
        ASSERT_EQ(geometric_tet_set(t), geometric_tet_set(fresh)) << "kind " << kind;
      }
    }
  }
}

TEST(Triangulation, RemoveHullVertexOverFlatLink) {
  // A square pyramid over a 3x3 grid of the plane z = 0 plus points below:
  // removing the apex leaves a flat link.
  std::vector<Vec3> pts;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) pts.push_back({double(i), double(j), 0.0});
  pts.push_back({1.0, 1.0, -1.0});
  pts.push_back({1.1, 0.9, -2.0});
  pts.push_back({1.0, 1.0, 5.0});  // apex
  Triangulation t;
  Context ctx;
  const auto ids = t.insert_bulk(ctx, pts);
  ASSERT_TRUE(t.validate().ok);
  t.remove(ctx, ids.back());
  const auto r = t.validate();
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(t.number_of_vertices(), pts.size() - 1);
}

TEST(Triangulation, RemoveRefusesToFlatten) {
  std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.3, 0.3, 1}};
  Triangulation t;
  Context ctx;
  const auto ids = t.insert_bulk(ctx, pts);
  EXPECT_THROW(t.remove(ctx, ids[4]), InputError);
  EXPECT_TRUE(t.validate().ok);
  EXPECT_THROW(t.remove(ctx, 1234), InputError);
}

TEST(Triangulation, MovesKeepIdsAndRegularity) {
  auto pts = random_cube(300, 12);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts, {}, 1, Triangulation::BulkIds::input);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.02, 0.02), big(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const VertexId v = VertexId(rng() % pts.size());
    if (!t.is_active(v)) continue;
    // Small moves (what smoothers do) and large jumps.
    Vec3 p =
        k % 4 == 0 ? Vec3{big(rng), big(rng), big(rng)} : t.point(v) + Vec3{u(rng), u(rng), u(rng)};
    const InsertStatus s = t.move(ctx, v, p);
    ASSERT_EQ(s, InsertStatus::inserted);
    ASSERT_TRUE(t.is_active(v));
    EXPECT_EQ(t.point(v), p);
    pts[v] = p;
  }
  const auto r = t.validate();
  ASSERT_TRUE(r.ok) << r.message;
  Triangulation fresh;
  Context fresh_ctx;
  fresh.insert_bulk(fresh_ctx, pts, {}, 1, Triangulation::BulkIds::input);
  EXPECT_EQ(tet_set(t), tet_set(fresh));
  // Weight changes: the exuder's move.
  for (VertexId v = 0; v < 50; ++v) t.move(ctx, v, t.point(v), 1e-4 * double(v % 5));
  EXPECT_TRUE(t.validate().ok);
  expect_globally_regular(t);
}

// Every slot's four vertices, and the set of vertices (the state a
// refused move must leave as it was, ids included).
std::vector<Tet> slots_of(const Triangulation& t) {
  std::vector<Tet> s;
  t.for_each_tet([&](TetId c) {
    if (s.size() <= c) s.resize(size_t(c) + 1, Tet{kNoVertex, kNoVertex, kNoVertex, kNoVertex});
    s[c] = {t.vertex(c, 0), t.vertex(c, 1), t.vertex(c, 2), t.vertex(c, 3)};
  });
  return s;
}

// A move that would hide a vertex: allowed, the triangulation loses it;
// refused, nothing changes, not even a tetrahedron id.
TEST(Triangulation, RefusedHidingMovesChangeNothing) {
  const auto pts = random_cube(200, 31);
  Triangulation base;
  Context base_ctx;
  base.insert_bulk(base_ctx, pts, {}, 1, Triangulation::BulkIds::input);
  auto interior = [&](VertexId x) {
    std::vector<TetId> star;
    base.incident_tets(base_ctx, x, star);
    return std::none_of(star.begin(), star.end(), [&](TetId c) { return base.is_infinite(c); });
  };
  // Two neighbours inside the hull; the heavy one's weight is 0.3 times its
  // squared shortest edge (the exuder's bound: nothing is hidden yet).
  VertexId v = kNoVertex, u = kNoVertex;
  for (VertexId x = 0; x < 200 && u == kNoVertex; ++x) {
    if (!interior(x)) continue;
    std::vector<TetId> star;
    base.incident_tets(base_ctx, x, star);
    for (TetId c : star)
      for (int i = 0; i < 4 && u == kNoVertex; ++i)
        if (base.vertex(c, i) != x && interior(base.vertex(c, i))) v = x, u = base.vertex(c, i);
  }
  ASSERT_NE(u, kNoVertex);
  auto shortest2 = [&](VertexId x) {
    std::vector<TetId> star;
    base.incident_tets(base_ctx, x, star);
    double best = INFINITY;
    for (TetId c : star)
      for (int i = 0; i < 4; ++i)
        if (base.vertex(c, i) != x && base.vertex(c, i) != kGhost)
          best = std::min(best, squared_distance(base.point(x), base.point(base.vertex(c, i))));
    return best;
  };
  // Next to a heavy u, v is hidden; heavy next to u, v hides it.
  for (const bool heavy_v : {false, true}) {
    SCOPED_TRACE(heavy_v ? "v hides u" : "u hides v");
    Triangulation t = base;
    Context ctx;  // t's own
    const VertexId heavy = heavy_v ? v : u;
    ASSERT_EQ(
        t.move(ctx, heavy, t.point(heavy), 0.3 * shortest2(heavy), Triangulation::Hiding::refuse),
        InsertStatus::inserted);
    ASSERT_TRUE(t.is_active(u) && t.is_active(v));
    const Vec3 p = t.point(u) + 1e-3 * (t.point(v) - t.point(u));
    const double w = t.weight(v);
    const auto slots = slots_of(t);
    const size_t n = t.number_of_vertices(), tets = t.number_of_tets();
    ASSERT_EQ(t.move(ctx, v, p, w, Triangulation::Hiding::refuse), InsertStatus::rejected);
    EXPECT_EQ(slots_of(t), slots);
    EXPECT_EQ(t.number_of_vertices(), n);
    EXPECT_EQ(t.number_of_tets(), tets);
    EXPECT_TRUE(t.is_active(u) && t.is_active(v));
    EXPECT_EQ(t.point(v), base.point(v));
    EXPECT_EQ(t.weight(v), w);
    EXPECT_TRUE(ctx.created().empty() && ctx.removed().empty());
    const auto r = t.validate();
    ASSERT_TRUE(r.ok) << r.message;
    expect_globally_regular(t);
    EXPECT_THROW(t.undo_move(ctx), InternalError);  // nothing to undo
    // The triangulation goes on working: an ordinary move, and its undo.
    const Vec3 q = t.point(v) + 0.01 * (t.point(v) - t.point(u));
    ASSERT_EQ(t.move(ctx, v, q, w, Triangulation::Hiding::refuse), InsertStatus::inserted);
    t.undo_move(ctx);
    EXPECT_TRUE(t.validate().ok);
    EXPECT_EQ(tet_set(t), [&] {
      std::set<Tet> s;
      for (const Tet& x : slots)
        if (x[0] != kNoVertex && std::find(x.begin(), x.end(), kGhost) == x.end()) {
          Tet y = x;
          std::sort(y.begin(), y.end());
          s.insert(y);
        }
      return s;
    }());
    // Allowed, the same move hides a vertex.
    const InsertStatus allowed = t.move(ctx, v, p, w);
    if (heavy_v) {
      EXPECT_EQ(allowed, InsertStatus::inserted);
      EXPECT_FALSE(t.is_active(u));
    } else {
      EXPECT_EQ(allowed, InsertStatus::hidden);
      EXPECT_FALSE(t.is_active(v));
    }
    EXPECT_TRUE(t.validate().ok);
  }
}

// An insertion that would hide a vertex: with Hiding::refuse it is
// rejected and nothing changes (the Mover relies on removing an inserted
// vertex giving the triangulation back); allowed, the vertex is hidden.
TEST(Triangulation, RefusedHidingInsertionsChangeNothing) {
  const auto pts = random_cube(200, 31);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts, {}, 1, Triangulation::BulkIds::input);
  // A vertex inside the hull and its nearest neighbour.
  VertexId u = kNoVertex;
  double nearest2 = INFINITY;
  for (VertexId x = 0; x < 200 && u == kNoVertex; ++x) {
    std::vector<TetId> star;
    t.incident_tets(ctx, x, star);
    if (std::any_of(star.begin(), star.end(), [&](TetId c) { return t.is_infinite(c); })) continue;
    u = x;
    for (TetId c : star)
      for (int i = 0; i < 4; ++i)
        if (t.vertex(c, i) != u)
          nearest2 = std::min(nearest2, squared_distance(t.point(u), t.point(t.vertex(c, i))));
  }
  ASSERT_NE(u, kNoVertex);
  // Next to u and heavy enough to hide it.
  const Vec3 p = t.point(u) + Vec3{1e-4, 0, 0};
  const double w = 0.25 * nearest2;
  const auto slots = slots_of(t);
  const size_t n = t.number_of_vertices();
  const auto accept_all = [](std::span<const TetId>) { return true; };
  const auto refused = t.insert(ctx, p, w, kNoTet, accept_all, Triangulation::Hiding::refuse);
  EXPECT_EQ(refused.status, InsertStatus::rejected);
  EXPECT_EQ(slots_of(t), slots);
  EXPECT_EQ(t.number_of_vertices(), n);
  EXPECT_TRUE(t.is_active(u));
  ASSERT_TRUE(t.validate().ok);
  // A point that hides nothing is inserted as usual with the same option.
  const Vec3 q = t.point(u) + 0.3 * std::sqrt(nearest2) * Vec3{0, 0, 1};
  EXPECT_EQ(t.insert(ctx, q, 0.0, kNoTet, accept_all, Triangulation::Hiding::refuse).status,
            InsertStatus::inserted);
  // Allowed, the heavy point hides u.
  const auto allowed = t.insert(ctx, p, w, kNoTet, accept_all);
  EXPECT_EQ(allowed.status, InsertStatus::inserted);
  EXPECT_GT(allowed.hidden_vertices, 0u);
  EXPECT_FALSE(t.is_active(u));
  EXPECT_TRUE(t.validate().ok);
}

TEST(Triangulation, AdjacencyQueries) {
  const auto pts = random_cube(400, 21);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts);
  for (VertexId v = 0; v < 400; v += 37) {
    std::vector<TetId> inc;
    t.incident_tets(ctx, v, inc);
    std::set<TetId> brute;
    t.for_each_tet([&](TetId c) {
      if (t.index_of(c, v) >= 0) brute.insert(c);
    });
    EXPECT_EQ(std::set<TetId>(inc.begin(), inc.end()), brute);
    EXPECT_EQ(inc.size(), brute.size());
    std::vector<VertexId> adj;
    t.adjacent_vertices(ctx, v, adj);
    for (VertexId u : adj) {
      TetId c;
      int i, j;
      ASSERT_TRUE(t.find_edge(ctx, v, u, c, i, j));
      std::vector<TetId> ring;
      t.tets_around_edge(c, i, j, ring);
      size_t count = 0;
      t.for_each_tet([&](TetId x) { count += t.index_of(x, v) >= 0 && t.index_of(x, u) >= 0; });
      EXPECT_EQ(ring.size(), count);
      // Consecutive tetrahedra of the ring are neighbours.
      for (size_t k = 0; k < ring.size(); ++k) {
        const TetId a = ring[k], b = ring[(k + 1) % ring.size()];
        bool adjacent = false;
        for (int f = 0; f < 4; ++f) adjacent |= t.neighbor(a, f) == b;
        EXPECT_TRUE(adjacent);
      }
    }
  }
  // The two tetrahedra of a facet.
  t.for_each_tet([&](TetId c) {
    for (int f = 0; f < 4; ++f) {
      const TetId n = t.neighbor(c, f);
      const int g = t.mirror_index(c, f);
      EXPECT_EQ(t.neighbor(n, g), c);
      TetId c2;
      int f2;
      const VertexId a = t.vertex(c, kFacet[f][0]), b = t.vertex(c, kFacet[f][1]),
                     d = t.vertex(c, kFacet[f][2]);
      if (a == kGhost || b == kGhost || d == kGhost) continue;
      ASSERT_TRUE(t.find_facet(ctx, a, b, d, c2, f2));
      EXPECT_TRUE((c2 == c && f2 == f) || (c2 == n && f2 == g));
    }
  });
}

TEST(Triangulation, Duals) {
  const auto pts = random_cube(300, 8);
  std::vector<double> w(pts.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = 1e-3 * double(i % 7);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts, w);
  size_t rays = 0;
  t.for_each_finite_tet([&](TetId c) {
    const Vec3 z = t.dual(c);
    // Equal power distance to the four weighted vertices.
    const VertexId v0 = t.vertex(c, 0);
    const double p0 = squared_distance(z, t.point(v0)) - t.weight(v0);
    for (int i = 1; i < 4; ++i) {
      const VertexId v = t.vertex(c, i);
      EXPECT_NEAR(squared_distance(z, t.point(v)) - t.weight(v), p0, 1e-9 * (1 + std::fabs(p0)));
    }
    for (int f = 0; f < 4; ++f) {
      const DualOfFacet d = t.dual(c, f);
      EXPECT_EQ(d.source, z);
      if (!d.is_ray) {
        EXPECT_EQ(d.target_or_direction, t.dual(t.neighbor(c, f)));
        continue;
      }
      ++rays;
      // Hull facet: the ray points away from the tetrahedron's vertex f.
      const Vec3& a = t.point(t.vertex(c, kFacet[f][0]));
      EXPECT_LT(dot(d.target_or_direction, t.point(t.vertex(c, f)) - a), 0);
    }
  });
  EXPECT_GT(rays, 0u);
}

TEST(Triangulation, CavityFilterSeesTheConflictZoneAndMayRefuse) {
  const auto pts = random_cube(500, 41);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts);
  const auto before = tet_set(t);
  const size_t cap = t.vertex_capacity();
  const Vec3 p{0.5, 0.5, 0.5};
  std::vector<TetId> seen;
  const InsertResult r = t.insert(ctx, p, 0.0, kNoTet, [&](std::span<const TetId> cavity) {
    seen.assign(cavity.begin(), cavity.end());
    return false;
  });
  EXPECT_EQ(r.status, InsertStatus::rejected);
  EXPECT_EQ(t.vertex_capacity(), cap);
  EXPECT_EQ(tet_set(t), before);  // nothing changed
  ASSERT_TRUE(t.validate().ok);
  // The zone it saw is exactly the tetrahedra in conflict with p.
  std::set<TetId> brute;
  t.for_each_tet([&](TetId c) {
    if (t.in_conflict(c, p, 0.0, VertexId(cap))) brute.insert(c);
  });
  EXPECT_EQ(std::set<TetId>(seen.begin(), seen.end()), brute);
  // Accepting inserts as usual, deleting that zone.
  const InsertResult ok =
      t.insert(ctx, p, 0.0, kNoTet, [](std::span<const TetId>) { return true; });
  EXPECT_EQ(ok.status, InsertStatus::inserted);
  EXPECT_EQ(std::set<TetId>(ctx.removed().begin(), ctx.removed().end()), brute);
  EXPECT_TRUE(t.validate().ok);
}

TEST(Triangulation, BadInput) {
  Triangulation t;
  Context ctx;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(t.insert(ctx, {nan, 0, 0}), InputError);
  EXPECT_THROW(t.insert(ctx, {0, inf, 0}), InputError);
  EXPECT_THROW(t.insert(ctx, {0, 0, 0}, nan), InputError);
  EXPECT_THROW(t.insert(ctx, {1e300, 0, 0}), InputError);
  EXPECT_THROW(t.insert(ctx, {1e-300, 0, 0}), InputError);
  std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {nan, 0, 0}};
  EXPECT_THROW(t.insert_bulk(ctx, pts), InputError);
  EXPECT_EQ(t.vertex_capacity(), 0u);  // nothing inserted
  std::vector<double> two = {0, 0};
  std::vector<Vec3> three = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(t.insert_bulk(ctx, three, two), InputError);
}

TEST(Triangulation, CoplanarInputStaysPending) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 100; ++i) pts.push_back({double(i % 10), double(i / 10), 0.0});
  Triangulation t;
  Context ctx;
  const auto ids = t.insert_bulk(ctx, pts);
  EXPECT_EQ(t.dimension(), -1);
  EXPECT_EQ(t.number_of_vertices(), 0u);
  for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(t.state(ids[i]), VertexState::pending);
  EXPECT_THROW(t.locate(ctx, {0, 0, 0}), InputError);
  // One point off the plane makes it 3D, and every pending point is placed.
  const InsertResult r = t.insert(ctx, {3, 3, 1});
  EXPECT_EQ(r.status, InsertStatus::inserted);
  EXPECT_EQ(t.dimension(), 3);
  EXPECT_EQ(t.number_of_vertices(), 101u);
  EXPECT_TRUE(t.validate().ok);
}

TEST(Triangulation, Deterministic) {
  const auto pts = random_sphere(3000, 17);
  Triangulation a, b;
  Context ca, cb;
  a.insert_bulk(ca, pts, {}, 5);
  b.insert_bulk(cb, pts, {}, 5);
  ASSERT_EQ(a.tet_capacity(), b.tet_capacity());
  for (TetId c = 0; c < a.tet_capacity(); ++c)
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(a.vertex(c, i), b.vertex(c, i));
      ASSERT_EQ(a.neighbor(c, i), b.neighbor(c, i));
    }
}

TEST(Triangulation, ValidatorCatchesCorruption) {
  // The checker must be able to fail.
  const auto pts = random_cube(200, 31);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts);
  ASSERT_TRUE(t.validate().ok);
  TetId finite = 0;
  while (t.is_infinite(finite)) ++finite;
  {
    Triangulation bad = t;  // a vertex moved without updating the connectivity
    const VertexId v = bad.vertex(finite, 0);
    TriangulationTestAccess::points(bad)[v] += Vec3{0.3, -0.2, 0.25};
    EXPECT_FALSE(bad.validate().ok);
  }
  {
    Triangulation bad = t;  // orientation flipped
    std::swap(TriangulationTestAccess::vertex(bad, finite, 0),
              TriangulationTestAccess::vertex(bad, finite, 1));
    EXPECT_FALSE(bad.validate().ok);
  }
  {
    Triangulation bad = t;  // neighbour relation broken
    std::swap(TriangulationTestAccess::neighbor(bad, finite, 0),
              TriangulationTestAccess::neighbor(bad, finite, 1));
    EXPECT_FALSE(bad.validate().ok);
  }
  {
    Triangulation bad = t;  // a point moved slightly: locally non-regular only
    Context bad_ctx;
    const VertexId v = bad.vertex(finite, 0);
    std::vector<TetId> star;
    bad.incident_tets(bad_ctx, v, star);
    // Move v towards the circumcentre of a tetrahedron not incident to it.
    TetId far = finite;
    for (TetId c : star)
      for (int f = 0; f < 4; ++f) {
        const TetId n = bad.neighbor(c, f);
        if (bad.index_of(n, v) < 0 && !bad.is_infinite(n)) far = n;
      }
    ASSERT_NE(far, finite);
    TriangulationTestAccess::points(bad)[v] = bad.dual(far);
    EXPECT_FALSE(bad.validate().ok);
  }
}

}  // namespace
}  // namespace tessa::triangulation
