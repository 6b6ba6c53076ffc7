// The perturber's last resort (optimize layer, through make_mesh): volume
// vertices inserted in slivers that no move of their corners fixes.
#include <gtest/gtest.h>

#include "optimize/optimize_fixtures.hpp"
#include "tessa/shapes.hpp"

namespace tessa::optimize_test {
namespace {

// The coarsest torus of the optimization sweep (bench/run_optimize_sweep.py):
// about 150 vertices, at most a few of them in the volume, the tube too thin
// for more.
// Every corner of the slivers left is a surface vertex held on its surface;
// the default optimization stopped at 14.37 degrees (all three optimizers
// cannot_improve) before a volume vertex split the last sliver.
TEST(SliverSplit, ReachesTheBoundWhereOnlySurfaceVerticesAre) {
  const auto domain = make_shape_domain(*find_shape("torus"));
  MeshCriteria c = default_criteria(*domain);
  c.facet.size = 0.375;
  c.facet.distance = 0.0375;
  c.cell.size = 0.375;
  MeshOptions o;
  o.seed = 2;
  o.validate = true;  // the complex checks itself after the insertions
  const Mesh m = make_mesh(*domain, c, o);
  MeshOptions refine_only = o;
  refine_only.optimize = OptimizeOptions::none();
  size_t refined_volume_vertices = 0;
  for (int d : make_mesh(*domain, c, refine_only).vertex_dimension)
    refined_volume_vertices += d == 3;
  ASSERT_EQ(m.optimization.size(), 3u);
  const OptimizerReport& perturb = m.optimization[1];
  EXPECT_EQ(perturb.stop, OptimizeStop::bound_reached) << to_string(perturb.stop);
  EXPECT_GT(perturb.inserted, 0u);
  EXPECT_GE(quality(m).dihedral_min, PerturberOptions{}.sliver_bound);
  size_t volume_vertices = 0;
  for (int d : m.vertex_dimension) volume_vertices += d == 3;
  EXPECT_EQ(volume_vertices, refined_volume_vertices + perturb.inserted);
  expect_no_inverted_or_flat(m);
  expect_boundary_closed(m);
  expect_regular(m);
}

}  // namespace
}  // namespace tessa::optimize_test
