// Implicit domains whose parts the first sample hardly sees (issue 13): a
// shell thinner than the sampling grid, small balls sharing grid cells, a
// domain far smaller than its bounding sphere, and the seed moving the
// sample. Each test runs the whole pipeline on the smallest input that
// showed the fault.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "tessa/shapes.hpp"
#include "tessa/tessa.hpp"

namespace tessa {
namespace {

// Face-connected components of the tetrahedra (two tetrahedra of one
// subdomain sharing a triangle are connected).
int components(const Mesh& mesh) {
  std::vector<int> parent(mesh.tetrahedra.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  std::map<std::array<uint32_t, 4>, int> seen;  // sorted facet + subdomain
  for (int t = 0; t < int(mesh.tetrahedra.size()); ++t) {
    for (int f = 0; f < 4; ++f) {
      std::array<uint32_t, 4> key{};
      for (int i = 0, k = 0; i < 4; ++i)
        if (i != f) key[k++] = mesh.tetrahedra[t][i];
      std::sort(key.begin(), key.begin() + 3);
      key[3] = static_cast<uint32_t>(mesh.tetrahedron_subdomain[t]);
      const auto [it, fresh] = seen.emplace(key, t);
      if (!fresh) parent[root(t)] = root(it->second);
    }
  }
  int count = 0;
  for (int t = 0; t < int(parent.size()); ++t) count += root(t) == t;
  return count;
}

double volume(const Mesh& mesh) {
  double v = 0;
  for (const auto& t : mesh.tetrahedra) {
    const Vec3 a = mesh.vertices[t[0]];
    v += dot(cross(mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a), mesh.vertices[t[3]] - a) / 6;
  }
  return v;
}

MeshOptions no_optimization(uint64_t seed = 1) {
  MeshOptions o;
  o.optimize = OptimizeOptions::none();
  o.seed = seed;
  return o;
}

// The shell 0.95 < |p| < 1 is 0.05 thick, less than a cell of the first
// sampling grid (4 / 64): it gave an empty mesh, reported as done.
TEST(ImplicitInit, ThinShellIsMeshed) {
  const auto shell = make_multi_domain({[](const Vec3& p) { return dot(p, p) - 1; },
                                        [](const Vec3& p) { return dot(p, p) - 0.9025; }},
                                       {{0, 0, 0}, 2.0}, {"-+"});
  const double exact = 4.0 / 3.0 * std::numbers::pi * (1 - std::pow(0.95, 3));
  MeshCriteria fine = default_criteria(*shell);
  fine.facet.size = 0.05;
  fine.cell.size = 0.05;
  for (const MeshCriteria& c : {default_criteria(*shell), fine}) {
    for (const uint64_t seed : {1, 2}) {
      const Mesh m = make_mesh(*shell, c, no_optimization(seed));
      EXPECT_EQ(m.stop_reason, StopReason::done);
      EXPECT_EQ(components(m), 1) << "seed " << seed;
      EXPECT_NEAR(volume(m), exact, 0.03 * exact) << "seed " << seed;
    }
  }
}

// Balls of radius 0.04 centred on points of the 64 grid along its diagonal
// (0.108 apart): consecutive ones share a grid cell but no grid edge, and
// the sampler used to join them into one cluster, so that the 24 first
// points missed some of them.
TEST(ImplicitInit, EverySmallBallOfAChainIsMeshed) {
  constexpr int kBalls = 9;
  const auto balls = make_implicit_domain(
      [](const Vec3& p) {
        double f = std::numeric_limits<double>::infinity();
        for (int k = -kBalls / 2; k <= kBalls / 2; ++k) {
          const double c = k * 0.0625;
          f = std::min(f, norm(p - Vec3{c, c, c}) - 0.04);
        }
        return f;
      },
      {{0, 0, 0}, 2.0});
  const Mesh m = make_mesh(*balls, default_criteria(*balls), no_optimization());
  EXPECT_EQ(components(m), kBalls);
}

// The Klein bottle's shell at facet and cell size 0.2 (issue 13's case): a
// tenth to a fifth of its vertices are orphans at the first seeding. Volume
// seeds there sat next to the surface, and the facets around them, failing
// the topology criterion, were refined into clusters of tiny all-surface
// tetrahedra: the default optimization ended at 2.52 degrees with seed 2
// (11.38 and 7.91 with seeds 1 and 3). Surface seeds first: 15.
TEST(ImplicitInit, SurfaceSeedsLeaveNoSliverTheOptimizersCannotLift) {
  const auto klein = make_shape_domain(*find_shape("klein"));
  MeshCriteria c;  // as `tessa mesh --shape klein --facet-size 0.2 --cell-size 0.2` makes them
  c.facet.angle = 30;
  c.facet.size = 0.2;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = 0.2;
  MeshOptions o;  // the default optimization
  o.seed = 2;
  const Mesh m = make_mesh(*klein, c, o);
  EXPECT_GE(m.refinement.unseen_part_seeds, 1u);
  ASSERT_FALSE(m.optimization.empty());
  EXPECT_GE(m.optimization.back().min_dihedral_after, 15.0);
}

// The unit sphere in a bounding sphere of radius 1e12: its boundary is seen
// at a single grid point, far below the oracle's accuracy (1e9); the error
// says so and how to resolve it.
TEST(ImplicitInit, DomainBelowTheSamplingSaysWhy) {
  const auto tiny =
      make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 1e12});
  try {
    make_mesh(*tiny, default_criteria(*tiny), no_optimization());
    ADD_FAILURE() << "no error";
  } catch (const DomainError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("sampling grid's cells of 1.5625e+10"), std::string::npos) << what;
    EXPECT_NE(what.find("smaller bounding sphere"), std::string::npos) << what;
  }
}

