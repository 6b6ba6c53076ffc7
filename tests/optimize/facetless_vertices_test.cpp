// The optimizers next to surface vertices that refinement left without a
// facet (optimize layer, through make_mesh): on many small components the
// boundary sample puts one or two points on some of them and no facet comes
// of it. Such a vertex must not block the moves around it (mover.hpp).
#include <gtest/gtest.h>

#include <string>

#include "optimize/optimize_fixtures.hpp"
#include "tessa/shapes.hpp"

namespace tessa::optimize_test {
namespace {

// Seven disjoint balls of radius 0.12 from the 300 (the smallest
// subset found that still failed), at the CLI's default sizes for a
// bounding radius of 2: two of them get boundary points but no facet. The
// default optimization stopped at 1.01 degrees: every move that removed the
// one sliver left (four surface vertices of another ball) was refused
// because a facetless vertex in its region "lost" its facets.
const char* const kSevenBalls =
    "min(min((x-(-1.4566))^2+(y-(-0.2554))^2+(z-(-0.2521))^2,min((x-(-1.6214))^2+(y-(-0.0697))^2+"
    "(z-(-0.3986))^2,(x-(-1.4964))^2+(y-(-0.2284))^2+(z-(-0.6389))^2)),min(min((x-(-1.1381))^2+(y-"
    "(0.5684))^2+(z-(-0.7839))^2,(x-(-1.0926))^2+(y-(0.0048))^2+(z-(-0.8324))^2),min((x-(-1.1031))^"
    "2+(y-(-0.2070))^2+(z-(-0.4337))^2,(x-(-1.4455))^2+(y-(0.3332))^2+(z-(-0.1734))^2)))-0.0144";

TEST(FacetlessVertices, DoNotBlockTheDefaultOptimization) {
  const auto domain = make_implicit_domain(parse_expression(kSevenBalls), {{0, 0, 0}, 2.0});
  const MeshCriteria c = default_criteria(*domain);
  const Mesh m = make_mesh(*domain, c, MeshOptions{});
  ASSERT_EQ(m.optimization.size(), 3u);
  EXPECT_EQ(m.optimization[1].stop, OptimizeStop::bound_reached)
      << to_string(m.optimization[1].stop);
  EXPECT_GE(quality(m).dihedral_min, PerturberOptions{}.sliver_bound);
  expect_no_inverted_or_flat(m);
  expect_boundary_closed(m);
  expect_regular(m);
}

}  // namespace
}  // namespace tessa::optimize_test
