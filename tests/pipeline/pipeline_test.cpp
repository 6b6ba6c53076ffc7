// The pipeline layer: every stage timed, every check in one place naming its
// field, default criteria, protection refusing features it cannot protect
// yet, and refine_mesh after the default optimization meeting its criteria.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>

#include "common/criteria.hpp"
#include "mesher/initialize.hpp"
#include "mesher/mesh_complex.hpp"
#include "mesher/refiner.hpp"
#include "tessa/tessa.hpp"

namespace tessa {
namespace {

using test::sphere_criteria;

std::unique_ptr<Domain> ball() {
  return make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 2.0});
}

// The field a CriteriaError names, or "" when the call did not throw one.
template <class F>
std::string field_of(F&& call) {
  try {
    call();
  } catch (const CriteriaError& e) {
    EXPECT_EQ(std::string(e.what()), e.field() + " " + e.problem());
    return e.field();
  }
  return "";
}

TEST(Checks, CriteriaErrorsNameTheField) {
  const auto d = ball();
  auto with = [&](auto edit) {
    MeshCriteria c = sphere_criteria(0.3);
    MeshOptions o;
    edit(c, o);
    return field_of([&] { make_mesh(*d, c, o); });
  };
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) { c.facet.size = -1; }), "facet_size");
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) { c.facet.distance = 0.0; }), "facet_distance");
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) { c.cell.size = NAN; }), "cell_size");
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) { c.facet.angle = 61; }), "facet_angle");
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) { c.cell.radius_edge_ratio = -2; }),
            "cell_radius_edge_ratio");
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) { c.cell.min_size = INFINITY; }),
            "cell_min_size");
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) {
              c.cell.size = Sizing::per_index({{1, 0.2}, {2, -0.1}}, 0.3);
            }),
            "cell_size");
  EXPECT_EQ(with([](MeshCriteria&, MeshOptions& o) { o.time_limit = -1; }), "time_limit");
  EXPECT_EQ(with([](MeshCriteria&, MeshOptions& o) {
              o.optimize.odt.enabled = true;
              o.optimize.odt.convergence = 1;
            }),
            "odt.convergence");
  EXPECT_EQ(with([](MeshCriteria&, MeshOptions& o) {
              o.optimize.lloyd.enabled = true;
              o.optimize.lloyd.max_iteration_number = -1;
            }),
            "lloyd.max_iteration_number");
  EXPECT_EQ(with([](MeshCriteria&, MeshOptions& o) { o.optimize.perturb.sliver_bound = 90; }),
            "perturb.sliver_bound");
  EXPECT_EQ(with([](MeshCriteria&, MeshOptions& o) { o.optimize.exude.time_limit = NAN; }),
            "exude.time_limit");
  // A disabled optimizer's parameters are not its concern.
  EXPECT_EQ(with([](MeshCriteria&, MeshOptions& o) {
              o.optimize = OptimizeOptions::none();
              o.optimize.exude.time_limit = -5;
            }),
            "");
  // An edge criterion needs sharp features, which these domains do not have.
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) { c.edge.size = 0.1; }), "edge_size");
  EXPECT_EQ(with([](MeshCriteria& c, MeshOptions&) { c.edge.min_size = 0.01; }), "edge_min_size");
  // The standalone optimizers check theirs.
  Mesh m = make_mesh(*d, sphere_criteria(0.4), {});
  SmootherOptions bad;
  bad.freeze_bound = 1;
  EXPECT_EQ(field_of([&] { odt_optimize_mesh(m, *d, bad); }), "odt.freeze_bound");
  EXPECT_EQ(field_of([&] { lloyd_optimize_mesh(m, *d, bad); }), "lloyd.freeze_bound");
  PerturberOptions p;
  p.time_limit = -1;
  EXPECT_EQ(field_of([&] { perturb_mesh(m, *d, p); }), "perturb.time_limit");
  OptimizeOptions o;
  o.exude.sliver_bound = -1;
  EXPECT_EQ(field_of([&] { optimize_mesh(m, *d, o); }), "exude.sliver_bound");
  EXPECT_EQ(field_of([&] { check_optimize_options(o); }), "exude.sliver_bound");
}

TEST(Checks, WarningsBeforeTheRun) {
  const auto d = ball();
  MeshCriteria c = sphere_criteria(0.3);
  c.facet.angle = 35;
  c.cell.radius_edge_ratio = 1.5;
  const auto w = check_run(*d, c, {});
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NE(w[0].find("facet_angle 35"), std::string::npos) << w[0];
  EXPECT_NE(w[1].find("cell_radius_edge_ratio 1.5"), std::string::npos) << w[1];
  EXPECT_EQ(check_criteria(MeshCriteria{}).size(), 1u);  // no criterion at all
}

