// End-to-end tests of the optimizers together, through make_mesh and the
// standalone functions: every configuration on both domains against the same
// checks, order and reports, determinism, the first exudation, the shared
// exudation time limit and parameter errors (the checks: optimize_fixtures.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "optimize/optimize_fixtures.hpp"

namespace tessa::optimize_test {
namespace {

// The names of the enabled optimizers in the order they must run.
std::vector<std::string> enabled_names(const OptimizeOptions& o) {
  std::vector<std::string> n;
  if (o.odt.enabled) n.push_back("odt");
  if (o.lloyd.enabled) n.push_back("lloyd");
  if (o.perturb.enabled && o.exude.enabled && o.exude.pre_exude) n.push_back("pre-exude");
  if (o.perturb.enabled) n.push_back("perturb");
  if (o.exude.enabled) n.push_back("exude");
  return n;
}

uint64_t bits(double x) {
  return std::bit_cast<uint64_t>(x);
}

void expect_identical(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  size_t differ = 0;
  for (size_t i = 0; i < a.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) differ += bits(a.vertices[i][k]) != bits(b.vertices[i][k]);
  EXPECT_EQ(differ, 0u) << "vertex coordinates differ";
  ASSERT_EQ(a.vertex_weight.size(), b.vertex_weight.size());
  differ = 0;
  for (size_t i = 0; i < a.vertex_weight.size(); ++i)
    differ += bits(a.vertex_weight[i]) != bits(b.vertex_weight[i]);
  EXPECT_EQ(differ, 0u) << "weights differ";
  EXPECT_EQ(a.vertex_dimension, b.vertex_dimension);
  EXPECT_EQ(a.vertex_index, b.vertex_index);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.tetrahedron_subdomain, b.tetrahedron_subdomain);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_patch, b.triangle_patch);
  EXPECT_EQ(a.triangle_sides, b.triangle_sides);
  ASSERT_EQ(a.optimization.size(), b.optimization.size());
  for (size_t i = 0; i < a.optimization.size(); ++i) {
    EXPECT_EQ(a.optimization[i].name, b.optimization[i].name);
    EXPECT_EQ(a.optimization[i].stop, b.optimization[i].stop);
    EXPECT_EQ(a.optimization[i].iterations, b.optimization[i].iterations);
    EXPECT_EQ(a.optimization[i].moves, b.optimization[i].moves);
  }
}

// --- each configuration on each domain --------------------------------------

const char* config_name(Config k) {
  switch (k) {
    case Config::odt:
      return "Odt";
    case Config::lloyd:
      return "Lloyd";
    case Config::perturb:
      return "Perturb";
    case Config::exude:
      return "Exude";
    case Config::defaults:
      return "Default";
    case Config::all:
      return "All";
  }
  return "?";
}

// The reports of a make_mesh run: one per enabled optimizer, in order, each
// sane, chained, and agreeing with the meshes at both ends.
void expect_reports(const OptimizeOptions& o, const Mesh& before, const Mesh& m) {
  std::vector<std::string> names;
  for (const auto& r : m.optimization) names.push_back(r.name);
  ASSERT_EQ(names, enabled_names(o));
  double total = 0;
  for (size_t i = 0; i < m.optimization.size(); ++i) {
    const OptimizerReport& r = m.optimization[i];
    expect_sane_report(r);
    total += r.seconds;
    if (r.name == "odt" || r.name == "lloyd") {
      const int limit = r.name == "odt" ? o.odt.max_iteration_number : o.lloyd.max_iteration_number;
      EXPECT_LE(r.iterations, size_t(limit)) << r.name;
      if (r.stop == OptimizeStop::iteration_limit) {
        EXPECT_EQ(r.iterations, size_t(limit)) << r.name;
      }
    }
    // Each optimizer starts from where the previous one ended.
    if (i > 0) {
      EXPECT_EQ(r.min_dihedral_before, m.optimization[i - 1].min_dihedral_after);
    }
  }
  // The first starts from the refined mesh, the last ends with the result
  // (the reports use a faster angle formula than the quality report).
  ASSERT_FALSE(m.optimization.empty());
  EXPECT_NEAR(m.optimization.front().min_dihedral_before, quality(before).dihedral_min, 1e-6);
  EXPECT_NEAR(m.optimization.back().min_dihedral_after, quality(m).dihedral_min, 1e-6);
  EXPECT_GE(m.times.optimize, total);
  EXPECT_EQ(m.stop_reason, StopReason::done);
}

