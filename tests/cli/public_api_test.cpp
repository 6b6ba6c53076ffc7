// The public API the `tessa` command (and the Python module) builds on, seen
// as they see it: this test links the `tessa` target only, so that nothing
// but include/tessa/ is reachable. Built-in shapes, expressions, and a small
// mesh of each; the robust mode for a triangle soup and the distance to it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tessa/shapes.hpp"
#include "tessa/surface.hpp"
#include "tessa/tessa.hpp"

namespace {

TEST(PublicShapes, ListInTheDocumentedOrder) {
  std::vector<std::string> names;
  for (const tessa::Shape& s : tessa::builtin_shapes()) {
    names.push_back(s.name);
    EXPECT_FALSE(s.description.empty()) << s.name;
    EXPECT_FALSE(s.functions.empty()) << s.name;
    EXPECT_GT(s.sphere.radius, 0) << s.name;
    EXPECT_EQ(tessa::find_shape(s.name), &s) << s.name;
  }
  const std::vector<std::string> documented = {"sphere",       "ellipsoid",      "torus",
                                               "chair",        "tanglecube",     "klein",
                                               "torus_sphere", "nested_spheres", "sphere_pair"};
  EXPECT_EQ(names, documented);
}

TEST(PublicShapes, FindShapeIsExact) {
  EXPECT_EQ(tessa::find_shape("Sphere"), nullptr);
  EXPECT_EQ(tessa::find_shape("sphere "), nullptr);
  EXPECT_EQ(tessa::find_shape(""), nullptr);
  EXPECT_EQ(tessa::find_shape("teapot"), nullptr);
}

TEST(PublicShapes, MakeShapeDomain) {
  const auto sphere = tessa::make_shape_domain(*tessa::find_shape("sphere"), 0.01);
  EXPECT_EQ(sphere->subdomain({0, 0, 0}), 1);
  EXPECT_EQ(sphere->subdomain({0, 1.5, 0}), 0);
  EXPECT_DOUBLE_EQ(sphere->error_bound(), 0.01 * 2.0);  // relative to the radius-2 sphere
  // Sign vectors: nested_spheres lists "--" (the ball) and "+-" (the shell).
  const auto nested = tessa::make_shape_domain(*tessa::find_shape("nested_spheres"));
  EXPECT_EQ(nested->subdomain({0, 0, 0.25}), 1);
  EXPECT_EQ(nested->subdomain({0, 0, 0.75}), 2);
  EXPECT_EQ(nested->subdomain({0, 0, 1.1}), 0);
}

TEST(PublicShapes, MakeShapeDomainErrors) {
  const tessa::Shape& sphere = *tessa::find_shape("sphere");
  for (const double e : {0.0, -1e-3, std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(tessa::make_shape_domain(sphere, e), tessa::DomainError) << e;
  }
  tessa::Shape empty{"empty", "no function", {}, {{0, 0, 0}, 1.0}, {}};
  EXPECT_THROW(tessa::make_shape_domain(empty), tessa::DomainError);
  tessa::Shape bad_signs = *tessa::find_shape("sphere_pair");
  bad_signs.sign_vectors = {"-+-"};
  EXPECT_THROW(tessa::make_shape_domain(bad_signs), tessa::DomainError);
}

TEST(PublicExpressions, ValuesAndErrors) {
  const tessa::ImplicitFunction f = tessa::parse_expression("x^2 + y^2 + z^2 - 1");
  EXPECT_DOUBLE_EQ(f({1, 2, 3}), 13.0);
  EXPECT_DOUBLE_EQ(f({0, 0, 0}), -1.0);
  try {
    tessa::parse_expression("x^2+");
    ADD_FAILURE() << "no InputError";
  } catch (const tessa::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad expression 'x^2+': ", 0), 0u) << e.what();
  }
  EXPECT_THROW(tessa::parse_expression("x, y"), tessa::InputError);
}

TEST(PublicExpressions, SeveralThreads) {
  const tessa::ImplicitFunction f = tessa::parse_expression("x*y - z");
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&f, &wrong, t] {
      for (int i = 0; i < 2000; ++i) {
        const double x = t + 0.5, y = i * 0.25, z = -i;
        if (f({x, y, z}) != x * y - z) ++wrong[t];
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(wrong, std::vector<int>(4, 0));
}

TEST(PublicShapes, MeshesAShapeAndAnExpression) {
  tessa::MeshCriteria c;
  c.facet.angle = 25;
  c.facet.size = 0.3;
  c.facet.distance = 0.03;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = 0.3;
  tessa::MeshOptions o;
  o.optimize = tessa::OptimizeOptions::none();
  const tessa::Mesh from_shape =
      tessa::make_mesh(*tessa::make_shape_domain(*tessa::find_shape("sphere")), c, o);
  EXPECT_GT(from_shape.tetrahedra.size(), 0u);
  // The same sphere written as an expression: the same mesh.
  const auto ball =
      tessa::make_implicit_domain(tessa::parse_expression("x^2 + y^2 + z^2 - 1"), {{0, 0, 0}, 2.0});
  const tessa::Mesh from_text = tessa::make_mesh(*ball, c, o);
  EXPECT_EQ(from_text.vertices, from_shape.vertices);
  EXPECT_EQ(from_text.tetrahedra, from_shape.tetrahedra);
}

TEST(PublicSurfaces, RobustDomainAndDistance) {
  // The octahedron |x| + |y| + |z| <= 1 with one face missing: still a solid.
  tessa::TriangleSurface s;
  s.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (uint32_t x : {0u, 1u}) {
    for (uint32_t y : {2u, 3u}) {
      for (uint32_t z : {4u, 5u}) {
        std::array<uint32_t, 3> t = {x, y, z};
        const tessa::Vec3 a = s.points[x], b = s.points[y], c = s.points[z];
        if (dot(cross(b - a, c - a), a + b + c) < 0) std::swap(t[1], t[2]);
        if (!(x == 0 && y == 2 && z == 4)) s.triangles.push_back(t);
      }
    }
  }
  s.patch.assign(s.triangles.size(), 1);
  tessa::MeshCriteria c;
  c.facet.angle = 25;
  c.facet.size = 0.3;
  c.facet.distance = 0.03;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = 0.3;
  tessa::MeshOptions o;
  o.optimize = tessa::OptimizeOptions::none();
  const tessa::Mesh mesh = tessa::make_mesh(*tessa::make_robust_surface_domain(s), c, o);
  EXPECT_GT(mesh.tetrahedra.size(), 0u);
  const tessa::SurfaceDistance d = tessa::surface_distance(mesh, s);
  // w is 1/2 on the missing face (it covers half the view from there), so
  // the mesh closes the hole in its plane: the face's centre is its inradius,
  // sqrt(2) / (2 sqrt(3)) = 0.408, from the rest. The other way, the input's
  // corners (no features are protected) are cut by about 0.1.
  EXPECT_NEAR(d.mesh_to_surface, 0.408, 0.06);
  EXPECT_LT(d.surface_to_mesh, 0.15);
}

}  // namespace
