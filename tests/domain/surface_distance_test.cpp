// surface_distance: zero between a surface and itself, the gap between
// concentric spheres, a one-sided difference for a part of a surface, a
// mesh of the robust domain close to its input, and the errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "common/criteria.hpp"
#include "common/surfaces.hpp"
#include "tessa/tessa.hpp"

namespace tessa {
namespace {

// The surface as a Mesh holding only vertices and triangles.
Mesh as_mesh(const TriangleSurface& s) {
  Mesh m;
  m.vertices = s.points;
  m.triangles = s.triangles;
  return m;
}

TEST(SurfaceDistance, ZeroToItself) {
  const TriangleSurface s = test::icosphere(3);
  const SurfaceDistance d = surface_distance(as_mesh(s), s);
  // Zero up to the rounding of the sample points and closest points.
  EXPECT_LT(d.mesh_to_surface, 1e-12);
  EXPECT_LT(d.surface_to_mesh, 1e-12);
  EXPECT_LT(d.mean_mesh_to_surface, 1e-12);
  EXPECT_LT(d.hausdorff(), 1e-12);
}

TEST(SurfaceDistance, ConcentricSpheres) {
  // Radii 1 and 1.1: about 0.1 both ways (the inscribed polyhedra differ
  // from the spheres by their sagitta, 1e-3 here, scaled alike).
  const TriangleSurface inner = test::icosphere(4), outer = test::icosphere(4, 1.1);
  const SurfaceDistance d = surface_distance(as_mesh(inner), outer);
  EXPECT_NEAR(d.mesh_to_surface, 0.1, 3e-3);
  EXPECT_NEAR(d.surface_to_mesh, 0.1, 3e-3);
  EXPECT_NEAR(d.mean_mesh_to_surface, 0.1, 3e-3);
  EXPECT_NEAR(d.hausdorff(), 0.1, 3e-3);
}

TEST(SurfaceDistance, OneSided) {
  // The northern half of a sphere lies on the whole one, not conversely.
  const TriangleSurface s = test::icosphere(3);
  TriangleSurface half = s;
  half.triangles.clear();
  for (const auto& t : s.triangles) {
    if (s.points[t[0]].z > 0 && s.points[t[1]].z > 0 && s.points[t[2]].z > 0) {
      half.triangles.push_back(t);
    }
  }
  const SurfaceDistance d = surface_distance(as_mesh(half), s);
  EXPECT_LT(d.mesh_to_surface, 1e-12);
  EXPECT_GT(d.surface_to_mesh, 1.0);  // the south pole is far from the half
  EXPECT_EQ(d.hausdorff(), d.surface_to_mesh);
}

TEST(SurfaceDistance, MeshOfTheRobustDomainIsClose) {
  const TriangleSurface s = test::icosphere(3);
  MeshOptions options;
  options.optimize = OptimizeOptions::none();
  const Mesh mesh = make_mesh(*make_robust_surface_domain(s), test::sphere_criteria(0.3), options);
  const SurfaceDistance d = surface_distance(mesh, s);
  std::printf("mesh of %zu vertices: mesh to surface %.4f (mean %.4f), surface to mesh %.4f\n",
              mesh.vertices.size(), d.mesh_to_surface, d.mean_mesh_to_surface, d.surface_to_mesh);
  // Facet distance 0.03: the mesh's facets stay about that close.
  EXPECT_LT(d.mesh_to_surface, 0.05);
  EXPECT_LT(d.mean_mesh_to_surface, 0.02);
  EXPECT_LT(d.surface_to_mesh, 0.1);
  EXPECT_GT(d.hausdorff(), 0.0);
}

TEST(SurfaceDistance, Errors) {
  const TriangleSurface s = test::icosphere(1);
  auto message = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message([&] { surface_distance(Mesh{}, s); }).find("mesh has no triangles"),
            std::string::npos);
  EXPECT_NE(message([&] {
              surface_distance(as_mesh(s), TriangleSurface{});
            }).find("surface has no triangles"),
            std::string::npos);
  EXPECT_NE(message([&] { surface_distance(as_mesh(s), s, 0); }).find("samples_per_triangle"),
            std::string::npos);
}

}  // namespace
}  // namespace tessa
