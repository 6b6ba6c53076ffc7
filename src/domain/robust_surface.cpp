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
  // A surface that encloses nothing (an open sheet, a patch, a surface whose
  // holes are most of it) has w below 1/2 everywhere: say so here, rather
  // than leave the mesher to find an empty domain. Sampled at the centres of
  // a 32^3 grid over the box (and the triangles' centroids pushed a little
  // along their normals, where a thin solid shows), so a solid thinner than
  // both can still be missed; the mesher then reports the empty domain.
  // Beside an open sheet w tends to +-1/2, and the hierarchical sum is off by
  // a few thousandths: a solid must show more than that.
  constexpr double kNoSolid = 0.52;
  double w_max = 0;
  // Over the box grown by 5% of its diagonal, so that no sample lies in a
  // flat surface's plane (where w jumps).
  const Vec3 grow = 0.05 * norm(hi - lo) * Vec3{1, 1, 1};
  const Vec3 base = lo - grow;
  const Vec3 size = hi - lo + 2 * grow;
  for (int i = 0; i < 32 && w_max <= kNoSolid; ++i)
    for (int j = 0; j < 32 && w_max <= kNoSolid; ++j)
      for (int k = 0; k < 32 && w_max <= kNoSolid; ++k) {
        const Vec3 p =
            base + Vec3{size.x * (i + 0.5) / 32, size.y * (j + 0.5) / 32, size.z * (k + 0.5) / 32};
        w_max = std::max(w_max, tree->generalized_winding_number(p));
      }
  const double reach = 1e-3 * norm(size);
  for (size_t t = 0; t < surface.triangles.size() && w_max <= kNoSolid;
       t += 1 + surface.triangles.size() / 4096) {
    const Vec3 &a = surface.points[surface.triangles[t][0]],
               &b = surface.points[surface.triangles[t][1]],
               &c = surface.points[surface.triangles[t][2]];
    const Vec3 n = cross(b - a, c - a);
    const double len = norm(n);
    if (!(len > 0)) continue;
    const Vec3 m = (1.0 / 3.0) * (a + b + c);
    for (double side : {-1.0, 1.0})
      w_max = std::max(w_max, (tree->generalized_winding_number(m + (side * reach / len) * n)));
  }
  if (w_max <= kNoSolid)
    throw InputError(
        "robust surface domain: the surface encloses no solid: its generalized winding number "
        "stays at or below 1/2 (largest found " +
        std::to_string(w_max).substr(0, 5) +
        "), as for an open sheet or a surface with holes larger than its closed part; "
        "--surface-only remeshes it as a surface");
  return make_implicit_domain(
      [tree](const Vec3& p) { return 0.5 - tree->generalized_winding_number(p); }, sphere,
      relative_error);
}

}  // namespace tessa
