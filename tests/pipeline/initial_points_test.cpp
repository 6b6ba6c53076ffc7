// MeshOptions::initial_points (the manual's custom initialization): a
// component the domain's sample misses is meshed from a point on it, the
// domain's sample comes in only when the given points span no tetrahedron,
// every bad point is refused naming it, refine_mesh refuses them, and the
// run stays deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "common/surfaces.hpp"
#include "tessa/tessa.hpp"

namespace tessa {
namespace {

// A unit ball and a ball of radius 0.015 centred on a cell centre of the
// sampling grid (the bounding sphere's box, [-2, 2]^3 in 128 cells of
// 0.03125, seed 1: unshifted): its nearest grid point is 0.027 away, its
// nearest grid edge 0.022, so no grid edge crosses it and the sample has no
// point on it.
constexpr double kTinyRadius = 0.015;
constexpr Vec3 kTinyCentre{1.5 + 0.015625, 0.015625, 0.015625};

std::unique_ptr<Domain> ball_and_speck() {
  return make_implicit_domain(
      [](const Vec3& p) { return std::min(norm(p) - 1, norm(p - kTinyCentre) - kTinyRadius); },
      {{0, 0, 0}, 2.0}, 1e-4);
}

std::unique_ptr<Domain> ball() {
  return make_implicit_domain([](const Vec3& p) { return dot(p, p) - 1; }, {{0, 0, 0}, 2.0});
}

MeshOptions no_optimization() {
  MeshOptions o;
  o.optimize = OptimizeOptions::none();
  return o;
}

// Tetrahedra whose centroid is within twice the speck's radius of its centre.
size_t tetrahedra_on_speck(const Mesh& m) {
  size_t n = 0;
  for (const auto& t : m.tetrahedra) {
    const Vec3 c =
        (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]] + m.vertices[t[3]]) / 4.0;
    n += norm(c - kTinyCentre) < 2 * kTinyRadius;
  }
  return n;
}

size_t tetrahedra_on_ball(const Mesh& m) {
  return m.tetrahedra.size() - tetrahedra_on_speck(m);
}

MeshCriteria speck_criteria(const Domain& d) {
  MeshCriteria c = default_criteria(d);
  c.facet.distance = 0.002;  // a few facets on the speck too
  return c;
}

// The vertex of `m` at p (exactly: no optimizer moved it), or -1.
int vertex_at(const Mesh& m, const Vec3& p) {
  for (size_t i = 0; i < m.vertices.size(); ++i)
    if (m.vertices[i] == p) return int(i);
  return -1;
}

TEST(InitialPoints, SampleMissesTheSpeck) {
  const auto d = ball_and_speck();
  const Mesh m = make_mesh(*d, speck_criteria(*d), no_optimization());
  EXPECT_EQ(tetrahedra_on_speck(m), 0u);
  EXPECT_GT(tetrahedra_on_ball(m), 100u);
  EXPECT_EQ(m.refinement.user_initial_points, 0u);
}

// One point on the speck: alone it spans no tetrahedron, so the domain's
// sample comes in too, and the ball is meshed as well.
TEST(InitialPoints, OnePointOnTheSpeckMeshesIt) {
  const auto d = ball_and_speck();
  MeshOptions o = no_optimization();
  const Vec3 on_speck = kTinyCentre + Vec3{kTinyRadius, 0, 0};
  o.initial_points = {{on_speck, 2, 0}};
  const Mesh m = make_mesh(*d, speck_criteria(*d), o);
  EXPECT_GT(tetrahedra_on_speck(m), 0u);
  EXPECT_GT(tetrahedra_on_ball(m), 100u);
  EXPECT_EQ(m.refinement.user_initial_points, 1u);
  EXPECT_GT(m.refinement.initial_points, 1u);  // and the sample
  const int v = vertex_at(m, on_speck);
  ASSERT_GE(v, 0);
  EXPECT_EQ(m.vertex_dimension[v], 2);
  EXPECT_EQ(m.vertex_index[v], 1);  // the patch, from the domain
}

// Four points off a plane are the whole start: the sample is not used, so
// they must see every component (here six on the ball, one on the speck).
TEST(InitialPoints, FourPointsOffAPlaneAreTheWholeStart) {
  const auto d = ball_and_speck();
  MeshOptions o = no_optimization();
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {-1.0, 1.0}) {
      Vec3 p;
      p[axis] = side;
      o.initial_points.push_back({p});
    }
  o.initial_points.push_back({kTinyCentre + Vec3{0, kTinyRadius, 0}});
  const Mesh m = make_mesh(*d, speck_criteria(*d), o);
  EXPECT_EQ(m.refinement.initial_points, 7u);
  EXPECT_EQ(m.refinement.user_initial_points, 7u);
  EXPECT_GT(tetrahedra_on_speck(m), 0u);
  EXPECT_GT(tetrahedra_on_ball(m), 100u);
}

TEST(InitialPoints, FewerThanFourOrCoplanarPointsFallBackOnTheSample) {
  const auto d = ball();
  const std::vector<std::vector<InitialPoint>> cases = {
      {{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}},
      {{{1, 0, 0}}, {{0, 1, 0}}, {{-1, 0, 0}}, {{0, -1, 0}}},  // on z = 0
  };
  for (const auto& given : cases) {
    MeshOptions o = no_optimization();
    o.initial_points = given;
    const Mesh m = make_mesh(*d, default_criteria(*d), o);
    EXPECT_EQ(m.refinement.user_initial_points, given.size());
    EXPECT_GT(m.refinement.initial_points, given.size() + 20);
    EXPECT_EQ(m.stop_reason, StopReason::done);
    EXPECT_GT(m.tetrahedra.size(), 100u);
  }
}

