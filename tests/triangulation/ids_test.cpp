// Tests of the triangulation's 32-bit ids: FacetSlot packing and unpacking,
// up to the largest tetrahedron ids, checked without building a big mesh.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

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
  t.insert_bulk(pts);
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

}  // namespace
}  // namespace tessa::triangulation
