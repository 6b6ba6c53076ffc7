// Tests of triangulation::Context: operations through several contexts in
// turn give the triangulation one context gives, each context's lists
// describe its own last operation (insert, remove, move, undo), the same
// calls through fresh contexts give byte-identical arrays (and through a
// context after reset(), on a cleared triangulation), and a journal undoes
// only the triangulation's last change.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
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

// Every slot: its live tetrahedron's vertices in stored order, or all kNoVertex.
std::vector<Quad> snapshot(const Triangulation& t) {
  std::vector<Quad> s(t.tet_capacity(), Quad{kNoVertex, kNoVertex, kNoVertex, kNoVertex});
  t.for_each_tet([&](TetId c) { s[c] = vertices_of(t, c); });
  return s;
}

// Every live tetrahedron as a sorted quadruple (ghost included), sorted.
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

std::set<TetId> as_set(std::span<const TetId> s) {
  return {s.begin(), s.end()};
}

// Every tetrahedron (finite or infinite) incident to v, by brute force.
std::set<TetId> star_of(const Triangulation& t, VertexId v) {
  std::set<TetId> s;
  t.for_each_tet([&](TetId c) {
    if (t.index_of(c, v) >= 0) s.insert(c);
  });
  return s;
}

// The lists of an operation against the slots before it: what is listed as
// removed existed before; what is alive and not listed as created existed
// before, unchanged; what existed and is not listed as removed is unchanged.
void expect_lists_describe_the_change(const Triangulation& t, const std::vector<Quad>& before,
                                      std::span<const TetId> removed_list,
                                      std::span<const TetId> created_list) {
  const std::set<TetId> removed = as_set(removed_list), created = as_set(created_list);
  const Quad dead{kNoVertex, kNoVertex, kNoVertex, kNoVertex};
  for (TetId c : removed) ASSERT_TRUE(c < before.size() && before[c] != dead) << c;
  for (TetId c : created) ASSERT_TRUE(t.is_tet(c)) << c;
  t.for_each_tet([&](TetId c) {
    if (created.count(c)) return;
    ASSERT_TRUE(c < before.size() && before[c] == vertices_of(t, c)) << c;
  });
  for (TetId c = 0; c < before.size(); ++c)
    if (before[c] != dead && !removed.count(c)) {
      ASSERT_EQ(vertices_of(t, c), before[c]) << c;
    }
}

TEST(Context, TwoContextsInTurnGiveTheTriangulationOfOne) {
  const auto pts = random_cube(2000, 3);
  const std::vector<Vec3> first(pts.begin(), pts.begin() + 1000);
  Triangulation one, two;
  Context solo, a, b;  // solo for one, a and b in turn for two
  one.insert_bulk(solo, first);
  two.insert_bulk(a, first);
  ASSERT_EQ(quad_set(one), quad_set(two));
  for (size_t i = 1000; i < pts.size(); ++i) {
    Context& ctx = i % 2 ? a : b;
    Context& other = i % 2 ? b : a;
    const std::vector<TetId> other_removed(other.removed().begin(), other.removed().end());
    const std::vector<TetId> other_created(other.created().begin(), other.created().end());
    // The tetrahedra the point is in conflict with, and the slots before.
    std::set<TetId> conflict;
    two.for_each_tet([&](TetId c) {
      if (two.in_conflict(c, pts[i], 0.0, VertexId(two.vertex_capacity()))) conflict.insert(c);
    });
    const auto before = snapshot(two);
    const InsertResult r = two.insert(ctx, pts[i]);
    ASSERT_EQ(r.status, InsertStatus::inserted);
    ASSERT_EQ(one.insert(solo, pts[i]).vertex, r.vertex);
    // This context's lists: the cavity, and the new vertex's star.
    ASSERT_EQ(as_set(ctx.removed()), conflict) << "point " << i;
    ASSERT_EQ(as_set(ctx.created()), star_of(two, r.vertex)) << "point " << i;
    expect_lists_describe_the_change(two, before, ctx.removed(), ctx.created());
    if (HasFatalFailure()) return;
    // The other context's lists still describe its own last insertion.
    ASSERT_TRUE(std::equal(other.removed().begin(), other.removed().end(), other_removed.begin(),
                           other_removed.end()));
    ASSERT_TRUE(std::equal(other.created().begin(), other.created().end(), other_created.begin(),
                           other_created.end()));
  }
  EXPECT_EQ(quad_set(one), quad_set(two));
  const auto r = two.validate();
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(a.locate_fallbacks() + b.locate_fallbacks(), 0u);
}

