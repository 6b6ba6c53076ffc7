// The labeled domain (domain layer): labels, bisection, patch numbering,
// initial points (by the boundary sampler, on a grid over the sphere's box)
// and the make_*_domain factories of include/tessa/domain.hpp, which all build
// a LabeledDomain.
#include "domain/labeled_domain.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "domain/boundary_sampler.hpp"
#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa::domain {

using util::format_number;
using util::format_point;

namespace {

constexpr int kBaseResolution = 64;
constexpr int kFineResolution = 128;
constexpr int kMaxResolution = 256;
static_assert(kMaxResolution + 1 <= kMaxSamplingCells);  // the shifted grid has one more cell

void check_sphere(const BoundingSphere& sphere, double relative_error) {
  if (!is_finite(sphere.center)) {
    throw DomainError("bounding sphere centre " + format_point(sphere.center) + " is not finite");
  }
  if (!(sphere.radius > 0.0) || !std::isfinite(sphere.radius)) {
    throw DomainError("bounding sphere radius " + format_number(sphere.radius) +
                      " must be positive and finite");
  }
  if (!(relative_error > 0.0) || !std::isfinite(relative_error * sphere.radius)) {
    throw DomainError("relative error " + format_number(relative_error) +
                      " must be positive and finite");
  }
}

}  // namespace

int patch_index(int a, int b) {
  if (a == b || a < 0 || b < 0 || a > kMaxLabel || b > kMaxLabel) return 0;
  const std::int64_t lo = std::min(a, b), hi = std::max(a, b);
  return static_cast<int>(hi * (hi - 1) / 2 + lo + 1);
}

std::pair<int, int> patch_labels(int patch) {
  if (patch < 1 || patch > patch_index(kMaxLabel - 1, kMaxLabel)) return {0, 0};
  const std::int64_t t = patch - 1;
  // hi is the largest integer with hi*(hi-1)/2 <= t; the square root gives it
  // up to rounding, which the two loops correct.
  auto hi = static_cast<std::int64_t>((1.0 + std::sqrt(1.0 + 8.0 * double(t))) / 2.0);
  while (hi * (hi - 1) / 2 > t) --hi;
  while ((hi + 1) * hi / 2 <= t) ++hi;
  return {static_cast<int>(t - hi * (hi - 1) / 2), static_cast<int>(hi)};
}

LabeledDomain::LabeledDomain(LabelingFunction label, BoundingSphere sphere, double relative_error,
                             int max_label)
    : label_(std::move(label)), sphere_(sphere), error_bound_(0.0), max_label_(max_label) {
  if (!label_) throw DomainError("the labeling function is empty");
  check_sphere(sphere_, relative_error);
  if (max_label < 1 || max_label > kMaxLabel) {
    throw DomainError("largest label " + std::to_string(max_label) + " is not in 1.." +
                      std::to_string(kMaxLabel));
  }
  error_bound_ = relative_error * sphere_.radius;
}

Bbox LabeledDomain::bbox() const {
  const Vec3 r{sphere_.radius, sphere_.radius, sphere_.radius};
  return {sphere_.center - r, sphere_.center + r};
}

namespace {

double checked_value(const ImplicitFunction& f, const Vec3& p, int index, int count) {
  const double value = f(p);
  if (std::isnan(value)) {
    std::string which = "implicit function";
    if (count > 1) which += " " + std::to_string(index + 1) + " of " + std::to_string(count);
    throw DomainError(which + " returned NaN at " + format_point(p));
  }
  return value;
}

}  // namespace

LabeledDomain::LabeledDomain(FunctionLabels functions, BoundingSphere sphere, double relative_error,
                             int max_label)
    : LabeledDomain(LabelingFunction([](const Vec3&) { return 0; }), sphere, relative_error,
                    max_label) {
  if (functions.functions.empty() || functions.functions.size() > 64)
    throw DomainError("a function domain takes 1 to 64 functions, not " +
                      std::to_string(functions.functions.size()));
  for (std::size_t i = 0; i < functions.functions.size(); ++i)
    if (!functions.functions[i])
      throw DomainError("implicit function " + std::to_string(i + 1) + " is empty");
  if (!functions.label) throw DomainError("the labeling of the sign vectors is empty");
  functions_ = std::move(functions);
}

int LabeledDomain::checked(int label, const Vec3& p) const {
  if (label < 0 || label > max_label_) {
    throw DomainError("label " + std::to_string(label) + " at " + format_point(p) +
                      " is not in 0.." + std::to_string(max_label_));
  }
  return label;
}

