// The robust mode for bad triangle surfaces (domain layer): the solid where
// the generalized winding number exceeds 1/2, as an implicit domain over the
// tree's hierarchical winding number (include/tessa/surface.hpp).
#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "geometry/predicates.hpp"
#include "geometry/triangle_tree.hpp"
#include "tessa/domain.hpp"
#include "tessa/error.hpp"
#include "tessa/surface.hpp"

namespace tessa {

std::unique_ptr<Domain> make_robust_surface_domain(const TriangleSurface& surface,
                                                   double relative_error) {
  if (surface.triangles.empty()) {
    throw InputError("robust surface domain: the surface has no triangles to take an inside from");
  }
  // The tree checks the indices and coordinates (InputError naming them).
  auto tree = std::make_shared<const geometry::TriangleTree>(surface.points, surface.triangles);
  bool any_area = false;
  Vec3 lo = surface.points[surface.triangles[0][0]], hi = lo;
  for (const auto& t : surface.triangles) {
    const Vec3 &a = surface.points[t[0]], &b = surface.points[t[1]], &c = surface.points[t[2]];
    if (!any_area && !geometry::collinear(a, b, c)) any_area = true;
    for (const Vec3& v : {a, b, c}) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], v[k]);
        hi[k] = std::max(hi[k], v[k]);
      }
    }
  }
  if (!any_area) {
    throw InputError(
        "robust surface domain: every triangle of the surface has collinear corners, no "
        "triangle to take an inside from");
  }
  // Outside the sphere f is about 1/2 anyway (w is small away from the
  // surface); the margin keeps the zero set, and the sampler's grid around
  // it, well inside.
  BoundingSphere sphere;
  sphere.center = 0.5 * (lo + hi);
  sphere.radius = 1.1 * 0.5 * norm(hi - lo);
  return make_implicit_domain(
      [tree](const Vec3& p) { return 0.5 - tree->generalized_winding_number(p); }, sphere,
      relative_error);
}

}  // namespace tessa