// Weights are never negative, and only the exuder sets them.
void expect_weights_from_the_exuder(const Mesh& m, bool exude_alone) {
  size_t nonzero = 0, negative = 0;
  for (double w : m.vertex_weight) {
    nonzero += w != 0;
    negative += w < 0;
  }
  EXPECT_EQ(negative, 0u);
  const auto exude = std::find_if(m.optimization.begin(), m.optimization.end(),
                                  [](const OptimizerReport& r) { return r.name == "exude"; });
  if (exude == m.optimization.end()) {
    EXPECT_EQ(nonzero, 0u);
    return;
  }
  if (exude->moves > 0) {
    EXPECT_GT(nonzero, 0u);
  }
  if (exude_alone) {
    EXPECT_GT(exude->moves, 0u);
    EXPECT_GT(nonzero, 0u);
  }
}

std::string param_name(Shape s, Config k) {
  return std::string(shape_name(s)) + config_name(k);
}

// ctest runs every test in a process of its own: one test per shape and
// configuration makes each mesh once (the checks are traced by name).
class Optimizers : public ::testing::TestWithParam<std::tuple<Shape, Config>> {
 protected:
  Shape shape() const { return std::get<0>(GetParam()); }
  Config config() const { return std::get<1>(GetParam()); }
};

TEST_P(Optimizers, ImproveTheMeshWithoutBreakingIt) {
  const Case& c = get_case(shape());
  const Mesh& b = before(shape());
  const Mesh& a = after(shape(), config());
  {
    SCOPED_TRACE("consistent arrays");
    expect_consistent_arrays(a);
  }
  if (HasFatalFailure()) return;
  {
    SCOPED_TRACE("smallest dihedral angle");
    expect_min_dihedral_not_lower(b, a);
  }
  {
    SCOPED_TRACE("no inverted or flat tetrahedron");
    expect_no_inverted_or_flat(a);
  }
  {
    SCOPED_TRACE("surface vertices on the surface");
    expect_surface_vertices_on_surface(c, a);
  }
  {
    SCOPED_TRACE("volume per subdomain");
    expect_volumes_kept(c, b, a);
  }
  {
    SCOPED_TRACE("closed boundary");
    expect_boundary_closed(a);
  }
  {
    SCOPED_TRACE("regular triangulation");
    expect_regular(a);
  }
  {
    SCOPED_TRACE("reports");
    expect_reports(options_for(config()), b, a);
  }
  {
    SCOPED_TRACE("weights");
    expect_weights_from_the_exuder(a, config() == Config::exude);
  }
}

INSTANTIATE_TEST_SUITE_P(All, Optimizers,
                         ::testing::Combine(::testing::Values(Shape::sphere, Shape::torus_sphere),
                                            ::testing::Values(Config::odt, Config::lloyd,
                                                              Config::perturb, Config::exude,
                                                              Config::defaults, Config::all)),
                         [](const ::testing::TestParamInfo<std::tuple<Shape, Config>>& info) {
                           return param_name(std::get<0>(info.param), std::get<1>(info.param));
                         });

// The same call twice gives bit-identical meshes: with all four optimizers
// (each of them runs there) and with the defaults.
class OptimizersDeterminism : public Optimizers {};

TEST_P(OptimizersDeterminism, SameCallTwiceGivesTheSameMesh) {
  expect_identical(after(shape(), config()), mesh_with(shape(), options_for(config())));
}

INSTANTIATE_TEST_SUITE_P(All, OptimizersDeterminism,
                         ::testing::Combine(::testing::Values(Shape::sphere, Shape::torus_sphere),
                                            ::testing::Values(Config::defaults, Config::all)),
                         [](const ::testing::TestParamInfo<std::tuple<Shape, Config>>& info) {
                           return param_name(std::get<0>(info.param), std::get<1>(info.param));
                         });