int LabeledDomain::label_and_values(const Vec3& p, double* values, std::uint64_t& mask) const {
  mask = 0;
  const int count = static_cast<int>(functions_.functions.size());
  for (int i = 0; i < count; ++i) {
    values[i] = checked_value(functions_.functions[i], p, i, count);
    if (values[i] < 0.0) mask |= std::uint64_t{1} << i;
  }
  if (functions_.mask_is_label) return static_cast<int>(mask);
  return checked(functions_.label(mask), p);
}

int LabeledDomain::subdomain(const Vec3& p) const {
  if (std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z)) {
    throw DomainError("subdomain query at a NaN point " + format_point(p));
  }
  if (!(squared_distance(p, sphere_.center) <= sphere_.radius * sphere_.radius)) return 0;
  if (!functions_.label) return checked(label_(p), p);
  const auto& fs = functions_.functions;
  const int count = static_cast<int>(fs.size());
  std::uint64_t mask = 0;
  for (int i = 0; i < count; ++i)
    if (checked_value(fs[i], p, i, count) < 0.0) mask |= std::uint64_t{1} << i;
  if (functions_.mask_is_label) return static_cast<int>(mask);  // below 2^16 by construction
  return checked(functions_.label(mask), p);
}

std::optional<SurfacePoint> LabeledDomain::intersect(const Vec3& a, const Vec3& b) const {
  if (!is_finite(a) || !is_finite(b)) {
    throw DomainError("segment query with a non-finite endpoint " + format_point(a) + " - " +
                      format_point(b));
  }
  const double bound2 = error_bound_ * error_bound_;
  if (!functions_.label) {
    const int label_a = subdomain(a);
    int label_b = subdomain(b);
    if (label_a == label_b) return std::nullopt;
    // Invariant: label(p) == label_a != label(q) == label_b.
    Vec3 p = a, q = b;
    while (squared_distance(p, q) >= bound2) {
      const Vec3 m = 0.5 * (p + q);
      if (m == p || m == q) break;  // no double strictly between: as short as it gets
      const int label_m = subdomain(m);
      if (label_m == label_a) {
        p = m;
      } else {
        q = m;
        label_b = label_m;
      }
    }
    return SurfacePoint{0.5 * (p + q), patch_index(label_a, label_b)};
  }

  // An end of the bracket: its parameter on [a, b], label, sign mask and
  // function values (`inside` false beyond the sphere, where there are none).
  struct End {
    double t;
    int label;
    bool inside;
    std::uint64_t mask;
    double values[64];
  };
  const double r2 = sphere_.radius * sphere_.radius;
  const bool one_function = functions_.functions.size() == 1 && functions_.mask_is_label;
  auto evaluate = [&](End& e, double t) {
    const Vec3 x = t == 1.0 ? b : a + t * (b - a);
    e.t = t;
    e.inside = squared_distance(x, sphere_.center) <= r2;
    e.mask = 0;
    if (!e.inside) {
      e.label = 0;
    } else if (one_function) {  // the implicit domain: label 1 inside
      e.values[0] = checked_value(functions_.functions[0], x, 0, 1);
      e.mask = e.values[0] < 0.0 ? 1 : 0;
      e.label = static_cast<int>(e.mask);
    } else {
      e.label = label_and_values(x, e.values, e.mask);
    }
  };
  // ends[0] = p (label_a), ends[1] = q; evaluations go to *spare, which then
  // swaps with the end it replaces.
  End storage[3];
  End* ends[2] = {&storage[0], &storage[1]};
  End* spare = &storage[2];
  evaluate(*ends[0], 0.0);
  evaluate(*ends[1], 1.0);
  const int label_a = ends[0]->label;
  if (label_a == ends[1]->label) return std::nullopt;
  const double length = std::sqrt(squared_distance(a, b));
  // The cut stays this far (as a parameter) from both ends: half a bound.
  const double margin = length > 0 ? 0.5 * error_bound_ / length : 0.5;
  double scale[2] = {1.0, 1.0};  // the factors of the two ends' values
  int last_kept = -1;
  int function = -1;  // the function the factors belong to
  // Widths of the last three brackets: a bracket not at most half as wide as
  // the one three steps before is halved instead (false position can creep),
  // so that at most about four times as many steps as bisection's are taken.
  double before[3] = {2.0, 2.0, 2.0};
  while ((ends[1]->t - ends[0]->t) * length >= error_bound_) {
    const double tp = ends[0]->t, tq = ends[1]->t;
    double s = 0.5;
    const std::uint64_t differ = ends[0]->mask ^ ends[1]->mask;
    const bool creeping = tq - tp > 0.5 * before[0];
    before[0] = before[1];
    before[1] = before[2];
    before[2] = tq - tp;
    if (!creeping && ends[0]->inside && ends[1]->inside && differ) {
      const int j = std::countr_zero(differ);
      if (j != function) {
        function = j;
        scale[0] = scale[1] = 1.0;
      }
      const double fp = scale[0] * ends[0]->values[j], fq = scale[1] * ends[1]->values[j];
      s = fp / (fp - fq);  // opposite signs (one may be 0): in [0, 1]
      if (!(s >= 0.0 && s <= 1.0)) s = 0.5;
    }
    const double width = tq - tp;
    const double m = std::min(0.5, margin / width);
    s = std::clamp(s, m, 1.0 - m);
    const double tm = tp + s * width;
    if (!(tm > tp && tm < tq)) break;  // no double strictly between: as short as it gets
    End& e = *spare;
    evaluate(e, tm);
    const int side = e.label == label_a ? 0 : 1;
    // The other end is kept: from the second time in a row its value is
    // scaled down (Anderson and Bjorck's factor 1 - f(new) / f(replaced),
    // or a half when that is not positive or there are no values).
    const int kept = 1 - side;
    if (kept == last_kept) {
      double factor = 0.5;
      if (function >= 0 && e.inside && ends[side]->inside && ends[side]->values[function] != 0.0) {
        const double g = 1.0 - e.values[function] / ends[side]->values[function];
        if (g > 0.0) factor = g;
      }
      scale[kept] *= factor;
    }
    last_kept = kept;
    std::swap(ends[side], spare);
    scale[side] = 1.0;
  }
  const Vec3 p = ends[0]->t == 1.0 ? b : a + ends[0]->t * (b - a);
  const Vec3 q = ends[1]->t == 1.0 ? b : a + ends[1]->t * (b - a);
  return SurfacePoint{0.5 * (p + q), patch_index(label_a, ends[1]->label)};
}