TEST(Pipeline, DefaultCriteriaScaleWithTheDomain) {
  const auto d =
      make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{10, 0, 0}, 4.0});
  const MeshCriteria c = default_criteria(*d);
  EXPECT_EQ(c.facet.angle, 30);
  EXPECT_DOUBLE_EQ(c.facet.size.constant(), 0.2);
  EXPECT_DOUBLE_EQ(c.cell.size.constant(), 0.2);
  EXPECT_DOUBLE_EQ(c.facet.distance.constant(), 0.02);
  EXPECT_EQ(c.cell.radius_edge_ratio, 2);
  EXPECT_TRUE(check_criteria(c).empty());
}

TEST(Pipeline, EveryStageIsTimed) {
  const auto d = ball();
  const Mesh m = make_mesh(*d, sphere_criteria(0.2), {});
  EXPECT_GT(m.times.initialize, 0);
  EXPECT_GE(m.times.protect, 0);
  EXPECT_GT(m.times.refine, 0);
  EXPECT_GT(m.times.optimize, 0);
  EXPECT_GT(m.times.extract, 0);
  EXPECT_GE(m.times.total, m.times.initialize + m.times.protect + m.times.refine +
                               m.times.optimize + m.times.extract);
  EXPECT_GT(m.refinement.facet_centres + m.refinement.cell_centres, 100u);
  EXPECT_GT(m.refinement.subdomain_queries, m.vertices.size());
}

// Curve edges of an input mesh come through the standalone optimizers when
// they are edges of its vertices' triangulation; the others are counted.
TEST(Pipeline, InputCurveEdgesAreKeptOrCounted) {
  const auto d = ball();
  MeshOptions o;
  o.optimize = OptimizeOptions::none();
  Mesh m = make_mesh(*d, sphere_criteria(0.3), o);
  const auto& t = m.tetrahedra[0];
  m.edges = {{t[0], t[1]}, {t[2], t[3]}};
  m.edge_curve = {1, 2};
  // Two vertices far apart: no edge of the triangulation.
  uint32_t far = 0;
  for (uint32_t v = 0; v < m.vertices.size(); ++v)
    if (squared_distance(m.vertices[v], m.vertices[t[0]]) >
        squared_distance(m.vertices[far], m.vertices[t[0]]))
      far = v;
  m.edges.push_back({t[0], far});
  m.edge_curve.push_back(3);
  optimize_mesh(m, *d, OptimizeOptions::none());
  ASSERT_EQ(m.edges.size(), 2u);
  EXPECT_EQ(m.refinement.input_edges_dropped, 1u);
  EXPECT_EQ(std::set<int32_t>(m.edge_curve.begin(), m.edge_curve.end()), (std::set<int32_t>{1, 2}));
  m.edge_curve.pop_back();
  EXPECT_THROW(optimize_mesh(m, *d, OptimizeOptions::none()), InputError);
}

// Beyond the criteria that guarantee termination refinement used to run for
// minutes (facet angle 45, radius-edge ratio 1 on the sphere); now it stops
// with not_converging and returns the mesh of the nearest guaranteed criteria.
TEST(Pipeline, CriteriaThatCannotBeMetStopWithNotConverging) {
  const auto d = ball();
  MeshOptions o;
  o.optimize = OptimizeOptions::none();
  const Mesh guaranteed = make_mesh(*d, sphere_criteria(0.2), o);
  ASSERT_EQ(guaranteed.stop_reason, StopReason::done);
  for (auto edit : {+[](MeshCriteria& c) { c.facet.angle = 45; },
                    +[](MeshCriteria& c) { c.cell.radius_edge_ratio = 1; }}) {
    MeshCriteria c = sphere_criteria(0.2);
    edit(c);
    EXPECT_FALSE(check_criteria(c).empty());  // warned
    const Mesh m = make_mesh(*d, c, o);
    EXPECT_EQ(m.stop_reason, StopReason::not_converging);
    EXPECT_EQ(m.vertices.size(), guaranteed.vertices.size());
    EXPECT_EQ(m.tetrahedra.size(), guaranteed.tetrahedra.size());
    EXPECT_EQ(m.refinement.facet_centres, guaranteed.refinement.facet_centres);
  }
  // A ratio under 2 that this mesh already meets ends as usual.
  MeshCriteria c = sphere_criteria(0.2);
  c.cell.radius_edge_ratio = 1.9;
  EXPECT_EQ(make_mesh(*d, c, o).stop_reason, StopReason::done);
  // Without a budget, the caller's bound stops it.
  c.facet.angle = 45;
  o.divergence_budget = 0;
  o.max_vertices = 2000;
  EXPECT_EQ(make_mesh(*d, c, o).stop_reason, StopReason::max_vertices);
  o.divergence_budget = -1;
  EXPECT_EQ(field_of([&] { make_mesh(*d, c, o); }), "divergence_budget");
}