// The reference the volume check falls back on is the domain's volume.
TEST(ReferenceVolumes, UnitSphereAndTorusSphere) {
  const auto sphere = reference_volumes(*get_case(Shape::sphere).domain);
  ASSERT_EQ(sphere.size(), 1u);
  EXPECT_NEAR(sphere.at(1), 4.0 * std::numbers::pi / 3.0, 2e-3 * 4.19);
  // The torus (R = 1.5, r = 0.5) has volume 2 pi^2 R r^2 = 7.4022, shared by
  // subdomains 1 (torus only) and 3 (torus and sphere).
  const auto ts = reference_volumes(*get_case(Shape::torus_sphere).domain);
  ASSERT_EQ(ts.size(), 3u);
  EXPECT_NEAR(ts.at(1) + ts.at(3), 2 * std::numbers::pi * std::numbers::pi * 1.5 * 0.25,
              2e-3 * 7.4);
}

TEST(OptimizeNone, RunsNothing) {
  const Mesh& m = before(Shape::sphere);
  EXPECT_TRUE(m.optimization.empty());
  for (double w : m.vertex_weight) ASSERT_EQ(w, 0);
}

// --- the standalone functions -------------------------------------------------

TEST(StandaloneOptimizers, PerturbThenExudeAppendTheirReports) {
  const Case& c = get_case(Shape::sphere);
  const Mesh& none = before(Shape::sphere);
  Mesh m = none;
  const OptimizerReport p = perturb_mesh(m, *c.domain);
  ASSERT_EQ(m.optimization.size(), 1u);
  EXPECT_EQ(m.optimization[0].name, "perturb");
  EXPECT_EQ(p.name, "perturb");
  EXPECT_EQ(p.moves, m.optimization[0].moves);
  expect_sane_report(p);
  EXPECT_NEAR(p.min_dihedral_after, quality(m).dihedral_min, 1e-6);
  expect_valid(c, none, m);
  const Mesh perturbed = m;
  const OptimizerReport e = exude_mesh(m, *c.domain);
  ASSERT_EQ(m.optimization.size(), 2u);
  EXPECT_EQ(m.optimization[0].name, "perturb");
  EXPECT_EQ(m.optimization[1].name, "exude");
  EXPECT_EQ(e.name, "exude");
  expect_sane_report(e);
  EXPECT_NEAR(e.min_dihedral_after, quality(m).dihedral_min, 1e-6);
  expect_valid(c, perturbed, m);
  expect_valid(c, none, m);
  EXPECT_GE(m.times.optimize, p.seconds + e.seconds);
}

TEST(StandaloneOptimizers, OptimizeMeshRunsTheEnabledOnesInOrder) {
  const Case& c = get_case(Shape::sphere);
  const Mesh& none = before(Shape::sphere);
  Mesh m = none;
  const OptimizeOptions o = options_for(Config::all);
  optimize_mesh(m, *c.domain, o);
  std::vector<std::string> names;
  for (const auto& r : m.optimization) {
    names.push_back(r.name);
    expect_sane_report(r);
  }
  EXPECT_EQ(names, enabled_names(o));
  expect_valid(c, none, m);
  // Deterministic too.
  Mesh again = none;
  optimize_mesh(again, *c.domain, o);
  expect_identical(m, again);
}

TEST(StandaloneOptimizers, EmptyMeshIsAnInputError) {
  const Case& c = get_case(Shape::sphere);
  Mesh empty;
  EXPECT_THROW(optimize_mesh(empty, *c.domain, OptimizeOptions{}), InputError);
  EXPECT_THROW(perturb_mesh(empty, *c.domain), InputError);
  EXPECT_THROW(exude_mesh(empty, *c.domain), InputError);
  EXPECT_THROW(odt_optimize_mesh(empty, *c.domain), InputError);
  EXPECT_THROW(lloyd_optimize_mesh(empty, *c.domain), InputError);
}

// --- bad parameters -------------------------------------------------------------

