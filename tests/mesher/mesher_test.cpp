// End-to-end tests of Delaunay refinement on implicit domains: the criteria
// hold on every element, the mesh is valid and closed, the volume and the
// surface are right, labels are right, bad input gets clear errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "common/criteria.hpp"
#include "geometry/constructions.hpp"
#include "geometry/predicates.hpp"
#include "tessa/tessa.hpp"

namespace tessa {
namespace {

using test::sphere_criteria;

constexpr double kPi = 3.14159265358979323846;

double sphere_f(const Vec3& p) {
  return p.x * p.x + p.y * p.y + p.z * p.z - 1.0;
}

MeshOptions no_optimization() {
  MeshOptions o;
  o.optimize = OptimizeOptions::none();
  o.validate = true;
  return o;
}

double tet_volume(const Mesh& m, size_t i) {
  const auto& t = m.tetrahedra[i];
  const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]],
             &d = m.vertices[t[3]];
  return dot(cross(b - a, c - a), d - a) / 6.0;
}

double min_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 p[3] = {a, b, c};
  double best = 180;
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    best = std::min(best, std::atan2(norm(cross(u, v)), dot(u, v)) * 180 / kPi);
  }
  return best;
}

// Every boundary edge is shared by exactly two boundary triangles with
// opposite orientations: the surface is closed and consistently oriented.
void expect_closed_oriented(const Mesh& m) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i) ++directed[{t[i], t[(i + 1) % 3]}];
  for (const auto& [e, n] : directed) {
    EXPECT_EQ(n, 1) << "edge used twice in one direction";
    const auto it = directed.find({e.second, e.first});
    EXPECT_TRUE(it != directed.end() && it->second == 1) << "open or non-manifold edge";
  }
}

TEST(Mesher, SphereMeetsEveryCriterion) {
  const double s = 0.1;
  auto dom = make_implicit_domain(sphere_f, {{0, 0, 0}, 2.0});
  const MeshCriteria c = sphere_criteria(s);
  const Mesh m = make_mesh(*dom, c, no_optimization());
  EXPECT_EQ(m.stop_reason, StopReason::done);
  ASSERT_GT(m.tetrahedra.size(), 1000u);
  ASSERT_GT(m.triangles.size(), 200u);
  // Cells: positive, radius-edge <= 2 and circumradius <= s.
  for (size_t i = 0; i < m.tetrahedra.size(); ++i) {
    ASSERT_GT(tet_volume(m, i), 0);
    EXPECT_EQ(m.tetrahedron_subdomain[i], 1);
    const auto& t = m.tetrahedra[i];
    const auto z = geometry::weighted_circumcenter(m.vertices[t[0]], 0, m.vertices[t[1]], 0,
                                                   m.vertices[t[2]], 0, m.vertices[t[3]], 0);
    ASSERT_TRUE(z);
    const double r = norm(*z - m.vertices[t[0]]);
    double lmin = INFINITY;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        lmin = std::min(lmin, norm(m.vertices[t[a]] - m.vertices[t[b]]));
    EXPECT_LE(r, s * (1 + 1e-9));
    EXPECT_LE(r / lmin, 2 * (1 + 1e-9));
  }
  // Facets: angles >= 30 degrees, circumradius <= size (the surface ball is at
  // least as large), vertices on the surface within the error bound.
  const double err = dom->error_bound();
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &d = m.vertices[t[2]];
    EXPECT_GE(min_angle_deg(a, b, d), 30 - 1e-6);
    const auto z = geometry::weighted_circumcenter(a, 0, b, 0, d, 0);
    ASSERT_TRUE(z);
    EXPECT_LE(norm(*z - a), s * (1 + 1e-9));
    EXPECT_EQ(m.triangle_patch[i], 1);
    EXPECT_EQ(m.triangle_sides[i][0], 1);
    EXPECT_EQ(m.triangle_sides[i][1], 0);
    // Outward: the normal points away from the centre.
    EXPECT_GT(dot(cross(b - a, d - a), a + b + d), 0);
    for (uint32_t v : t) {
      EXPECT_LE(std::fabs(norm(m.vertices[v]) - 1.0), err);
      EXPECT_EQ(m.vertex_dimension[v], 2);
    }
  }
  expect_closed_oriented(m);
}

TEST(Mesher, SphereVolumeWithinOnePercentAtSize005) {
  auto dom = make_implicit_domain(sphere_f, {{0, 0, 0}, 2.0});
  const Mesh m = make_mesh(*dom, sphere_criteria(0.05), no_optimization());
  double vol = 0;
  for (size_t i = 0; i < m.tetrahedra.size(); ++i) vol += tet_volume(m, i);
  EXPECT_NEAR(vol, 4.0 / 3.0 * kPi, 0.01 * 4.0 / 3.0 * kPi);
  expect_closed_oriented(m);
}