// A volume point takes its subdomain from the domain when its index is 0.
TEST(InitialPoints, VolumePointTakesItsSubdomain) {
  const auto d = ball();
  MeshOptions o = no_optimization();
  const Vec3 inside{0.1, 0.2, 0.3};
  o.initial_points = {{inside, 3, 0}};
  const Mesh m = make_mesh(*d, default_criteria(*d), o);
  const int v = vertex_at(m, inside);
  ASSERT_GE(v, 0);
  EXPECT_EQ(m.vertex_dimension[v], 3);
  EXPECT_EQ(m.vertex_index[v], 1);
}

// A triangle-surface domain answers index 0 alike: the patch of the face the
// point is on; an index that is no patch of it is refused.
TEST(InitialPoints, PolyhedralDomainGivesThePatch) {
  PolyhedralInput in;
  PolyhedralSurface box;
  box.surface = test::box_surface({-1, -1, -1}, {1, 1, 1});
  in.surfaces.push_back(box);
  const auto d = make_polyhedral_domain(in);
  MeshOptions o = no_optimization();
  const Vec3 on_face{1, 0.2, 0.3};
  o.initial_points = {{on_face}};
  const Mesh m = make_mesh(*d, default_criteria(*d), o);
  const int v = vertex_at(m, on_face);
  ASSERT_GE(v, 0);
  EXPECT_EQ(m.vertex_dimension[v], 2);
  EXPECT_EQ(m.vertex_index[v], 1);
  o.initial_points = {{on_face, 2, 2}};
  try {
    make_mesh(*d, default_criteria(*d), o);
    ADD_FAILURE() << "no error";
  } catch (const CriteriaError& e) {
    EXPECT_NE(std::string(e.what()).find("index 2 is no surface patch"), std::string::npos)
        << e.what();
  }
}

TEST(InitialPoints, SameOptionsSameMesh) {
  const auto d = ball_and_speck();
  MeshOptions o;  // the default optimization too
  o.initial_points = {{kTinyCentre + Vec3{0, 0, -kTinyRadius}}, {{0.2, 0.1, 0}, 3}};
  const Mesh a = make_mesh(*d, speck_criteria(*d), o);
  const Mesh b = make_mesh(*d, speck_criteria(*d), o);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.vertex_index, b.vertex_index);
}

// Every check, through make_mesh and check_run alike: CriteriaError with
// field initial_points, naming the point and what is wrong.
TEST(InitialPoints, BadPointsAreRefusedNamingThem) {
  const auto d = ball();
  const MeshCriteria c = default_criteria(*d);
  struct Case {
    InitialPoint bad;
    std::string says;
  };
  const Case cases[] = {
      {{{NAN, 0, 0}}, "point 1 at (nan, 0, 0): its coordinates must be finite"},
      {{{0, INFINITY, 0}}, "must be finite"},
      {{{3, 0, 0}}, "point 1 at (3, 0, 0): it is outside the domain's bounding box"},
      {{{1, 0, 0}, 4}, "point 1 at (1, 0, 0): dimension 4 is not 0, 1, 2 or 3"},
      {{{1, 0, 0}, -1}, "dimension -1 is not 0, 1, 2 or 3"},
      {{{1, 0, 0}, 1}, "dimension 1 (a curve point) needs sharp features, and the domain has none"},
      {{{1, 0, 0}, 0}, "dimension 0 (a corner) needs sharp features"},
      {{{1, 0, 0}, 2, 7}, "index 7 is no surface patch of the domain"},
      {{{1, 0, 0}, 2, -2}, "index -2 is negative"},
      {{{0, 0, 0}, 2, 0}, "no surface of the domain is near it"},
      {{{1.5, 0, 0}, 3, 0}, "a volume point (dimension 3) must be inside the domain"},
      {{{0, 0, 0}, 3, 2}, "index 2 is not the subdomain there (1)"},
  };
  for (const Case& k : cases) {
    MeshOptions o = no_optimization();
    o.initial_points = {{{1, 0, 0}}, k.bad};  // the first is fine: the second is named
    for (int through = 0; through < 2; ++through) {
      try {
        if (through == 0)
          make_mesh(*d, c, o);
        else
          check_run(*d, c, o);
        ADD_FAILURE() << "no error for " << k.says;
      } catch (const CriteriaError& e) {
        EXPECT_EQ(e.field(), "initial_points");
        EXPECT_NE(std::string(e.problem()).find(k.says), std::string::npos) << e.what();
        EXPECT_EQ(e.problem().rfind("point 1 at (", 0), 0u) << e.what();
      }
    }
  }
}

TEST(InitialPoints, RefineMeshRefusesThem) {
  const auto d = ball();
  Mesh m = make_mesh(*d, default_criteria(*d), no_optimization());
  MeshOptions o = no_optimization();
  o.initial_points = {{{1, 0, 0}}};
  try {
    refine_mesh(m, *d, default_criteria(*d), o);
    ADD_FAILURE() << "no error";
  } catch (const CriteriaError& e) {
    EXPECT_EQ(e.field(), "initial_points");
    EXPECT_NE(std::string(e.what()).find("refine_mesh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tessa
