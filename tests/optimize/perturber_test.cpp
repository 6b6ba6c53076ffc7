// End-to-end tests of the sliver perturber: it moves junction vertices, stops
// at its time limit, and reaches its sliver bound or reports that it cannot
// (the checks: optimize_fixtures.hpp).
#include <gtest/gtest.h>

#include <array>
#include <set>
#include <vector>

#include "optimize/optimize_fixtures.hpp"

namespace tessa::optimize_test {
namespace {

// Surface vertices with triangles on several patches (near the curves where
// the torus and the sphere meet, which are not protected): the perturber
// moves some of them, on their own patch. (The smoothers move only those that
// lose their other patches' facets on the way.)
std::set<std::array<double, 3>> junction_vertices(const Mesh& m) {
  std::vector<std::set<int>> patches(m.vertices.size());
  for (size_t i = 0; i < m.triangles.size(); ++i)
    for (uint32_t v : m.triangles[i]) patches[v].insert(m.triangle_patch[i]);
  std::set<std::array<double, 3>> out;
  for (size_t v = 0; v < m.vertices.size(); ++v)
    if (m.vertex_dimension[v] == 2 && patches[v].size() > 1)
      out.insert({m.vertices[v].x, m.vertices[v].y, m.vertices[v].z});
  return out;
}

std::set<std::array<double, 3>> all_vertices(const Mesh& m) {
  std::set<std::array<double, 3>> out;
  for (const Vec3& p : m.vertices) out.insert({p.x, p.y, p.z});
  return out;
}

size_t moved(const std::set<std::array<double, 3>>& from, const Mesh& to) {
  const auto there = all_vertices(to);
  size_t n = 0;
  for (const auto& p : from) n += !there.count(p);
  return n;
}

TEST(JunctionVertices, ThePerturberMovesThem) {
  const auto junction = junction_vertices(before(Shape::torus_sphere));
  ASSERT_GT(junction.size(), 100u);
  EXPECT_GT(moved(junction, after(Shape::torus_sphere, Config::perturb)), 10u);
}

TEST(OptimizerTimeLimit, PerturberStopsAtItsTimeLimit) {
  PerturberOptions o;
  o.sliver_bound = 0;  // as high as it goes: much work
  expect_time_limit_stops(
      o, [](Mesh& m, const Domain& d, const PerturberOptions& p) { return perturb_mesh(m, d, p); });
}

TEST(OptimizerSliverBound, PerturberReachesOrReportsItCannot) {
  for (Shape s : {Shape::sphere, Shape::torus_sphere}) {
    const Case& c = get_case(s);
    Mesh m = before(s);
    PerturberOptions o;
    o.sliver_bound = 10;
    const OptimizerReport r = perturb_mesh(m, *c.domain, o);
    EXPECT_TRUE(r.stop == OptimizeStop::bound_reached || r.stop == OptimizeStop::cannot_improve)
        << shape_name(s) << ": " << to_string(r.stop);
    if (r.stop == OptimizeStop::bound_reached) {
      EXPECT_GE(quality(m).dihedral_min, 10);
    }
    expect_valid(c, before(s), m);
  }
}

// The slivers the first passes leave on torus + sphere are mostly flat
// tetrahedra with four surface vertices, which a move removes by flipping
// them away: the predictions (the star's combinatorics kept) miss that.
// Without the blind tries of the later passes the perturber stopped at
// 14.75 degrees here.
TEST(OptimizerSliverBound, PerturberReachesItsDefaultBoundOnTorusSphere) {
  const Case& c = get_case(Shape::torus_sphere);
  Mesh m = before(Shape::torus_sphere);
  const OptimizerReport r = perturb_mesh(m, *c.domain, PerturberOptions{});
  EXPECT_EQ(r.stop, OptimizeStop::bound_reached) << to_string(r.stop);
  EXPECT_GE(quality(m).dihedral_min, PerturberOptions{}.sliver_bound);
  expect_valid(c, before(Shape::torus_sphere), m);
}

// After the first exudation only a few slivers are left, and the
// perturber's two cheap passes can fail on all of them: it must go on to the
// passes that try harder instead of stopping (here it stopped at 13.1
// degrees after two passes).
TEST(OptimizerSliverBound, PerturberTriesHarderWhenItsCheapPassesKeepNothing) {
  const auto domain = make_shape_domain(*find_shape("ellipsoid"));
  const Mesh m = make_mesh(*domain, criteria(0.07, 0.007, 0.14), MeshOptions{});
  ASSERT_EQ(m.optimization.size(), 3u);
  const OptimizerReport& p = m.optimization[1];
  ASSERT_EQ(p.name, "perturb");
  EXPECT_EQ(p.stop, OptimizeStop::bound_reached) << to_string(p.stop);
  EXPECT_GE(quality(m).dihedral_min, PerturberOptions{}.sliver_bound);
}

}  // namespace
}  // namespace tessa::optimize_test
