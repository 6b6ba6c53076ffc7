// The checks of criteria and options (see checks.hpp), and the public
// check_criteria / check_run built on them.
#include "pipeline/checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "tessa/error.hpp"
#include "tessa/tessa.hpp"
#include "util/format.hpp"

namespace tessa::pipeline {

namespace {

[[noreturn]] void fail(const std::string& field, const std::string& condition,
                       const std::string& value) {
  throw CriteriaError(field, "must be " + condition + ", not " + value);
}

// A constant must be a positive number; a table's values (and its fallback)
// positive, +infinity allowed (no bound for those indices).
void positive_size(const Sizing& s, const std::string& field) {
  if (s.is_constant() && !(s.constant() > 0 && std::isfinite(s.constant())))
    fail(field, "a positive number", util::format_number(s.constant()));
  for (double v : s.known_values())
    if (!(v > 0)) fail(field, "positive for every index", util::format_number(v));
}

void non_negative(double v, const std::string& field) {
  if (!(v >= 0) || std::isinf(v)) fail(field, "a finite number >= 0", util::format_number(v));
}

void seconds(double v, const std::string& field) {
  if (!(v >= 0) || std::isinf(v))
    fail(field, "a finite number of seconds >= 0", util::format_number(v));
}

void sliver_bound(double v, const std::string& field) {
  if (!(v >= 0 && v < 90)) fail(field, "in [0, 90) degrees", util::format_number(v));
}

// The patch of the crossing nearest p along the six axis directions, the
// shortest reach first (a point on a small component sees its own surface
// before a segment spans the component and, ends alike, sees none); 0 for
// none within the longest reach.
int nearest_patch(const Domain& domain, const Vec3& p) {
  const Bbox box = domain.bbox();
  const double diagonal = norm(box.max - box.min);
  const double longest =
      std::max({domain.sampling_resolution(), 16 * domain.error_bound(), 1e-3 * diagonal});
  for (double reach = longest / 256; reach <= longest * 1.001; reach *= 4) {
    int patch = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int axis = 0; axis < 3; ++axis) {
      for (const double side : {-1.0, 1.0}) {
        Vec3 q = p;
        q[axis] += side * reach;
        const auto hit = domain.intersect(p, q);
        if (hit && squared_distance(hit->point, p) < best) {
          best = squared_distance(hit->point, p);
          patch = hit->patch;
        }
      }
    }
    if (patch > 0) return patch;
  }
  return 0;
}

}  // namespace

std::vector<InitialPoint> check_initial_points(const MeshOptions& o, const Domain& domain,
                                               bool refining) {
  if (o.initial_points.empty()) return {};
  if (refining)
    throw CriteriaError("initial_points",
                        "has no effect on refine_mesh: it continues from the mesh's vertices "
                        "(give them to make_mesh)");
  const Bbox box = domain.bbox();
  std::vector<InitialPoint> out = o.initial_points;
  for (size_t i = 0; i < out.size(); ++i) {
    InitialPoint& ip = out[i];
    const auto bad = [&](const std::string& what) {
      throw CriteriaError("initial_points", "point " + std::to_string(i) + " at " +
                                                util::format_point(ip.point) + ": " + what);
    };
    const Vec3 p = ip.point;
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
      bad("its coordinates must be finite");
    for (int k = 0; k < 3; ++k)
      if (p[k] < box.min[k] || p[k] > box.max[k])
        bad("it is outside the domain's bounding box " + util::format_point(box.min) + " - " +
            util::format_point(box.max));
    if (ip.dimension < 0 || ip.dimension > 3)
      bad("dimension " + std::to_string(ip.dimension) + " is not 0, 1, 2 or 3");
    if (ip.index < 0) bad("index " + std::to_string(ip.index) + " is negative");
    if (ip.dimension < 2) {
      if (domain.features().empty())
        bad("dimension " + std::to_string(ip.dimension) + " (a " +
            (ip.dimension == 0 ? "corner" : "curve point") +
            ") needs sharp features, and the domain has none");
      // Features are refused by the protect stage until the features issue:
      // the curve or corner index is not checked against them before that.
      bad("dimension " + std::to_string(ip.dimension) +
          " needs the protection of sharp features, which is not built yet");
    }
    if (ip.dimension == 3) {
      const int label = domain.subdomain(p);
      if (label == 0) bad("a volume point (dimension 3) must be inside the domain");
      if (ip.index != 0 && ip.index != label)
        bad("index " + std::to_string(ip.index) + " is not the subdomain there (" +
            std::to_string(label) + ")");
      ip.index = label;
      continue;
    }
    if (ip.index == 0) {
      ip.index = nearest_patch(domain, p);
      if (ip.index == 0)
        bad("no surface of the domain is near it to take the patch from (give the index)");
    } else if (domain.patch_sides(ip.index) == std::pair{0, 0}) {
      bad("index " + std::to_string(ip.index) + " is no surface patch of the domain");
    }
  }
  return out;
}

