// The facet and cell tests of the meshing criteria (see element_criteria.hpp).
#include "mesher/element_criteria.hpp"

#include <algorithm>
#include <cmath>

#include "geometry/constructions.hpp"

namespace tessa::mesher {

namespace {

constexpr double kPi = 3.14159265358979323846;

// True when triangle (a, b, c) has an angle below the bound whose squared
// sine is sin2_bound (bound < 90 degrees), without trigonometry: the angle at
// a vertex with edges u, v is below the bound when u.v > 0 and
// |u x v|^2 < sin^2(bound) |u|^2 |v|^2.
bool has_angle_below(const Vec3& a, const Vec3& b, const Vec3& c, double sin2_bound) {
  const Vec3 p[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    const Vec3 u = p[(i + 1) % 3] - p[i], v = p[(i + 2) % 3] - p[i];
    if (dot(u, v) > 0 && squared_norm(cross(u, v)) < sin2_bound * squared_norm(u) * squared_norm(v))
      return true;
  }
  return false;
}

}  // namespace

FacetTest::FacetTest(const FacetCriteria& criteria, double min_radius)
    : criteria_(criteria), min_radius_(std::max(criteria.min_size, min_radius)) {
  const double s = std::sin(criteria.angle * kPi / 180.0);
  sin2_angle_ = s * s;
}

bool FacetTest::is_bad(const Vec3 corners[3], const double weights[3], const int dimensions[3],
                       const int indices[3], const Vec3& center, int patch,
                       double& priority) const {
  const Vec3 &a = corners[0], &b = corners[1], &c = corners[2];
  const double r2 = geometry::power_radius2(center, a, weights[0]);
  priority = r2;
  const double r = std::sqrt(r2);
  // Below the minimum this also bounds refinement that no point can satisfy
  // (the same-patch topology at a curve where patches meet, which needs the
  // feature protection of its own issue).
  if (r <= min_radius_) return false;
  // Topology first: a facet of the complex must have its vertices on the
  // surface (and on its own patch, when asked).
  for (int i = 0; i < 3; ++i) {
    if (dimensions[i] > 2) return true;
    if (criteria_.topology == FacetTopology::vertices_on_same_surface_patch && dimensions[i] == 2 &&
        indices[i] != patch)
      return true;
  }
  if (criteria_.size.is_set() && r > criteria_.size(center, 2, patch)) return true;
  if (criteria_.angle > 0 && has_angle_below(a, b, c, sin2_angle_)) return true;
  if (criteria_.distance.is_set()) {
    const auto z = geometry::weighted_circumcenter(a, weights[0], b, weights[1], c, weights[2]);
    if (z && squared_distance(*z, center) > std::pow(criteria_.distance(center, 2, patch), 2))
      return true;
  }
  return false;
}

bool CellTest::is_bad(const Vec3 corners[4], double weight0, const Vec3& center, int label,
                      double& priority) const {
  const double r2 = geometry::power_radius2(center, corners[0], weight0);
  priority = r2;
  if (r2 <= criteria_.min_size * criteria_.min_size) return false;
  if (criteria_.size.is_set()) {
    const double s = criteria_.size(center, 3, label);
    if (r2 > s * s) return true;
  }
  if (criteria_.radius_edge_ratio > 0) {
    double lmin2 = INFINITY;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        lmin2 = std::min(lmin2, squared_distance(corners[i], corners[j]));
    const double q = criteria_.radius_edge_ratio;
    if (r2 > q * q * lmin2) return true;
  }
  return false;
}

}  // namespace tessa::mesher
