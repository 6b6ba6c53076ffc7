// Triangulation::move's contract (triangulation.hpp): after a move, every
// live tetrahedron not in the context's created() existed before with the
// same vertices, every tetrahedron that existed before and is not in its
// removed() still exists with the same vertices, a move that keeps
// the star's combinatorics reports the star as both lists, and moving a
// vertex back restores the same tetrahedra. Small and large moves, with and
// without weights, on random points; validate() after every move.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "triangulation/random_points.hpp"
#include "triangulation/triangulation.hpp"

namespace tessa::triangulation {
namespace {

using geometry::Vec3;
using Quad = std::array<VertexId, 4>;

using test::random_cube;

Quad vertices_of(const Triangulation& t, TetId c) {
  return {t.vertex(c, 0), t.vertex(c, 1), t.vertex(c, 2), t.vertex(c, 3)};
}

constexpr Quad kDead{kNoVertex, kNoVertex, kNoVertex, kNoVertex};

// Every tetrahedron slot: the vertices of the live tetrahedron (finite or
// infinite) in their stored order, kDead for a free slot.
std::vector<Quad> snapshot(const Triangulation& t) {
  std::vector<Quad> s(t.tet_capacity(), kDead);
  t.for_each_tet([&](TetId c) { s[c] = vertices_of(t, c); });
  return s;
}

bool existed(const std::vector<Quad>& before, TetId c) {
  return c < before.size() && before[c] != kDead;
}

// Every live tetrahedron as a sorted vertex quadruple (the ghost included),
// in sorted order: the triangulation independently of tetrahedron ids.
std::vector<Quad> quad_set(const Triangulation& t) {
  std::vector<Quad> s;
  t.for_each_tet([&](TetId c) {
    Quad q = vertices_of(t, c);
    std::sort(q.begin(), q.end());
    s.push_back(q);
  });
  std::sort(s.begin(), s.end());
  return s;
}

struct MoveCounts {
  size_t moves = 0, kept_combinatorics = 0, changed_combinatorics = 0, hidden = 0;
};

// Moves v to (p, w) through ctx and checks the contract of ctx's two lists
// against the triangulation before the move.
void move_and_check(Triangulation& t, Context& ctx, VertexId v, const Vec3& p, double w,
                    MoveCounts& counts) {
  const auto before = snapshot(t);
  const auto quads_before = quad_set(t);
  std::vector<TetId> star;
  t.incident_tets(ctx, v, star);
  const bool hull_vertex =
      std::any_of(star.begin(), star.end(), [&](TetId c) { return t.is_infinite(c); });

  const InsertStatus status = t.move(ctx, v, p, w);
  ++counts.moves;
  const auto report = t.validate();
  ASSERT_TRUE(report.ok) << "after moving vertex " << v << ": " << report.message;
  if (status == InsertStatus::inserted) {
    ASSERT_TRUE(t.is_active(v));
    EXPECT_EQ(t.point(v), p);
    EXPECT_EQ(t.weight(v), w);
  } else {
    ++counts.hidden;
    EXPECT_FALSE(t.is_active(v));
  }

  const std::set<TetId> removed(ctx.removed().begin(), ctx.removed().end());
  const std::set<TetId> created(ctx.created().begin(), ctx.created().end());
  // The removed ones existed before; the created ones are alive now.
  for (TetId c : removed) ASSERT_TRUE(existed(before, c)) << "removed " << c << " did not exist";
  for (TetId c : created) ASSERT_TRUE(t.is_tet(c)) << "created " << c << " is not alive";
  // Every live tetrahedron not created existed before, unchanged.
  size_t untouched = 0;
  t.for_each_tet([&](TetId c) {
    if (created.count(c)) return;
    ++untouched;
    ASSERT_TRUE(existed(before, c)) << "tetrahedron " << c << " is new but not listed as created";
    ASSERT_EQ(before[c], vertices_of(t, c)) << "tetrahedron " << c << " changed unlisted";
  });
  // Every tetrahedron of before not removed is still there, unchanged.
  for (TetId c = 0; c < before.size(); ++c) {
    if (before[c] == kDead || removed.count(c)) continue;
    ASSERT_TRUE(t.is_tet(c)) << "tetrahedron " << c << " died but is not listed as removed";
    ASSERT_EQ(vertices_of(t, c), before[c]) << "tetrahedron " << c << " changed but is not listed";
  }
  EXPECT_EQ(untouched + created.size(), t.number_of_tets());

  if (status != InsertStatus::inserted) return;
  // Same tetrahedra as before (as vertex sets): the star kept its
  // combinatorics, and an interior vertex's move is then done in place, the
  // star being both lists.
  if (quad_set(t) == quads_before) {
    ++counts.kept_combinatorics;
    if (!hull_vertex) {
      const std::set<TetId> star_set(star.begin(), star.end());
      EXPECT_EQ(removed, star_set) << "vertex " << v;
      EXPECT_EQ(created, star_set) << "vertex " << v;
    }
  } else {
    ++counts.changed_combinatorics;
  }
}

// A random vertex that is still active.
VertexId random_active(const Triangulation& t, std::mt19937_64& rng, size_t n) {
  while (true) {
    const VertexId v = VertexId(rng() % n);
    if (t.is_active(v)) return v;
  }
}

// The triangulation of the points, built through ctx (which the test then
// moves through).
Triangulation build(Context& ctx, const std::vector<Vec3>& pts,
                    const std::vector<double>& weights) {
  Triangulation t;
  t.insert_bulk(ctx, pts, weights, 1, Triangulation::BulkIds::input);
  return t;
}

constexpr size_t kPoints = 150;

// n moves of random active vertices through ctx, each to the point and
// weight `to(v, rng)` gives, checked by move_and_check; stops at a fatal
// failure.
template <class To>
MoveCounts move_randomly(Triangulation& t, Context& ctx, uint64_t seed, int n, To to) {
  std::mt19937_64 rng(seed);
  MoveCounts counts;
  for (int k = 0; k < n; ++k) {
    const VertexId v = random_active(t, rng, kPoints);
    const auto [p, w] = to(v, rng);
    move_and_check(t, ctx, v, p, w, counts);
    if (::testing::Test::HasFatalFailure()) break;
  }
  return counts;
}

TEST(MoveLists, TinyMovesKeepTheStarAndListIt) {
  Context ctx;
  Triangulation t = build(ctx, random_cube(kPoints, 5), {});
  std::uniform_real_distribution<double> u(-1e-6, 1e-6);
  const MoveCounts counts = move_randomly(t, ctx, 11, 150, [&](VertexId v, std::mt19937_64& rng) {
    return std::pair{Vec3(t.point(v) + Vec3{u(rng), u(rng), u(rng)}), double(0.0)};
  });
  if (HasFatalFailure()) return;
  // Nearly all of them keep the combinatorics.
  EXPECT_GT(counts.kept_combinatorics, 120u);
}

TEST(MoveLists, SmallMovesUnweighted) {
  Context ctx;
  Triangulation t = build(ctx, random_cube(kPoints, 6), {});
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  const MoveCounts counts = move_randomly(t, ctx, 12, 200, [&](VertexId v, std::mt19937_64& rng) {
    return std::pair{Vec3(t.point(v) + Vec3{u(rng), u(rng), u(rng)}), double(0.0)};
  });
  if (HasFatalFailure()) return;
  // Both kinds occur.
  EXPECT_GT(counts.kept_combinatorics, 0u);
  EXPECT_GT(counts.changed_combinatorics, 0u);
  EXPECT_EQ(counts.hidden, 0u);
}

TEST(MoveLists, LargeMovesUnweighted) {
  Context ctx;
  Triangulation t = build(ctx, random_cube(kPoints, 7), {});
  // Anywhere in and around the cube: vertices join and leave the hull.
  std::uniform_real_distribution<double> u(-0.3, 1.3);
  const MoveCounts counts = move_randomly(t, ctx, 13, 150, [&](VertexId, std::mt19937_64& rng) {
    return std::pair{Vec3{u(rng), u(rng), u(rng)}, 0.0};
  });
  if (HasFatalFailure()) return;
  EXPECT_GT(counts.changed_combinatorics, 140u);
}

std::vector<double> random_weights(size_t n, double max, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, max);
  std::vector<double> w(n);
  for (double& x : w) x = u(rng);
  return w;
}

// Weights up to 1e-4: the points are about 0.19 apart, so that no weight
// hides a point (a point must come within about 0.01 of a heavier one).
constexpr double kMaxWeight = 1e-4;

// Moves of a size that often changes the star: each path of move()
// (kept star, re-coned region, re-coned with one 2-3 flip, removal and
// re-insertion) occurs; every tenth move the triangulation is the one built
// from scratch from the same points and weights, and every third move is
// undone and gives back the same tetrahedra.
TEST(MoveLists, EveryPathGivesTheTriangulationOfThePoints) {
  for (const bool weighted : {false, true}) {
    SCOPED_TRACE(weighted ? "weighted" : "unweighted");
    const auto weights = weighted ? random_weights(kPoints, kMaxWeight, 3) : std::vector<double>{};
    Context ctx;
    Triangulation t = build(ctx, random_cube(kPoints, 21), weights);
    std::mt19937_64 rng(22);
    std::uniform_real_distribution<double> u(-0.06, 0.06);
    MoveCounts counts;
    for (int k = 0; k < 300; ++k) {
      const VertexId v = random_active(t, rng, kPoints);
      const Vec3 step{u(rng), u(rng), u(rng)};
      if (k % 3 == 2) {  // moved and undone: the same tetrahedra as before
        const auto quads = quad_set(t);
        ASSERT_EQ(t.move(ctx, v, t.point(v) + step, t.weight(v)), InsertStatus::inserted);
        t.undo_move(ctx);
        ASSERT_TRUE(t.validate().ok);
        ASSERT_EQ(quad_set(t), quads) << "undo of move " << k;
        continue;
      }
      move_and_check(t, ctx, v, t.point(v) + step, t.weight(v), counts);
      if (HasFatalFailure()) return;
      if (k % 10 != 9) continue;
      std::vector<Vec3> pts;
      std::vector<double> ws;
      for (VertexId x = 0; x < t.vertex_capacity(); ++x) {
        pts.push_back(t.point(x));
        ws.push_back(t.weight(x));
      }
      Triangulation fresh;
      Context fresh_ctx;  // fresh's own: ctx's lists stay those of t's moves
      for (size_t i = 0; i < pts.size(); ++i) fresh.insert(fresh_ctx, pts[i], ws[i]);
      ASSERT_EQ(quad_set(fresh), quad_set(t)) << "after move " << k;
    }
    const auto& st = ctx.move_stats();
    EXPECT_GT(st.in_place, 0u);
    EXPECT_GT(st.recone - st.recone_flip, 0u);
    EXPECT_GT(st.recone_flip, 0u);
    EXPECT_GT(st.general, 0u);
  }
}

TEST(MoveLists, SmallMovesWeighted) {
  Context ctx;
  Triangulation t = build(ctx, random_cube(kPoints, 8), random_weights(kPoints, kMaxWeight, 1));
  ASSERT_TRUE(t.is_weighted());
  std::uniform_real_distribution<double> u(-0.02, 0.02), w(0.0, kMaxWeight);
  const MoveCounts counts = move_randomly(t, ctx, 14, 200, [&](VertexId v, std::mt19937_64& rng) {
    return std::pair{Vec3(t.point(v) + Vec3{u(rng), u(rng), u(rng)}), double(w(rng))};
  });
  if (HasFatalFailure()) return;
  EXPECT_GT(counts.kept_combinatorics, 0u);
  EXPECT_GT(counts.changed_combinatorics, 0u);
}

TEST(MoveLists, WeightChangesOnly) {
  // The exuder's move: the point stays, the weight grows (from zero: the
  // triangulation becomes weighted on the first one).
  Context ctx;
  Triangulation t = build(ctx, random_cube(kPoints, 9), {});
  std::uniform_real_distribution<double> w(0.0, 4 * kMaxWeight);
  const MoveCounts counts = move_randomly(t, ctx, 15, 150, [&](VertexId v, std::mt19937_64& rng) {
    return std::pair{Vec3(t.point(v)), double(w(rng))};
  });
  if (HasFatalFailure()) return;
  EXPECT_TRUE(t.is_weighted());
  EXPECT_GT(counts.kept_combinatorics, 0u);
  EXPECT_GT(counts.changed_combinatorics, 0u);
}

TEST(MoveLists, LargeMovesWeighted) {
  Context ctx;
  Triangulation t = build(ctx, random_cube(kPoints, 10), random_weights(kPoints, kMaxWeight, 2));
  std::uniform_real_distribution<double> u(-0.3, 1.3), w(0.0, kMaxWeight);
  const MoveCounts counts = move_randomly(t, ctx, 16, 150, [&](VertexId, std::mt19937_64& rng) {
    return std::pair{Vec3({u(rng), u(rng), u(rng)}), double(w(rng))};
  });
  if (HasFatalFailure()) return;
  EXPECT_GT(counts.changed_combinatorics, 140u);
}

// Moves v away and back through ctx: the same tetrahedra (as vertex sets)
// as before.
void expect_move_back_restores(Triangulation& t, Context& ctx, VertexId v, const Vec3& p,
                               double w) {
  const auto quads = quad_set(t);
  const size_t vertices = t.number_of_vertices();
  const Vec3 home = t.point(v);
  const double home_weight = t.weight(v);
  MoveCounts counts;
  move_and_check(t, ctx, v, p, w, counts);
  if (::testing::Test::HasFatalFailure()) return;
  ASSERT_TRUE(t.is_active(v)) << "vertex " << v << " got hidden";
  ASSERT_EQ(t.number_of_vertices(), vertices) << "the move hid other vertices";
  move_and_check(t, ctx, v, home, home_weight, counts);
  if (::testing::Test::HasFatalFailure()) return;
  EXPECT_EQ(quad_set(t), quads) << "vertex " << v;
}

TEST(MoveLists, MovingBackRestoresTheTetrahedra) {
  for (bool weighted : {false, true}) {
    Context ctx;
    Triangulation t =
        build(ctx, random_cube(kPoints, 17),
              weighted ? random_weights(kPoints, kMaxWeight, 3) : std::vector<double>{});
    std::mt19937_64 rng(18);
    std::uniform_real_distribution<double> small(-0.02, 0.02), large(-0.3, 1.3), w(0.0, kMaxWeight);
    for (int k = 0; k < 60; ++k) {
      const VertexId v = random_active(t, rng, kPoints);
      const Vec3 p = k % 2 ? t.point(v) + Vec3{small(rng), small(rng), small(rng)}
                           : Vec3{large(rng), large(rng), large(rng)};
      expect_move_back_restores(t, ctx, v, p, weighted ? w(rng) : 0.0);
      if (HasFatalFailure()) return;
    }
  }
}

}  // namespace
}  // namespace tessa::triangulation