std::pair<int, int> LabeledDomain::patch_sides(int patch) const {
  const std::pair<int, int> sides = patch_labels(patch);
  if (sides.second > max_label_) return {0, 0};
  return sides;
}

std::vector<SurfacePoint> LabeledDomain::initial_points(int n, uint64_t seed) const {
  std::vector<SurfacePoint> points = sample_boundary(n, kBaseResolution, seed);
  // Resample when the grid is too coarse for n (a few points lost to the
  // duplicate filter do not count) or saw no boundary at all.
  const auto found = static_cast<long long>(points.size());
  if (points.empty() || 8 * found < 7 * static_cast<long long>(n)) {
    points = sample_boundary(n, kFineResolution, seed);
  }
  return points;
}

double LabeledDomain::sampling_resolution() const {
  return 2.0 * sphere_.radius / kFineResolution;
}

namespace {

// splitmix64 (Steele, Lea and Flood 2014): a well-mixed 64-bit value from any
// seed, consecutive seeds included.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

Vec3 LabeledDomain::grid_offset(uint64_t seed) {
  // Three 21-bit fractions in [0, 1), taken relative to those of seed 1 so
  // that the default seed keeps the unshifted grid (and the meshes made
  // before the seed moved the grid).
  const std::uint64_t h = mix(seed), h1 = mix(1);
  const auto fraction = [&](int i) {
    const std::uint64_t bits = ((h >> (21 * i)) - (h1 >> (21 * i))) & 0x1FFFFF;
    return double(bits) * 0x1p-21;
  };
  return {fraction(0), fraction(1), fraction(2)};
}

SamplingGrid LabeledDomain::sampling_grid(int resolution, uint64_t seed) const {
  if (resolution < 2 || resolution > kMaxResolution) {
    throw DomainError("sampling resolution " + std::to_string(resolution) + " is not in 2.." +
                      std::to_string(kMaxResolution));
  }
  const double spacing = 2.0 * sphere_.radius / resolution;
  const Vec3 offset = grid_offset(seed);
  if (offset == Vec3{0, 0, 0}) {
    return {bbox().min, {spacing, spacing, spacing}, {resolution, resolution, resolution}};
  }
  // Shifted back by the seed's fraction of a cell and one cell longer, so
  // that the grid still covers the box.
  return {bbox().min - spacing * offset,
          {spacing, spacing, spacing},
          {resolution + 1, resolution + 1, resolution + 1}};
}

std::vector<SurfacePoint> LabeledDomain::sample_boundary(int n, int resolution,
                                                         uint64_t seed) const {
  const SamplingGrid grid = sampling_grid(resolution, seed);
  const BoundaryQueries queries{[this](const Vec3& a, const Vec3& b) { return intersect(a, b); },
                                patch_index, error_bound_};
  return sample_grid_boundary(
      grid, [this](const Vec3& p) { return subdomain(p); }, queries, n);
}

// ---------------------------------------------------------------------------
// The factories of include/tessa/domain.hpp.

}  // namespace tessa::domain

