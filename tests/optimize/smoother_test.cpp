// End-to-end tests of the smoothers, ODT and Lloyd, through their standalone
// functions: a few iterations each, whole runs that hold the junctions and the
// volumes, and ODT's time limit (the checks: optimize_fixtures.hpp).
#include <gtest/gtest.h>

#include <array>
#include <set>
#include <vector>

#include "optimize/optimize_fixtures.hpp"

namespace tessa::optimize_test {
namespace {

TEST(StandaloneOptimizers, SmoothersOnTheirOwn) {
  const Case& c = get_case(Shape::torus_sphere);
  const Mesh& none = before(Shape::torus_sphere);
  SmootherOptions o;
  o.max_iteration_number = kSmootherIterations;
  Mesh m = none;
  const OptimizerReport odt = odt_optimize_mesh(m, *c.domain, o);
  EXPECT_EQ(odt.name, "odt");
  EXPECT_LE(odt.iterations, size_t(kSmootherIterations));
  expect_sane_report(odt);
  expect_valid(c, none, m);
  const Mesh smoothed = m;
  const OptimizerReport lloyd = lloyd_optimize_mesh(m, *c.domain, o);
  EXPECT_EQ(lloyd.name, "lloyd");
  expect_sane_report(lloyd);
  ASSERT_EQ(m.optimization.size(), 2u);
  EXPECT_EQ(m.optimization[1].name, "lloyd");
  expect_valid(c, smoothed, m);
}

// Run to convergence the smoothers keep every subdomain's volume within 1%
// too, because the surface vertices next to a junction vertex (one whose
// triangles lie on several patches) stay where they are. With them free, a
// whole Lloyd run took 1.53% of the smallest subdomain's volume here.
TEST(StandaloneOptimizers, WholeSmootherRunsHoldTheJunctionsAndTheVolumes) {
  const Case& c = get_case(Shape::torus_sphere);
  const Mesh& none = before(Shape::torus_sphere);
  std::vector<std::set<int>> patches(none.vertices.size());
  for (size_t i = 0; i < none.triangles.size(); ++i)
    for (auto v : none.triangles[i]) patches[v].insert(none.triangle_patch[i]);
  using Point = std::array<double, 3>;
  std::set<Point> held;  // one-patch surface vertices on a mesh edge with a junction vertex
  for (const auto& t : none.tetrahedra)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        if (patches[t[i]].size() > 1 && patches[t[j]].size() == 1) {
          const Vec3& p = none.vertices[t[j]];
          held.insert({p.x, p.y, p.z});
        }
  ASSERT_GT(held.size(), 20u);
  for (auto run : {odt_optimize_mesh, lloyd_optimize_mesh}) {
    Mesh m = none;
    const OptimizerReport r = run(m, *c.domain, SmootherOptions{}, 1);
    SCOPED_TRACE(r.name);
    EXPECT_EQ(r.stop, OptimizeStop::converged);
    EXPECT_GT(r.moves, 0u);
    expect_valid(c, none, m);
    std::set<Point> after;
    for (const Vec3& p : m.vertices) after.insert({p.x, p.y, p.z});
    size_t stayed = 0;
    for (const Point& p : held) stayed += after.count(p);
    EXPECT_EQ(stayed, held.size());
  }
}

TEST(OptimizerTimeLimit, OdtStopsAtItsTimeLimit) {
  expect_time_limit_stops(SmootherOptions{},
                          [](Mesh& m, const Domain& d, const SmootherOptions& s) {
                            return odt_optimize_mesh(m, d, s);
                          });
}

}  // namespace
}  // namespace tessa::optimize_test
