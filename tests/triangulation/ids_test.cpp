// Tests of the triangulation's 32-bit ids: FacetSlot packing and unpacking up
// to the largest tetrahedron ids, and the limits that keep ids from wrapping,
// checked at ids around 2^29 and 2^30 without building a big mesh.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "tessa/error.hpp"
#include "triangulation/random_points.hpp"
#include "triangulation/triangulation.hpp"

namespace tessa::triangulation {
namespace {

constexpr TetId k2p29 = TetId(1) << 29, k2p30 = TetId(1) << 30;

// The packing is constexpr: these hold at compile time.
static_assert(FacetSlot().is_none());
static_assert(FacetSlot(0, 0).packed == 0 && !FacetSlot(0, 0).is_none());
static_assert(FacetSlot(k2p29, 3).tet() == k2p29 && FacetSlot(k2p29, 3).facet() == 3);
static_assert(FacetSlot(k2p30 - 2, 3).packed == 0xFFFFFFFBu);

TEST(FacetSlot, RoundTripsNearTheLargestIds) {
  const TetId ids[] = {0, 1, 12345, k2p29 - 1, k2p29, k2p29 + 1, k2p30 - 3, k2p30 - 2};
  for (TetId t : ids)
    for (int f = 0; f < 4; ++f) {
      const FacetSlot s(t, f);
      EXPECT_EQ(s.tet(), t);
      EXPECT_EQ(s.facet(), f);
      EXPECT_FALSE(s.is_none());
      EXPECT_EQ(s.index(), 4 * size_t(t) + size_t(f));
      EXPECT_EQ(FacetSlot::from_packed(s.packed), s);
    }
  EXPECT_NE(FacetSlot(k2p29, 1), FacetSlot(k2p29, 2));
  EXPECT_NE(FacetSlot(k2p29, 1), FacetSlot(k2p29 + 1, 1));
  EXPECT_EQ(FacetSlot(), FacetSlot::from_packed(FacetSlot::kNone));
}

TEST(FacetSlot, NamesTheNeighbourAndTheSharedFacet) {
  const auto pts = test::random_cube(300, 5);
  Triangulation t;
  Context ctx;
  t.insert_bulk(ctx, pts);
  t.for_each_tet([&](TetId c) {
    for (int f = 0; f < 4; ++f) {
      const FacetSlot s = t.neighbor_slot(c, f);
      ASSERT_EQ(s.tet(), t.neighbor(c, f));
      ASSERT_EQ(s.facet(), t.mirror_index(c, f));
      // Across and back.
      ASSERT_EQ(t.neighbor_slot(s.tet(), s.facet()), FacetSlot(c, f));
    }
  });
}

TEST(IdLimits, TetCapacityGrowsByChunksUpToTheLimit) {
  EXPECT_EQ(grown_tet_capacity(0), 1024u);
  EXPECT_EQ(grown_tet_capacity(1024), 2048u);
  EXPECT_EQ(grown_tet_capacity(k2p29), size_t(k2p29) + (k2p29 >> 5));
  EXPECT_EQ(grown_tet_capacity(kMaxTets - 5000), kMaxTets);  // clamped
  EXPECT_EQ(grown_tet_capacity(kMaxTets - 1), kMaxTets);
  EXPECT_THROW(grown_tet_capacity(kMaxTets), LimitError);
  EXPECT_THROW(grown_tet_capacity(k2p30), LimitError);
  // From empty to full: every capacity stays at or below kMaxTets, so every
  // tetrahedron id (below the capacity) packs into a FacetSlot.
  size_t cap = 0, steps = 0;
  while (cap < kMaxTets) {
    const size_t next = grown_tet_capacity(cap);
    ASSERT_GT(next, cap);
    ASSERT_LE(next, kMaxTets);
    cap = next;
    ++steps;
  }
  EXPECT_EQ(cap, kMaxTets);
  EXPECT_LT(steps, 1000u);
  const FacetSlot last(TetId(cap - 1), 3);
  EXPECT_EQ(last.tet(), cap - 1);
  EXPECT_FALSE(last.is_none());
}

TEST(IdLimits, VertexIdsStopBeforeTheReservedValues) {
  EXPECT_NO_THROW(check_vertex_count(0));
  EXPECT_NO_THROW(check_vertex_count(kMaxVertices));
  EXPECT_THROW(check_vertex_count(kMaxVertices + 1), LimitError);
  EXPECT_THROW(check_vertex_count(size_t(1) << 32), LimitError);
  // The largest id is below every reserved value.
  const VertexId largest = VertexId(kMaxVertices - 1);
  EXPECT_LT(largest, kNoVertex);
  EXPECT_LT(largest, kGhost);
  EXPECT_LT(largest, kNoVertex - 1);  // a free slot's mark
}

}  // namespace
}  // namespace tessa::triangulation