TEST(Context, FreshContextsWalkAlike) {
  // Same calls on two new triangulations, each through a new context of its
  // own: the same arrays, slot for slot.
  const auto pts = random_cube(3000, 4);
  Triangulation a, b;
  Context ca, cb;
  a.insert_bulk(ca, std::span<const Vec3>(pts).first(2000));
  b.insert_bulk(cb, std::span<const Vec3>(pts).first(2000));
  for (size_t i = 2000; i < pts.size(); ++i) {
    a.insert(ca, pts[i]);
    b.insert(cb, pts[i]);
  }
  for (VertexId v = 10; v < 200; v += 7) {
    a.remove(ca, v);
    b.remove(cb, v);
  }
  ASSERT_EQ(a.tet_capacity(), b.tet_capacity());
  for (TetId c = 0; c < a.tet_capacity(); ++c)
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(a.vertex(c, i), b.vertex(c, i));
      ASSERT_EQ(a.neighbor_slot(c, i), b.neighbor_slot(c, i));
    }
  EXPECT_EQ(a.locate(ca, {0.5, 0.5, 0.5}), b.locate(cb, {0.5, 0.5, 0.5}));
  // reset() makes a used context walk as a new one again: after clear() the
  // same calls through ca, reset, and through a new context give the same
  // arrays, and those of a new triangulation.
  a.clear();
  b.clear();
  ca.reset();
  Context fresh;
  a.insert_bulk(ca, pts);
  b.insert_bulk(fresh, pts);
  ASSERT_EQ(snapshot(a), snapshot(b));
  Triangulation c;
  Context cc;
  c.insert_bulk(cc, pts);
  ASSERT_EQ(snapshot(a), snapshot(c));
}

TEST(Context, RemoveListsTheStarAndWhatFillsTheHole) {
  const auto pts = random_cube(500, 5);
  Triangulation t;
  Context ctx, other;
  t.insert_bulk(ctx, std::span<const Vec3>(pts).first(499));
  ASSERT_EQ(t.insert(other, pts[499]).status, InsertStatus::inserted);
  const auto other_removed = as_set(other.removed()), other_created = as_set(other.created());
  ASSERT_FALSE(other_removed.empty());
  for (VertexId v = 3; v < 500; v += 41) {
    const auto star = star_of(t, v);
    const auto before = snapshot(t);
    t.remove(ctx, v);
    ASSERT_EQ(as_set(ctx.removed()), star);
    expect_lists_describe_the_change(t, before, ctx.removed(), ctx.created());
    if (HasFatalFailure()) return;
    ASSERT_TRUE(t.validate().ok);
  }
  // The other context's lists are still those of its insertion.
  EXPECT_EQ(as_set(other.removed()), other_removed);
  EXPECT_EQ(as_set(other.created()), other_created);
}