namespace tessa {

std::unique_ptr<Domain> make_implicit_domain(ImplicitFunction f, BoundingSphere sphere,
                                             double relative_error) {
  if (!f) throw DomainError("the implicit function is empty");
  domain::FunctionLabels labels;
  labels.functions.push_back(std::move(f));
  labels.label = [](std::uint64_t mask) { return static_cast<int>(mask); };
  labels.mask_is_label = true;
  return std::make_unique<domain::LabeledDomain>(std::move(labels), sphere, relative_error, 1);
}

std::unique_ptr<Domain> make_multi_domain(std::vector<ImplicitFunction> functions,
                                          BoundingSphere sphere,
                                          std::vector<std::string> sign_vectors,
                                          double relative_error) {
  const std::size_t count = functions.size();
  if (count == 0) throw DomainError("a multi-domain needs at least one implicit function");
  for (std::size_t i = 0; i < count; ++i) {
    if (!functions[i])
      throw DomainError("implicit function " + std::to_string(i + 1) + " is empty");
  }

  if (sign_vectors.empty()) {
    if (count > 16) {
      throw DomainError(
          "a multi-domain without a sign vector list takes at most 16 functions, not " +
          std::to_string(count));
    }
    const int max_label = static_cast<int>((std::uint64_t{1} << count) - 1);
    domain::FunctionLabels labels{std::move(functions),
                                  [](std::uint64_t mask) { return static_cast<int>(mask); }, true};
    return std::make_unique<domain::LabeledDomain>(std::move(labels), sphere, relative_error,
                                                   max_label);
  }

  if (count > 64) {
    throw DomainError("a multi-domain takes at most 64 functions, not " + std::to_string(count));
  }
  if (sign_vectors.size() > static_cast<std::size_t>(domain::kMaxLabel)) {
    throw DomainError("a multi-domain takes at most " + std::to_string(domain::kMaxLabel) +
                      " sign vectors, not " + std::to_string(sign_vectors.size()));
  }
  // Sorted (mask, label) pairs, looked up by binary search.
  std::vector<std::pair<std::uint64_t, int>> table;
  for (std::size_t s = 0; s < sign_vectors.size(); ++s) {
    const std::string& v = sign_vectors[s];
    const std::string name = "sign vector " + std::to_string(s + 1) + " '" + v + "'";
    if (v.size() != count) {
      throw DomainError(name + " has " + std::to_string(v.size()) + " signs, expected " +
                        std::to_string(count) + " (one per function)");
    }
    std::uint64_t mask = 0;
    for (std::size_t i = 0; i < count; ++i) {
      if (v[i] == '-') {
        mask |= std::uint64_t{1} << i;
      } else if (v[i] != '+') {
        throw DomainError(name + " has '" + std::string(1, v[i]) + "' at position " +
                          std::to_string(i + 1) + "; only '+' and '-' are allowed");
      }
    }
    table.emplace_back(mask, static_cast<int>(s + 1));
  }
  std::sort(table.begin(), table.end());
  for (std::size_t t = 1; t < table.size(); ++t) {
    if (table[t].first == table[t - 1].first) {
      const int later = std::max(table[t].second, table[t - 1].second);
      throw DomainError("sign vector " + std::to_string(later) + " '" + sign_vectors[later - 1] +
                        "' is listed twice");
    }
  }
  const int max_label = static_cast<int>(sign_vectors.size());
  domain::FunctionLabels labels{
      std::move(functions), [table = std::move(table)](std::uint64_t mask) {
        const auto it = std::lower_bound(table.begin(), table.end(), std::make_pair(mask, 0));
        return it != table.end() && it->first == mask ? it->second : 0;
      }};
  return std::make_unique<domain::LabeledDomain>(std::move(labels), sphere, relative_error,
                                                 max_label);
}

std::unique_ptr<Domain> make_labeled_domain(LabelingFunction label, BoundingSphere sphere,
                                            double relative_error) {
  return std::make_unique<domain::LabeledDomain>(std::move(label), sphere, relative_error);
}

}  // namespace tessa