std::vector<std::string> check_criteria(const MeshCriteria& c) {
  std::vector<std::string> warnings;
  positive_size(c.facet.size, "facet_size");
  positive_size(c.facet.distance, "facet_distance");
  positive_size(c.cell.size, "cell_size");
  positive_size(c.edge.size, "edge_size");
  non_negative(c.facet.angle, "facet_angle");
  non_negative(c.cell.radius_edge_ratio, "cell_radius_edge_ratio");
  non_negative(c.facet.min_size, "facet_min_size");
  non_negative(c.cell.min_size, "cell_min_size");
  non_negative(c.edge.min_size, "edge_min_size");
  if (c.facet.angle >= 60)
    fail("facet_angle", "below 60 degrees (a triangle's smallest angle is at most 60)",
         util::format_number(c.facet.angle));
  if (c.facet.angle > 30)
    warnings.push_back("facet_angle " + util::format_number(c.facet.angle) +
                       " is over 30 degrees: refinement may not terminate (it stops with "
                       "not_converging once divergence_budget runs out)");
  if (c.cell.radius_edge_ratio > 0 && c.cell.radius_edge_ratio < 2)
    warnings.push_back("cell_radius_edge_ratio " + util::format_number(c.cell.radius_edge_ratio) +
                       " is under 2: refinement may not terminate (it stops with "
                       "not_converging once divergence_budget runs out)");
  if (!c.facet.size.is_set() && !c.facet.distance.is_set() && c.facet.angle == 0 &&
      !c.cell.size.is_set() && c.cell.radius_edge_ratio == 0)
    warnings.push_back("no criterion is set: the mesh will be as coarse as the initial points");
  return warnings;
}

void check_criteria_for(const MeshCriteria& c, const Domain& domain) {
  if (!domain.features().empty()) return;
  if (c.edge.size.is_set())
    throw CriteriaError("edge_size",
                        "has no effect: the domain has no sharp features (corners or curves) to "
                        "protect");
  if (c.edge.min_size > 0)
    throw CriteriaError("edge_min_size",
                        "has no effect: the domain has no sharp features (corners or curves) to "
                        "protect");
}

void check_smoother(const SmootherOptions& o, const std::string& name) {
  seconds(o.time_limit, name + ".time_limit");
  if (o.max_iteration_number < 0)
    fail(name + ".max_iteration_number", "an integer >= 0", std::to_string(o.max_iteration_number));
  if (!(o.convergence > 0 && o.convergence < 1))
    fail(name + ".convergence", "in (0, 1)", util::format_number(o.convergence));
  if (!(o.freeze_bound >= 0 && o.freeze_bound < 1))
    fail(name + ".freeze_bound", "in [0, 1)", util::format_number(o.freeze_bound));
}

void check_perturber(const PerturberOptions& o) {
  seconds(o.time_limit, "perturb.time_limit");
  sliver_bound(o.sliver_bound, "perturb.sliver_bound");
}

void check_exuder(const ExuderOptions& o) {
  seconds(o.time_limit, "exude.time_limit");
  sliver_bound(o.sliver_bound, "exude.sliver_bound");
}

void check_optimize(const OptimizeOptions& o) {
  if (o.odt.enabled) check_smoother(o.odt, "odt");
  if (o.lloyd.enabled) check_smoother(o.lloyd, "lloyd");
  if (o.perturb.enabled) check_perturber(o.perturb);
  if (o.exude.enabled) check_exuder(o.exude);
}

void check_options(const MeshOptions& o) {
  seconds(o.time_limit, "time_limit");
  non_negative(o.divergence_budget, "divergence_budget");
  check_optimize(o.optimize);
}

}  // namespace tessa::pipeline

namespace tessa {

std::vector<std::string> check_criteria(const MeshCriteria& criteria) {
  return pipeline::check_criteria(criteria);
}

std::vector<std::string> check_run(const Domain& domain, const MeshCriteria& criteria,
                                   const MeshOptions& options) {
  auto warnings = pipeline::check_criteria(criteria);
  pipeline::check_criteria_for(criteria, domain);
  pipeline::check_options(options);
  pipeline::check_initial_points(options, domain, /*refining=*/false);
  return warnings;
}

void check_optimize_options(const OptimizeOptions& options) {
  pipeline::check_optimize(options);
}

MeshCriteria default_criteria(const Domain& domain) {
  const Bbox box = domain.bbox();
  const Vec3 side = box.max - box.min;
  const double r = 0.5 * std::max({side.x, side.y, side.z});
  MeshCriteria c;
  c.facet.angle = 30;
  c.facet.size = r / 20;
  c.facet.distance = r / 200;
  c.cell.radius_edge_ratio = 2;
  c.cell.size = r / 20;
  return c;
}

}  // namespace tessa