TEST(Mesher, DeterministicForAFixedSeed) {
  auto dom = make_implicit_domain(sphere_f, {{0, 0, 0}, 2.0});
  const Mesh a = make_mesh(*dom, sphere_criteria(0.15), no_optimization());
  const Mesh b = make_mesh(*dom, sphere_criteria(0.15), no_optimization());
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (size_t i = 0; i < a.vertices.size(); ++i) ASSERT_EQ(a.vertices[i], b.vertices[i]);
  EXPECT_EQ(a.tetrahedra, b.tetrahedra);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(Mesher, MultiDomainLabelsMatchTheDomain) {
  // The manual's torus + sphere pair, both ways: "+-" keeps the part of the
  // sphere outside the torus, "-+" the torus outside the sphere.
  auto torus = [](const Vec3& p) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y) - 1.0;
    return r * r + p.z * p.z - 0.16;
  };
  auto sphere = [](const Vec3& p) { return p.x * p.x + p.y * p.y + p.z * p.z - 1.0; };
  auto dom = make_multi_domain({torus, sphere}, {{0, 0, 0}, 2.0}, {"+-", "-+", "--"});
  MeshCriteria c;
  c.facet.angle = 30;
  c.facet.size = 0.15;
  c.facet.distance = 0.02;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = 0.15;
  const Mesh m = make_mesh(*dom, c, no_optimization());
  std::set<int> labels(m.tetrahedron_subdomain.begin(), m.tetrahedron_subdomain.end());
  EXPECT_EQ(labels, (std::set<int>{1, 2, 3}));
  // Points sampled inside each tetrahedron carry its label, but near the
  // boundary where the mesh only approximates the surface.
  size_t agree = 0;
  for (size_t i = 0; i < m.tetrahedra.size(); ++i) {
    const auto& t = m.tetrahedra[i];
    const Vec3 g =
        (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]] + m.vertices[t[3]]) / 4.0;
    agree += dom->subdomain(g) == m.tetrahedron_subdomain[i];
  }
  EXPECT_GT(double(agree), 0.97 * double(m.tetrahedra.size()));
  // Interfaces between two subdomains are there too.
  size_t interfaces = 0;
  for (const auto& s : m.triangle_sides) interfaces += s[1] != 0;
  EXPECT_GT(interfaces, 50u);
}

TEST(Mesher, RefineMeshContinuesUnderNewCriteria) {
  auto dom = make_implicit_domain(sphere_f, {{0, 0, 0}, 2.0});
  Mesh m = make_mesh(*dom, sphere_criteria(0.3), no_optimization());
  const size_t coarse = m.vertices.size();
  refine_mesh(m, *dom, sphere_criteria(0.12), no_optimization());
  EXPECT_GT(m.vertices.size(), 2 * coarse);
  for (size_t i = 0; i < m.tetrahedra.size(); ++i) {
    const auto& t = m.tetrahedra[i];
    const auto z = geometry::weighted_circumcenter(m.vertices[t[0]], 0, m.vertices[t[1]], 0,
                                                   m.vertices[t[2]], 0, m.vertices[t[3]], 0);
    EXPECT_LE(norm(*z - m.vertices[t[0]]), 0.12 * (1 + 1e-9));
  }
  expect_closed_oriented(m);
}

TEST(Mesher, BoundsStopTheRunAndSaySo) {
  auto dom = make_implicit_domain(sphere_f, {{0, 0, 0}, 2.0});
  MeshOptions o = no_optimization();
  o.max_vertices = 500;
  const Mesh m = make_mesh(*dom, sphere_criteria(0.02), o);
  EXPECT_EQ(m.stop_reason, StopReason::max_vertices);
  EXPECT_LE(m.vertices.size(), 500u);
  o.max_vertices = 0;
  o.progress = [](const char*, size_t, double) { return false; };
  EXPECT_EQ(make_mesh(*dom, sphere_criteria(0.02), o).stop_reason, StopReason::cancelled);
}

TEST(Mesher, ManifoldOptionGivesAManifoldSurface) {
  // A coarse torus: without the manifold criterion the surface may pinch.
  auto torus = [](const Vec3& p) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y) - 1.0;
    return r * r + p.z * p.z - 0.09;
  };
  auto dom = make_implicit_domain(torus, {{0, 0, 0}, 2.0});
  MeshCriteria c;
  c.facet.angle = 25;
  c.facet.size = 0.5;
  c.cell.radius_edge_ratio = 3;
  MeshOptions o = no_optimization();
  o.manifold = Manifold::manifold;
  const Mesh m = make_mesh(*dom, c, o);
  expect_closed_oriented(m);
  // Every vertex's triangles form one fan.
  std::map<uint32_t, int> tris_at, edges_at;
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i) {
      ++tris_at[t[i]];
      edges.insert({std::min(t[i], t[(i + 1) % 3]), std::max(t[i], t[(i + 1) % 3])});
    }
  for (const auto& e : edges) ++edges_at[e.first], ++edges_at[e.second];
  for (const auto& [v, n] : tris_at) EXPECT_EQ(n, edges_at[v]) << "vertex " << v;
  // Euler characteristic of a torus: V - E + F = 0.
  EXPECT_EQ(long(tris_at.size()) - long(edges.size()) + long(m.triangles.size()), 0);
}