// A shell 0.005 thick, far below the facet distance asked for: no mesh of
// these criteria resolves it. The run says so (surface vertices on no
// surface triangle) rather than passing its pieces off as a mesh.
TEST(ImplicitInit, PartThinnerThanTheCriteriaIsReported) {
  const auto shell = make_multi_domain(
      {[](const Vec3& p) { return dot(p, p) - 1; }, [](const Vec3& p) { return dot(p, p) - 0.99; }},
      {{0, 0, 0}, 2.0}, {"-+"});
  MeshCriteria c = default_criteria(*shell);
  c.facet.size = c.cell.size = 0.4;
  c.facet.distance = 0.05;
  const Mesh m = make_mesh(*shell, c, no_optimization());
  EXPECT_GT(m.refinement.unseen_vertices, 0u);
  // The default sphere resolves its domain: nothing to report.
  const auto ball =
      make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 2.0});
  EXPECT_EQ(make_mesh(*ball, default_criteria(*ball), no_optimization()).refinement.unseen_vertices,
            0u);
}

// The seed shifts the sampling grid: other seeds give other meshes, the same
// seed the same mesh (ordered arrays, byte for byte).
TEST(ImplicitInit, SeedChangesTheMeshDeterministically) {
  const auto torus = make_implicit_domain(
      [](const Vec3& p) {
        const double q = std::hypot(p.x, p.y) - 1;
        return q * q + p.z * p.z - 0.09;
      },
      {{0, 0, 0}, 2.0});
  MeshCriteria c = default_criteria(*torus);
  c.facet.size = c.cell.size = 0.2;
  const MeshOptions with_optimization;  // the defaults: pre-exude, perturb, exude
  const Mesh a = make_mesh(*torus, c, with_optimization);
  MeshOptions two = with_optimization;
  two.seed = 2;
  const Mesh b = make_mesh(*torus, c, two);
  const Mesh b2 = make_mesh(*torus, c, two);
  EXPECT_EQ(b.vertices, b2.vertices);
  EXPECT_EQ(b.tetrahedra, b2.tetrahedra);
  EXPECT_NE(a.vertices, b.vertices);
}

}  // namespace
}  // namespace tessa