// A domain that reports sharp features: the protect stage cannot keep them
// yet, and says so instead of meshing without them.
class FeaturedBall final : public Domain {
 public:
  FeaturedBall() : inner_(ball()) {
    FeatureCurve equator;
    equator.index = 1;
    for (int i = 0; i < 8; ++i)
      equator.points.push_back({std::cos(i * 0.785398), std::sin(i * 0.785398), 0});
    equator.closed = true;
    equator.patches = {1};
    features_.curves.push_back(equator);
  }
  Bbox bbox() const override { return inner_->bbox(); }
  int subdomain(const Vec3& p) const override { return inner_->subdomain(p); }
  std::optional<SurfacePoint> intersect(const Vec3& a, const Vec3& b) const override {
    return inner_->intersect(a, b);
  }
  std::vector<SurfacePoint> initial_points(int n, uint64_t seed) const override {
    return inner_->initial_points(n, seed);
  }
  std::pair<int, int> patch_sides(int patch) const override { return inner_->patch_sides(patch); }
  double error_bound() const override { return inner_->error_bound(); }
  const Features& features() const override { return features_; }

 private:
  std::unique_ptr<Domain> inner_;
  Features features_;
};

TEST(Pipeline, FeaturesThatCannotBeProtectedAreRefused) {
  FeaturedBall d;
  MeshCriteria c = sphere_criteria(0.3);
  c.edge.size = 0.1;  // accepted: the domain has features
  try {
    make_mesh(d, c, {});
    FAIL() << "meshed a domain with features";
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("1 feature curves"), std::string::npos) << e.what();
  }
}

TEST(Domain, DefaultProjectionSearchesAlongTheNormal) {
  const auto d = ball();
  const Vec3 n{0, 0, 1};
  const auto p = d->project({0, 0, 1.1}, 1, n, 0.5);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->z, 1.0, d->error_bound());
  EXPECT_FALSE(d->project({0, 0, 1.1}, 2, n, 0.5));       // no such patch there
  EXPECT_FALSE(d->project({0, 0, 1.1}, 1, n, 0.05));      // out of reach
  EXPECT_FALSE(d->project({0, 0, 1.1}, 1, Vec3{}, 0.5));  // no normal: no answer
  EXPECT_TRUE(d->features().empty());
}

// refine_mesh after the default optimization: the exudation's weights are
// dropped first, so the new criteria hold on the result (measured on the
// complex rebuilt from it, as refinement measures them).
TEST(Pipeline, RefineMeshAfterTheDefaultOptimizationMeetsTheNewCriteria) {
  const auto d = make_shape_domain(*find_shape("torus_sphere"));
  MeshCriteria coarse = sphere_criteria(0.3);
  Mesh m = make_mesh(*d, coarse, {});
  const size_t weighted = size_t(std::count_if(m.vertex_weight.begin(), m.vertex_weight.end(),
                                               [](double w) { return w != 0; }));
  ASSERT_GT(weighted, 0u);  // the exuder gave weights
  MeshOptions no_opt;
  no_opt.optimize = OptimizeOptions::none();
  const MeshCriteria fine = sphere_criteria(0.2);
  refine_mesh(m, *d, fine, no_opt);
  EXPECT_EQ(m.refinement.weights_reset, weighted);
  EXPECT_EQ(m.stop_reason, StopReason::done);
  EXPECT_TRUE(
      std::all_of(m.vertex_weight.begin(), m.vertex_weight.end(), [](double w) { return w == 0; }));
  mesher::MeshComplex again(*d);
  RefinementStats unused;
  mesher::initialize_from_mesh(again, m, 1, mesher::InputWeights::keep, "test", unused);
  const mesher::BadElements bad = mesher::count_bad_elements(again, fine);
  EXPECT_LE(bad.facets, m.refinement.duplicate_facet_centres);
  EXPECT_LE(bad.cells, m.refinement.duplicate_cell_centres);
  // With the default optimization, refine_mesh exudes again.
  refine_mesh(m, *d, sphere_criteria(0.15), {});
  EXPECT_GT(m.optimization.size(), 3u);
  EXPECT_EQ(m.optimization.back().name, "exude");
}

}  // namespace
}  // namespace tessa