TEST(Context, MoveAndUndoListsAndJournalBelongToTheContext) {
  const auto pts = random_cube(300, 6);
  Triangulation t;
  Context builder, a, b;
  t.insert_bulk(builder, pts, {}, 1, Triangulation::BulkIds::input);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int k = 0; k < 120; ++k) {
    Context& ctx = k % 2 ? a : b;
    const VertexId v = VertexId(rng() % pts.size());
    const Vec3 home = t.point(v);
    const Vec3 p = home + Vec3{u(rng), u(rng), u(rng)};
    const auto before = snapshot(t);
    const auto quads = quad_set(t);
    ASSERT_EQ(t.move(ctx, v, p), InsertStatus::inserted);
    expect_lists_describe_the_change(t, before, ctx.removed(), ctx.created());
    if (HasFatalFailure()) return;
    ASSERT_TRUE(t.validate().ok);
    EXPECT_EQ(t.point_before_move(ctx), home);
    std::vector<TetId> slots;
    std::vector<VertexId> vertices;
    t.tets_before_move(ctx, slots, vertices);
    ASSERT_EQ(vertices.size(), 4 * slots.size());
    for (size_t i = 0; i < slots.size(); ++i) {
      const Quad q{vertices[4 * i], vertices[4 * i + 1], vertices[4 * i + 2], vertices[4 * i + 3]};
      ASSERT_EQ(before[slots[i]], q);
    }
    // The other context has no move to undo here.
    Context& other = k % 2 ? b : a;
    EXPECT_THROW(t.undo_move(other), InternalError);
    EXPECT_THROW(t.point_before_move(other), InternalError);
    if (k % 3 == 0) continue;
    const auto after = snapshot(t);
    t.undo_move(ctx);
    ASSERT_TRUE(t.validate().ok);
    ASSERT_EQ(quad_set(t), quads) << "undo of move " << k;
    EXPECT_EQ(t.point(v), home);
    // The undo's lists, and where each created tetrahedron was before the move.
    expect_lists_describe_the_change(t, after, ctx.removed(), ctx.created());
    if (HasFatalFailure()) return;
    ASSERT_EQ(ctx.undo_origins().size(), ctx.created().size());
    for (size_t i = 0; i < ctx.created().size(); ++i)
      ASSERT_EQ(vertices_of(t, ctx.created()[i]), before[ctx.undo_origins()[i]]);
    EXPECT_THROW(t.undo_move(ctx), InternalError);  // once only
  }
  EXPECT_GT(a.move_stats().in_place + a.move_stats().recone + a.move_stats().general, 0u);
  EXPECT_EQ(a.move_stats().in_place + a.move_stats().recone + a.move_stats().general +
                b.move_stats().in_place + b.move_stats().recone + b.move_stats().general,
            120u);
  EXPECT_EQ(
      builder.move_stats().in_place + builder.move_stats().recone + builder.move_stats().general,
      0u);
}

TEST(Context, AJournalUndoesOnlyTheLastChangeOfItsTriangulation) {
  const auto pts = random_cube(200, 8);
  Triangulation t;
  Context ctx, other;
  t.insert_bulk(other, pts);
  const VertexId v = 17;
  const Vec3 p = t.point(v) + Vec3{0.01, 0, 0};
  {
    Triangulation copy = t;  // another triangulation with the same tetrahedra
    ASSERT_EQ(t.move(ctx, v, p), InsertStatus::inserted);
    EXPECT_THROW(copy.undo_move(ctx), InternalError);
    EXPECT_THROW(copy.point_before_move(ctx), InternalError);
    t.undo_move(ctx);
  }
  {
    ASSERT_EQ(t.move(ctx, v, p), InsertStatus::inserted);
    Triangulation moved = std::move(t);  // the journal follows the contents
    moved.undo_move(ctx);
    EXPECT_TRUE(moved.validate().ok);
    t = std::move(moved);
  }
  {
    ASSERT_EQ(t.move(ctx, v, p), InsertStatus::inserted);
    Triangulation other = t;
    t = other;  // replaced contents (the same tetrahedra): no undo any more
    EXPECT_THROW(t.undo_move(ctx), InternalError);
  }
  {
    ASSERT_EQ(t.move(ctx, v, t.point(v) - Vec3{0.01, 0, 0}), InsertStatus::inserted);
    t.clear();
    EXPECT_THROW(t.undo_move(ctx), InternalError);
  }
  // One context's move, then any change through another context: the move
  // is no longer the last change, and cannot be undone.
  t.insert_bulk(other, pts);
  ASSERT_EQ(t.move(other, v, t.point(v) + Vec3{0.01, 0, 0}), InsertStatus::inserted);
  ASSERT_EQ(t.insert(ctx, {0.5, 0.5, 2.0}).status, InsertStatus::inserted);
  EXPECT_THROW(t.undo_move(other), InternalError);
  EXPECT_THROW(t.point_before_move(other), InternalError);
  // Queries change nothing.
  ASSERT_EQ(t.move(other, v, t.point(v) - Vec3{0.01, 0, 0}), InsertStatus::inserted);
  std::vector<TetId> star;
  t.incident_tets(ctx, v, star);
  t.locate(ctx, {0.5, 0.5, 0.5});
  EXPECT_NO_THROW(t.undo_move(other));
  EXPECT_TRUE(t.validate().ok);
}

