// make_robust_surface_domain: meshes of a closed sphere of triangles, of the
// same sphere with a hole (open) and of two overlapping spheres in one soup
// (self-intersecting), each valid with about the solid's volume; the errors
// for surfaces with nothing to take an inside from.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/criteria.hpp"
#include "common/surfaces.hpp"
#include "tessa/tessa.hpp"

namespace tessa {
namespace {

constexpr double kPi = 3.14159265358979323846;

double mesh_volume(const Mesh& m) {
  double v = 0;
  for (const auto& t : m.tetrahedra) {
    const Vec3 a = m.vertices[t[0]];
    const double six = dot(m.vertices[t[1]] - a, cross(m.vertices[t[2]] - a, m.vertices[t[3]] - a));
    EXPECT_GT(six, 0.0);  // positively oriented
    v += six / 6;
  }
  return v;
}

// Meshes the surface's robust domain at a modest size, checked by the
// pipeline's validation, and returns the mesh's volume.
double meshed_volume(const TriangleSurface& s, const char* what) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto domain = make_robust_surface_domain(s);
  MeshOptions options;
  options.validate = true;
  options.optimize = OptimizeOptions::none();
  // A tight facet distance: the mesh's inscribed polyhedron then loses
  // about 1.5% of the volume (0.025 lost 4%).
  MeshCriteria criteria = test::sphere_criteria(0.25);
  criteria.facet.distance = 0.012;
  const Mesh mesh = make_mesh(*domain, criteria, options);
  EXPECT_FALSE(mesh.tetrahedra.empty());
  EXPECT_FALSE(mesh.triangles.empty());
  for (int32_t sub : mesh.tetrahedron_subdomain) EXPECT_EQ(sub, 1);
  const double v = mesh_volume(mesh);
  std::printf("%s: %zu triangles in, %zu vertices, %zu tetrahedra, volume %.4f, %.2f s\n", what,
              s.triangles.size(), mesh.vertices.size(), mesh.tetrahedra.size(), v,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return v;
}

TEST(RobustSurface, ClosedSphere) {
  const TriangleSurface s = test::icosphere(3);
  const double expected = test::enclosed_volume(s);
  EXPECT_NEAR(meshed_volume(s, "closed sphere"), expected, 0.03 * expected);
}

TEST(RobustSurface, SphereWithAHole) {
  // Without the triangles around the north pole (a hole of about 0.3 across)
  // the winding number still says inside, down to about the hole's disk.
  TriangleSurface s = test::icosphere(3);
  const double expected = test::enclosed_volume(s);
  std::vector<std::array<uint32_t, 3>> kept;
  for (const auto& t : s.triangles) {
    const Vec3 c = (s.points[t[0]] + s.points[t[1]] + s.points[t[2]]) / 3.0;
    if (c.z < 0.97) kept.push_back(t);
  }
  ASSERT_LT(kept.size(), s.triangles.size());
  ASSERT_GT(kept.size(), s.triangles.size() - 20);
  s.triangles = kept;
  s.patch.resize(kept.size());
  EXPECT_NEAR(meshed_volume(s, "open sphere"), expected, 0.04 * expected);
}

TEST(RobustSurface, OverlappingSpheres) {
  // Unit spheres at distance 1 in one soup: the union, 2 (4/3 pi) minus the
  // lens pi (4 + 1) (2 - 1)^2 / 12, scaled by the polyhedra's own shortfall.
  TriangleSurface s = test::icosphere(3);
  const TriangleSurface b = test::icosphere(3, 1.0, {1, 0, 0});
  const uint32_t offset = static_cast<uint32_t>(s.points.size());
  s.points.insert(s.points.end(), b.points.begin(), b.points.end());
  for (auto t : b.triangles) s.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  s.patch.assign(s.triangles.size(), 1);
  const double shortfall = test::enclosed_volume(b) / (4.0 / 3.0 * kPi);
  const double expected = shortfall * (8.0 / 3.0 * kPi - 5.0 * kPi / 12.0);
  EXPECT_NEAR(meshed_volume(s, "two overlapping spheres"), expected, 0.03 * expected);
}

std::string input_error(const TriangleSurface& s) {
  try {
    make_robust_surface_domain(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobustSurface, NothingToTakeAnInsideFrom) {
  TriangleSurface s;
  EXPECT_NE(input_error(s).find("no triangles"), std::string::npos) << input_error(s);
  s.points = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
  s.triangles = {{0, 1, 2}};
  s.patch = {1};
  EXPECT_NE(input_error(s).find("collinear"), std::string::npos) << input_error(s);
  s.triangles = {{0, 1, 3}};
  EXPECT_NE(input_error(s), "");  // index out of range, named by the tree
}

// An open sheet encloses nothing: w is +-1/2 beside it and 0 elsewhere.
// Named at once, rather than left to the mesher as an empty domain, while a
// sphere with a small hole still has its solid. (Half a sphere has one too:
// w exceeds 1/2 under its dome.)
TEST(RobustSurface, ASurfaceThatEnclosesNoSolidIsNamed) {
  TriangleSurface sheet;
  sheet.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  sheet.triangles = {{0, 1, 2}, {0, 2, 3}};
  sheet.patch = {1, 1};
  EXPECT_NE(input_error(sheet).find("the surface encloses no solid"), std::string::npos)
      << input_error(sheet);
  const TriangleSurface s = test::icosphere(3);
  TriangleSurface holed = s;
  holed.triangles.resize(holed.triangles.size() - 8);
  holed.patch.resize(holed.triangles.size());
  EXPECT_EQ(input_error(holed), "");
}

}  // namespace
}  // namespace tessa
