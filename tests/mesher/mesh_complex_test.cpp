// The mesh complex on its own: it is a function of the triangulation (an
// incrementally refined complex equals one rebuilt from its vertices),
// validate() sees a complex that no longer matches its domain, a domain whose
// crossings do not follow labels gets the same mesh, and the counts of what
// refinement did add up.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <set>
#include <vector>

#include "common/criteria.hpp"
#include "mesher/initialize.hpp"
#include "mesher/mesh_complex.hpp"
#include "mesher/refiner.hpp"
#include "tessa/tessa.hpp"

namespace tessa::mesher {
namespace {

// A complex refined without optimization.
std::unique_ptr<MeshComplex> refined(const Domain& domain, double s, RefinementStats& stats,
                                     const MeshOptions& options = {}) {
  auto c = std::make_unique<MeshComplex>(domain);
  initialize_from_domain(*c, options.seed, stats);
  const MeshCriteria k = test::sphere_criteria(s);
  Refiner(*c, k, options).refine(stats);
  return c;
}

// Cells and facets by their corners' coordinates, whatever the numbering.
using Key = std::vector<std::array<double, 3>>;
std::set<std::pair<Key, int>> content(const Mesh& m) {
  std::set<std::pair<Key, int>> s;
  auto key = [&](const uint32_t* v, int n) {
    Key k;
    for (int i = 0; i < n; ++i)
      k.push_back({m.vertices[v[i]].x, m.vertices[v[i]].y, m.vertices[v[i]].z});
    std::sort(k.begin(), k.end());
    return k;
  };
  for (size_t i = 0; i < m.tetrahedra.size(); ++i)
    s.insert({key(m.tetrahedra[i].data(), 4), m.tetrahedron_subdomain[i]});
  for (size_t i = 0; i < m.triangles.size(); ++i)
    s.insert({key(m.triangles[i].data(), 3), -m.triangle_patch[i]});
  return s;
}

TEST(MeshComplex, IsAFunctionOfTheTriangulation) {
  const auto dom = make_shape_domain(*find_shape("torus_sphere"));
  RefinementStats stats;
  const auto c = refined(*dom, 0.25, stats);
  const auto report = c->validate();
  ASSERT_TRUE(report.ok) << report.message;
  const Mesh incremental = c->extract();
  // The same vertices inserted at once, in another order (another seed):
  // the same cells, labels, facets and patches.
  MeshComplex again(*dom);
  RefinementStats unused;
  Mesh points = incremental;
  initialize_from_mesh(again, points, 7, InputWeights::keep, "test", unused);
  ASSERT_TRUE(again.validate().ok);
  EXPECT_EQ(content(again.extract()), content(incremental));
}

// The unit ball, whose radius the test can change under the complex.
class MovableBall final : public Domain {
 public:
  explicit MovableBall(bool follow) : follow_(follow) {
    inner_ = make_implicit_domain([this](const Vec3& p) { return dot(p, p) - r2_.load(); },
                                  {{0, 0, 0}, 2.0});
  }
  void set_radius(double r) { r2_ = r * r; }
  Bbox bbox() const override { return inner_->bbox(); }
  int subdomain(const Vec3& p) const override { return inner_->subdomain(p); }
  std::optional<SurfacePoint> intersect(const Vec3& a, const Vec3& b) const override {
    ++intersects_;
    return inner_->intersect(a, b);
  }
  bool crossings_follow_labels() const override { return follow_; }
  std::vector<SurfacePoint> initial_points(int n, uint64_t seed) const override {
    return inner_->initial_points(n, seed);
  }
  std::pair<int, int> patch_sides(int patch) const override { return inner_->patch_sides(patch); }
  double error_bound() const override { return inner_->error_bound(); }
  size_t intersects() const { return intersects_; }

 private:
  bool follow_;
  std::atomic<double> r2_{1.0};
  std::unique_ptr<Domain> inner_;
  mutable std::atomic<size_t> intersects_{0};
};

TEST(MeshComplex, ValidateSeesADomainThatChanged) {
  MovableBall ball(true);
  RefinementStats stats;
  const auto c = refined(ball, 0.3, stats);
  ASSERT_TRUE(c->validate().ok);
  ball.set_radius(1.05);
  const auto report = c->validate();
  EXPECT_FALSE(report.ok);
  EXPECT_NE(report.message.find("complex: "), std::string::npos) << report.message;
}

// Whether the complex skips equal labels or asks the domain about every
// facet, a domain whose crossings do follow labels gets the same mesh; the
// skip saves most of the queries.
TEST(MeshComplex, AskingEveryFacetGivesTheSameMesh) {
  MovableBall follow(true), ask(false);
  RefinementStats s1, s2;
  const auto a = refined(follow, 0.3, s1);
  const auto b = refined(ask, 0.3, s2);
  EXPECT_EQ(content(a->extract()), content(b->extract()));
  EXPECT_GT(ask.intersects(), 3 * follow.intersects());
  ASSERT_TRUE(b->validate().ok);
}

TEST(MeshComplex, RefinementCountsAddUp) {
  const auto dom = make_shape_domain(*find_shape("sphere"));
  RefinementStats stats;
  const auto c = refined(*dom, 0.1, stats);
  EXPECT_GT(stats.initial_points, 20u);
  EXPECT_GT(stats.facet_centres, 100u);
  EXPECT_GT(stats.cell_centres, 100u);
  EXPECT_GT(stats.encroachment_refusals, 0u);
  EXPECT_EQ(stats.hidden_points, 0u);  // no weights
  EXPECT_EQ(stats.hidden_vertices, 0u);
  EXPECT_EQ(c->triangulation().number_of_vertices(), stats.initial_points -
                                                         stats.initial_points_merged +
                                                         stats.facet_centres + stats.cell_centres);
  EXPECT_GT(c->oracle_counts().subdomain, 0u);
  EXPECT_GT(c->oracle_counts().intersect, 0u);
  // Nothing is left to refine, but for what could not be inserted.
  const BadElements bad = count_bad_elements(*c, test::sphere_criteria(0.1));
  EXPECT_LE(bad.facets, stats.duplicate_facet_centres);
  EXPECT_LE(bad.cells, stats.duplicate_cell_centres);
}

TEST(MeshComplex, ExtractIsDeterministic) {
  const auto dom = make_shape_domain(*find_shape("torus_sphere"));
  RefinementStats s1, s2;
  const Mesh a = refined(*dom, 0.3, s1)->extract();
  const Mesh b = refined(*dom, 0.3, s2)->extract();
  EXPECT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) ASSERT_EQ(a.vertices[i], b.vertices[i]);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_sides, b.triangle_sides);
  EXPECT_TRUE(a.edges.empty());
}

}  // namespace
}  // namespace tessa::mesher
