// End-to-end tests of the sliver exuder on its own: it gives vertices weights
// and keeps the triangulation regular, and it stops at its time limit (the
// checks: optimize_fixtures.hpp).
#include <gtest/gtest.h>

#include "optimize/optimize_fixtures.hpp"

namespace tessa::optimize_test {
namespace {

TEST(StandaloneOptimizers, ExuderGivesWeightsAndKeepsTheTriangulationRegular) {
  const Case& c = get_case(Shape::sphere);
  Mesh m = before(Shape::sphere);
  const OptimizerReport e = exude_mesh(m, *c.domain);
  EXPECT_GT(e.moves, 0u);
  size_t nonzero = 0;
  for (double w : m.vertex_weight) nonzero += w != 0;
  EXPECT_GT(nonzero, 0u);
  expect_valid(c, before(Shape::sphere), m);
}

TEST(OptimizerTimeLimit, ExuderStopsAtItsTimeLimit) {
  ExuderOptions o;
  o.sliver_bound = 0;  // every tetrahedron it can improve
  expect_time_limit_stops(
      o, [](Mesh& m, const Domain& d, const ExuderOptions& e) { return exude_mesh(m, d, e); });
}

}  // namespace
}  // namespace tessa::optimize_test