TEST(Context, QueriesThroughAContext) {
  const auto pts = random_cube(600, 9);
  Triangulation t;
  Context builder;  // the context that built t
  t.insert_bulk(builder, pts);
  Context ctx;  // its marks are grown on first use
  for (VertexId v = 0; v < 600; v += 53) {
    std::vector<TetId> mine, theirs;
    t.incident_tets(ctx, v, mine);
    t.incident_tets(builder, v, theirs);
    EXPECT_EQ(as_set(mine), star_of(t, v));
    EXPECT_EQ(as_set(mine), as_set(theirs));
    std::vector<VertexId> adj_mine, adj_theirs;
    t.adjacent_vertices(ctx, v, adj_mine);
    t.adjacent_vertices(builder, v, adj_theirs);
    EXPECT_EQ(adj_mine, adj_theirs);
    for (VertexId u : adj_mine) {
      if (u == kGhost) continue;
      TetId c;
      int i, j;
      ASSERT_TRUE(t.find_edge(ctx, v, u, c, i, j));
      EXPECT_EQ(t.vertex(c, i), v);
      EXPECT_EQ(t.vertex(c, j), u);
    }
    const TetId c = t.incident_tet(v);
    const int f = (t.index_of(c, v) + 1) % 4;
    const VertexId x = t.vertex(c, kFacet[f][0]), y = t.vertex(c, kFacet[f][1]),
                   z = t.vertex(c, kFacet[f][2]);
    if (x == kGhost || y == kGhost || z == kGhost) continue;
    TetId g;
    int h;
    ASSERT_TRUE(t.find_facet(ctx, x, y, z, g, h));
    std::array<VertexId, 3> k1 = {x, y, z},
                            k2 = {t.vertex(g, kFacet[h][0]), t.vertex(g, kFacet[h][1]),
                                  t.vertex(g, kFacet[h][2])};
    std::sort(k1.begin(), k1.end());
    std::sort(k2.begin(), k2.end());
    EXPECT_EQ(k1, k2);
  }
  // locate: a tetrahedron whose closure holds the point.
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> u(0.1, 0.9);
  for (int k = 0; k < 100; ++k) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    const TetId c = t.locate(ctx, p);
    ASSERT_FALSE(t.is_infinite(c));
    for (int f = 0; f < 4; ++f)
      EXPECT_GE(
          geometry::orient3d(t.point(t.vertex(c, kFacet[f][0])), t.point(t.vertex(c, kFacet[f][1])),
                             t.point(t.vertex(c, kFacet[f][2])), p),
          0);
  }
  EXPECT_EQ(ctx.locate_fallbacks(), 0u);
}

TEST(Context, AContextServesAGrowingTriangulationAndSurvivesAMove) {
  // A context made when the triangulation was small: the triangulation grows
  // through another context, and this one's marks follow on use.
  const auto pts = random_cube(4000, 11);
  Triangulation t;
  Context early, other;
  t.insert_bulk(early, std::span<const Vec3>(pts).first(10));
  t.insert_bulk(other, std::span<const Vec3>(pts).subspan(10, 3000));
  for (size_t i = 3010; i < 3500; ++i)
    ASSERT_EQ(t.insert(early, pts[i]).status, InsertStatus::inserted);
  Context moved_to = std::move(early);
  for (size_t i = 3500; i < 3700; ++i) t.insert(moved_to, pts[i]);
  for (size_t i = 3700; i < 4000; ++i) t.insert(early, pts[i]);  // moved from: like new
  EXPECT_EQ(t.number_of_vertices(), pts.size());
  const auto r = t.validate();
  EXPECT_TRUE(r.ok) << r.message;
}

}  // namespace
}  // namespace tessa::triangulation
