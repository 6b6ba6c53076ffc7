// Code shared by every domain model (domain layer): the default answers of the
// oracle interface. The ray query clips the ray to the domain's box and asks
// the segment query; projection searches along the normal; no features.
#include <algorithm>
#include <limits>
#include <string>

#include "tessa/domain.hpp"
#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa {

std::optional<SurfacePoint> Domain::intersect_ray(const Vec3& origin, const Vec3& direction) const {
  if (!is_finite(origin) || !is_finite(direction)) {
    throw DomainError("ray query with a non-finite origin " + util::format_point(origin) +
                      " or direction " + util::format_point(direction));
  }
  if (direction == Vec3{}) return std::nullopt;  // a ray of zero direction crosses nothing
  // Slab clipping: the ray's parameter range inside each pair of box planes.
  const Bbox box = bbox();
  double t_enter = 0.0;
  double t_exit = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    const double o = origin[axis], d = direction[axis];
    if (d == 0.0) {
      if (o < box.min[axis] || o > box.max[axis]) return std::nullopt;
      continue;
    }
    double t0 = (box.min[axis] - o) / d;
    double t1 = (box.max[axis] - o) / d;
    if (t0 > t1) std::swap(t0, t1);
    t_enter = std::max(t_enter, t0);
    t_exit = std::min(t_exit, t1);
  }
  if (t_enter > t_exit) return std::nullopt;
  return intersect(origin + t_enter * direction, origin + t_exit * direction);
}

std::optional<Vec3> Domain::project(const Vec3& p, int patch, const Vec3& normal,
                                    double reach) const {
  if (normal == Vec3{} || !(reach > 0)) return std::nullopt;
  const auto s = intersect(p - reach * normal, p + reach * normal);
  if (!s || s->patch != patch) return std::nullopt;
  return s->point;
}

const Features& Domain::features() const {
  static const Features none;
  return none;
}

}  // namespace tessa
