// The two-sided distance between a mesh's surface triangles and an input
// triangle surface (domain layer; include/tessa/surface.hpp): fixed samples on
// each side against the closest points of a TriangleTree of the other.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/triangle_tree.hpp"
#include "tessa/error.hpp"
#include "tessa/mesh.hpp"
#include "tessa/surface.hpp"

namespace tessa {
namespace {

using Triangles = std::vector<std::array<uint32_t, 3>>;

struct OneSide {
  double max = 0, mean = 0;
};

// Sample i of a triangle in barycentric (u, v) for the corners b and c: the
// centroid first, then the additive recurrence of the plastic number's
// powers (Roberts' R2 sequence, evenly spread in the unit square), folded
// into the triangle. Fixed, so the distances are deterministic.
std::array<double, 2> sample(int i) {
  if (i == 0) return {1.0 / 3.0, 1.0 / 3.0};
  const double a1 = 0.7548776662466927, a2 = 0.5698402909980532;
  double u = 0.5 + i * a1, v = 0.5 + i * a2;
  u -= std::floor(u);
  v -= std::floor(v);
  if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
  return {u, v};
}

// Distances from the samples of (points, triangles) to `other`: the largest
// over every corner and inner sample, the area-weighted mean of the inner
// samples (the plain mean when every triangle is flat).
OneSide one_side(const std::vector<Vec3>& points, const Triangles& triangles,
                 const geometry::TriangleTree& other, int samples) {
  OneSide r;
  auto distance = [&](const Vec3& p) {
    return std::sqrt(other.closest_point(p)->squared_distance);
  };
  std::vector<char> seen(points.size(), 0);
  double weighted = 0, area = 0, plain = 0;
  for (const auto& t : triangles) {
    const Vec3 &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    for (uint32_t v : t) {
      if (seen[v]) continue;
      seen[v] = 1;
      r.max = std::max(r.max, distance(points[v]));
    }
    double sum = 0;
    for (int i = 0; i < samples; ++i) {
      const auto [u, v] = sample(i);
      const double d = distance(a + u * (b - a) + v * (c - a));
      r.max = std::max(r.max, d);
      sum += d;
    }
    const double ta = 0.5 * norm(cross(b - a, c - a));
    weighted += ta * sum / samples;
    area += ta;
    plain += sum / samples;
  }
  r.mean = area > 0 ? weighted / area : plain / static_cast<double>(triangles.size());
  return r;
}

}  // namespace

SurfaceDistance surface_distance(const Mesh& mesh, const TriangleSurface& surface,
                                 int samples_per_triangle) {
  if (samples_per_triangle < 1) {
    throw InputError("surface distance: samples_per_triangle is " +
                     std::to_string(samples_per_triangle) + ", not at least 1");
  }
  if (mesh.triangles.empty()) throw InputError("surface distance: the mesh has no triangles");
  if (surface.triangles.empty()) {
    throw InputError("surface distance: the surface has no triangles");
  }
  // The trees check the indices (InputError naming the triangle).
  const geometry::TriangleTree mesh_tree(mesh.vertices, mesh.triangles);
  const geometry::TriangleTree surface_tree(surface.points, surface.triangles);
  const OneSide from_mesh =
      one_side(mesh.vertices, mesh.triangles, surface_tree, samples_per_triangle);
  const OneSide from_surface =
      one_side(surface.points, surface.triangles, mesh_tree, samples_per_triangle);
  SurfaceDistance d;
  d.mesh_to_surface = from_mesh.max;
  d.surface_to_mesh = from_surface.max;
  d.mean_mesh_to_surface = from_mesh.mean;
  return d;
}

}  // namespace tessa
