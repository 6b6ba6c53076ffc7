// Seeds for parts of the domain that the complex does not see (unseen.hpp):
// a small ball whose only sample points span no tetrahedron inside it is
// found from those points, which are a vertex of no facet, and meshed.
#include "mesher/unseen.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "common/criteria.hpp"
#include "mesher/mesh_complex.hpp"
#include "mesher/refiner.hpp"
#include "tessa/tessa.hpp"

namespace tessa::mesher {
namespace {

const Vec3 kSmall{1.3, 0.1, -0.2};
constexpr double kSmallRadius = 0.05;

std::unique_ptr<Domain> two_balls() {
  return make_implicit_domain(
      [](const Vec3& p) { return std::min(norm(p) - 0.8, norm(p - kSmall) - kSmallRadius); },
      {{0, 0, 0}, 2.0});
}

// 40 points spread over the big ball and 3 on the small one's far side:
// every tetrahedron with a small-ball corner reaches far beyond the small
// ball, so none has its circumcentre inside it.
std::unique_ptr<MeshComplex> sparse_complex(const Domain& domain) {
  std::vector<Vec3> points;
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (int i = 0; i < 40; ++i) {
    const double z = 1 - (i + 0.5) / 20.0, r = std::sqrt(1 - z * z);
    points.push_back(0.8 * Vec3{r * std::cos(golden * i), r * std::sin(golden * i), z});
  }
  for (const Vec3& d : {Vec3{1, 0.2, 0.1}, Vec3{1, -0.1, 0.25}, Vec3{1, 0.05, -0.2}})
    points.push_back(kSmall + kSmallRadius * (d / norm(d)));
  auto complex = std::make_unique<MeshComplex>(domain);
  Triangulation& tri = complex->mutable_triangulation();
  triangulation::Context ctx;
  const auto ids = tri.insert_bulk(ctx, points, {}, 1);
  for (const VertexId v : ids) complex->set_vertex(v, 2, 1);
  complex->rebuild();
  return complex;
}

bool small_ball_has_a_cell(const MeshComplex& complex) {
  const Triangulation& tri = complex.triangulation();
  for (TetId t = 0; t < tri.tet_capacity(); ++t)
    if (tri.is_tet(t) && complex.in_domain(t) &&
        norm(complex.label_point(t) - kSmall) < kSmallRadius)
      return true;
  return false;
}

TEST(Unseen, OrphanSurfaceVerticesRevealASmallBall) {
  const auto domain = two_balls();
  const auto complex = sparse_complex(*domain);
  // The premise: the small ball is not in the complex, its 3 points are
  // orphans.
  ASSERT_FALSE(small_ball_has_a_cell(*complex));
  const std::vector<VertexId> orphans = orphan_surface_vertices(*complex);
  int on_small = 0;
  for (const VertexId v : orphans)
    on_small += norm(complex->triangulation().point(v) - kSmall) < 1.5 * kSmallRadius;
  EXPECT_EQ(on_small, 3);

  RefinementStats stats;
  const MeshCriteria criteria = test::sphere_criteria(0.1);
  const MeshOptions options;
  Refiner(*complex, criteria, options).refine(stats);
  EXPECT_GE(stats.unseen_part_seeds, 1u);
  EXPECT_TRUE(small_ball_has_a_cell(*complex));
  EXPECT_TRUE(orphan_surface_vertices(*complex).empty());
  const auto report = complex->validate();
  EXPECT_TRUE(report.ok) << report.message;
}

}  // namespace
}  // namespace tessa::mesher