TEST(Mesher, SamePatchTopologyKeepsVerticesOnTheirPatch) {
  // Nested spheres: two patches that never meet (no junction curve).
  auto inner = [](const Vec3& p) { return dot(p, p) - 0.25; };
  auto outer = [](const Vec3& p) { return dot(p, p) - 1.0; };
  auto dom = make_multi_domain({inner, outer}, {{0, 0, 0}, 2.0}, {"--", "+-"});
  MeshCriteria c = sphere_criteria(0.2);
  c.facet.topology = FacetTopology::vertices_on_same_surface_patch;
  MeshOptions o = no_optimization();
  o.manifold = Manifold::manifold_with_boundary;
  const Mesh m = make_mesh(*dom, c, o);
  std::set<int> patches(m.triangle_patch.begin(), m.triangle_patch.end());
  EXPECT_EQ(patches.size(), 2u);
  for (size_t i = 0; i < m.triangles.size(); ++i)
    for (uint32_t v : m.triangles[i]) {
      EXPECT_EQ(m.vertex_dimension[v], 2);
      EXPECT_EQ(m.vertex_index[v], m.triangle_patch[i]);
    }
  expect_closed_oriented(m);
}

TEST(Mesher, SamePatchTopologyTerminatesWherePatchesMeet) {
  // Regression: where three subdomains meet along a curve no facet there can
  // have all its vertices on its own patch; refinement used to run until a
  // bound. It now stops at the oracle's accuracy.
  auto torus = [](const Vec3& p) {
    const double r = std::sqrt(p.x * p.x + p.y * p.y) - 1.0;
    return r * r + p.z * p.z - 0.16;
  };
  auto sphere = [](const Vec3& p) { return dot(p, p) - 1.0; };
  auto dom = make_multi_domain({torus, sphere}, {{0, 0, 0}, 2.0}, {}, 1e-2);
  MeshCriteria c = sphere_criteria(0.4);
  c.facet.topology = FacetTopology::vertices_on_same_surface_patch;
  MeshOptions o = no_optimization();
  o.max_vertices = 400000;  // a safety net: the test fails if it is reached
  const Mesh m = make_mesh(*dom, c, o);
  EXPECT_EQ(m.stop_reason, StopReason::done);
  EXPECT_LT(m.vertices.size(), 200000u);
  // Away from the junction curves the topology holds (most triangles; the
  // many small ones along the curves cannot: about a quarter here, a share
  // that moves by a few tenths of a percent with which of two nearby
  // crossings the oracle reports, so the bound leaves room).
  size_t on_own_patch = 0;
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    bool all = true;
    for (uint32_t v : m.triangles[i]) all &= m.vertex_index[v] == m.triangle_patch[i];
    on_own_patch += all;
  }
  EXPECT_GT(double(on_own_patch), 0.7 * double(m.triangles.size()));
}

TEST(Mesher, BadInputGetsClearErrors) {
  auto dom = make_implicit_domain(sphere_f, {{0, 0, 0}, 2.0});
  MeshCriteria c = sphere_criteria(0.1);
  c.facet.size = -1.0;
  EXPECT_THROW(make_mesh(*dom, c), CriteriaError);
  c = sphere_criteria(0.1);
  c.cell.size = std::nan("");
  EXPECT_THROW(make_mesh(*dom, c), CriteriaError);
  c = sphere_criteria(0.1);
  c.facet.angle = 75;
  EXPECT_THROW(make_mesh(*dom, c), CriteriaError);
  c = sphere_criteria(0.1);
  c.facet.angle = 35;
  EXPECT_FALSE(check_criteria(c).empty());  // a warning, not an error
  c = sphere_criteria(0.1);
  c.cell.size = SizingFunction([](const Vec3&, int, int) { return -0.5; });
  EXPECT_THROW(make_mesh(*dom, c), CriteriaError);

  // A function that never goes negative: the domain is empty.
  auto empty =
      make_implicit_domain([](const Vec3& p) { return dot(p, p) + 1.0; }, {{0, 0, 0}, 2.0});
  try {
    make_mesh(*empty, sphere_criteria(0.1));
    ADD_FAILURE() << "no error for an empty domain";
  } catch (const DomainError& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
  // NaN from the function.
  auto nan = make_implicit_domain(
      [](const Vec3& p) { return p.x > 0.3 ? std::nan("") : sphere_f(p); }, {{0, 0, 0}, 2.0});
  EXPECT_THROW(make_mesh(*nan, sphere_criteria(0.1)), DomainError);
}

TEST(Mesher, VariableSizingField) {
  // The manual's "Sizing Field as an Analytical Function": finer near x = 1.
  auto dom = make_implicit_domain(sphere_f, {{0, 0, 0}, 2.0});
  MeshCriteria c = sphere_criteria(0.2);
  c.cell.size =
      SizingFunction([](const Vec3& p, int, int) { return 0.05 + 0.1 * std::fabs(p.x - 1); });
  const Mesh m = make_mesh(*dom, c, no_optimization());
  size_t near = 0, far = 0;
  for (const Vec3& v : m.vertices) (v.x > 0.5 ? near : far) += 1;
  EXPECT_GT(near, far);  // a quarter of the volume holds most vertices
}

}  // namespace
}  // namespace tessa