std::vector<SmootherOptions> bad_smoother_options() {
  std::vector<SmootherOptions> bad;
  auto with = [&](auto change) {
    SmootherOptions o;
    o.enabled = true;
    change(o);
    bad.push_back(o);
  };
  with([](SmootherOptions& o) { o.time_limit = -1; });
  with([](SmootherOptions& o) { o.time_limit = std::nan(""); });
  with([](SmootherOptions& o) { o.convergence = 0; });
  with([](SmootherOptions& o) { o.convergence = 1; });
  with([](SmootherOptions& o) { o.convergence = std::nan(""); });
  with([](SmootherOptions& o) { o.freeze_bound = -0.1; });
  with([](SmootherOptions& o) { o.freeze_bound = 1; });
  with([](SmootherOptions& o) { o.freeze_bound = std::nan(""); });
  with([](SmootherOptions& o) { o.max_iteration_number = -1; });
  return bad;
}

template <class Options>
std::vector<Options> bad_sliver_options() {
  std::vector<Options> bad(5);
  bad[0].time_limit = -1;
  bad[1].time_limit = std::nan("");
  bad[2].sliver_bound = -1;
  bad[3].sliver_bound = 90;
  bad[4].sliver_bound = std::nan("");
  return bad;
}

TEST(OptimizerParameters, BadOnesThrowCriteriaErrorThroughMakeMesh) {
  const Case& c = get_case(Shape::sphere);
  auto expect_throws = [&](const OptimizeOptions& o, const char* what) {
    MeshOptions mo;
    mo.optimize = o;
    EXPECT_THROW(make_mesh(*c.domain, c.criteria, mo), CriteriaError) << what;
  };
  for (const SmootherOptions& s : bad_smoother_options()) {
    OptimizeOptions o = OptimizeOptions::none();
    o.odt = s;
    expect_throws(o, "odt");
    o = OptimizeOptions::none();
    o.lloyd = s;
    expect_throws(o, "lloyd");
  }
  for (const PerturberOptions& p : bad_sliver_options<PerturberOptions>()) {
    OptimizeOptions o;
    o.perturb = p;
    expect_throws(o, "perturb");
  }
  for (const ExuderOptions& e : bad_sliver_options<ExuderOptions>()) {
    OptimizeOptions o;
    o.exude = e;
    expect_throws(o, "exude");
  }
}

TEST(OptimizerParameters, BadOnesThrowCriteriaErrorThroughTheStandaloneFunctions) {
  const Case& c = get_case(Shape::sphere);
  const Mesh& none = before(Shape::sphere);
  for (const SmootherOptions& s : bad_smoother_options()) {
    Mesh m = none;
    EXPECT_THROW(odt_optimize_mesh(m, *c.domain, s), CriteriaError);
    EXPECT_THROW(lloyd_optimize_mesh(m, *c.domain, s), CriteriaError);
    OptimizeOptions o = OptimizeOptions::none();
    o.odt = s;
    EXPECT_THROW(optimize_mesh(m, *c.domain, o), CriteriaError);
    o = OptimizeOptions::none();
    o.lloyd = s;
    EXPECT_THROW(optimize_mesh(m, *c.domain, o), CriteriaError);
  }
  for (const PerturberOptions& p : bad_sliver_options<PerturberOptions>()) {
    Mesh m = none;
    EXPECT_THROW(perturb_mesh(m, *c.domain, p), CriteriaError);
    OptimizeOptions o;
    o.perturb = p;
    EXPECT_THROW(optimize_mesh(m, *c.domain, o), CriteriaError);
  }
  for (const ExuderOptions& e : bad_sliver_options<ExuderOptions>()) {
    Mesh m = none;
    EXPECT_THROW(exude_mesh(m, *c.domain, e), CriteriaError);
    OptimizeOptions o;
    o.exude = e;
    EXPECT_THROW(optimize_mesh(m, *c.domain, o), CriteriaError);
  }
}

TEST(OptimizerParameters, LimitsOfTheRangesAreAccepted) {
  // Not errors: time limit 0 (none), freeze bound 0, sliver bound 0 (each
  // optimizer's automatic bound) and just under 90.
  const Case& c = get_case(Shape::sphere);
  Mesh m = before(Shape::sphere);
  SmootherOptions s;
  s.max_iteration_number = 1;
  s.freeze_bound = 0;
  EXPECT_NO_THROW(odt_optimize_mesh(m, *c.domain, s));
  ExuderOptions e;
  e.sliver_bound = 0;
  EXPECT_NO_THROW(exude_mesh(m, *c.domain, e));
  PerturberOptions p;
  p.sliver_bound = 89.9;
  p.time_limit = 0.05;
  EXPECT_NO_THROW(perturb_mesh(m, *c.domain, p));
}

// The first exudation and the last share the exuder's time limit: spent by
// the first, the last stops at once.
TEST(OptimizerTimeLimit, BothExudationsShareTheExudersTimeLimit) {
  const Case& c = get_case(Shape::sphere);
  OptimizeOptions o;
  o.perturb.sliver_bound = 30;  // the first exudation's bound: much work
  o.perturb.time_limit = 0.01;
  o.exude.time_limit = 0.01;
  Mesh m = big_sphere();
  optimize_mesh(m, *c.domain, o);
  std::vector<std::string> names;
  for (const auto& r : m.optimization) names.push_back(r.name);
  ASSERT_EQ(names, (std::vector<std::string>{"pre-exude", "perturb", "exude"}));
  const OptimizerReport &first = m.optimization[0], &last = m.optimization[2];
  EXPECT_EQ(first.stop, OptimizeStop::time_limit);
  EXPECT_EQ(last.stop, OptimizeStop::time_limit);
  EXPECT_EQ(last.moves, 0u);
  EXPECT_LT(first.seconds + last.seconds, o.exude.time_limit + kTimeMargin);
  expect_valid(c, big_sphere(), m);
}

// --- the first exudation ----------------------------------------------------------

// With both the perturber and the exuder the exuder runs first too, and
// leaves the perturber a fraction of the moves for the same bound; it keeps
// the mesh valid (the perturber moves weighted vertices) and runs only when
// both do.
TEST(FirstExudation, LeavesThePerturberFewerMovesForTheSameBound) {
  for (Shape s : {Shape::sphere, Shape::torus_sphere}) {
    SCOPED_TRACE(shape_name(s));
    const Case& c = get_case(s);
    const Mesh& with = after(s, Config::defaults);
    OptimizeOptions o;
    o.exude.pre_exude = false;
    const Mesh without = mesh_with(s, o);
    ASSERT_EQ(with.optimization.size(), 3u);
    ASSERT_EQ(without.optimization.size(), 2u);
    const OptimizerReport &first = with.optimization[0], &p = with.optimization[1];
    EXPECT_EQ(first.name, "pre-exude");
    EXPECT_GT(first.moves, 0u);
    EXPECT_GT(first.min_dihedral_after, first.min_dihedral_before);
    const OptimizerReport& p0 = without.optimization[0];
    ASSERT_EQ(p0.name, "perturb");
    std::printf("%s: perturber moves %zu with the first exudation, %zu without\n", shape_name(s),
                p.moves, p0.moves);
    EXPECT_EQ(p.stop, OptimizeStop::bound_reached) << to_string(p.stop);
    EXPECT_EQ(p0.stop, OptimizeStop::bound_reached) << to_string(p0.stop);
    EXPECT_LT(3 * p.moves, p0.moves);
    EXPECT_GE(quality(with).dihedral_min, PerturberOptions{}.sliver_bound);
    expect_valid(c, before(s), without);
  }
  // Only with both.
  for (const bool perturb : {false, true}) {
    OptimizeOptions o;
    o.perturb.enabled = perturb;
    o.exude.enabled = !perturb;
    const Mesh m = mesh_with(Shape::sphere, o);
    ASSERT_EQ(m.optimization.size(), 1u);
    EXPECT_EQ(m.optimization[0].name, perturb ? "perturb" : "exude");
  }
}

}  // namespace
}  // namespace tessa::optimize_test
