// The labeled domain (domain layer): labels, bisection, patch numbering, the
// grid sampling behind initial_points, and the make_*_domain factories of
// include/tessa/domain.hpp, which all build a LabeledDomain.
#include "domain/labeled_domain.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tessa/error.hpp"

namespace tessa::domain {

namespace {

constexpr int kBaseResolution = 64;
constexpr int kFineResolution = 128;
constexpr int kMaxResolution = 256;
// A component needs a few points, not one, before Delaunay refinement can see
// it: with a single vertex on a small closed surface no Voronoi edge of the
// initial triangulation need cross that surface.
constexpr int kPointsPerComponent = 8;

std::string format_number(double v) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

// The sampling grid: (cells + 1)^3 vertices covering the sphere's box,
// numbered i + n1 * (j + n1 * k).
struct Grid {
  Vec3 origin;
  double spacing;
  int cells;

  int n1() const { return cells + 1; }
  std::uint32_t id(int i, int j, int k) const {
    return static_cast<std::uint32_t>(i + n1() * (j + n1() * k));
  }
  void coords(std::uint32_t v, int& i, int& j, int& k) const {
    const auto n = static_cast<std::uint32_t>(n1());
    i = static_cast<int>(v % n);
    j = static_cast<int>((v / n) % n);
    k = static_cast<int>(v / n / n);
  }
  Vec3 position(std::uint32_t v) const {
    int i, j, k;
    coords(v, i, j, k);
    return origin + Vec3{i * spacing, j * spacing, k * spacing};
  }
};

// A grid segment (an edge, or for small clusters a cell diagonal) whose
// endpoint labels differ.
struct Crossing {
  std::uint32_t u, v;
  int patch;
  int cluster = -1;
};

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) {
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<std::uint32_t>(i);
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  // The smaller index becomes the root, so roots do not depend on the order
  // of the unions.
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b) parent_[b] = a;
    if (b < a) parent_[a] = b;
  }

 private:
  std::vector<std::uint32_t> parent_;
};

// Twice the grid coordinates of a crossing's midpoint (integers).
struct Doubled {
  int x, y, z;
};

Doubled doubled_midpoint(const Grid& grid, const Crossing& c) {
  int i0, j0, k0, i1, j1, k1;
  grid.coords(c.u, i0, j0, k0);
  grid.coords(c.v, i1, j1, k1);
  return {i0 + i1, j0 + j1, k0 + k1};
}

// Spreading: one crossing per (cluster, block) of a grid of blocks `block`
// half-cells wide (the unit of doubled coordinates); the one whose midpoint is
// nearest the block centre (lowest index on ties).
std::uint64_t block_key(const Crossing& c, const Doubled& d, int block) {
  const auto bx = static_cast<std::uint64_t>(d.x / block);
  const auto by = static_cast<std::uint64_t>(d.y / block);
  const auto bz = static_cast<std::uint64_t>(d.z / block);
  return (static_cast<std::uint64_t>(c.cluster) << 30) | (bx << 20) | (by << 10) | bz;
}

std::size_t count_blocks(const std::vector<Crossing>& crossings, const std::vector<Doubled>& mid,
                         int block) {
  std::vector<std::uint64_t> keys(crossings.size());
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    keys[m] = block_key(crossings[m], mid[m], block);
  }
  std::sort(keys.begin(), keys.end());
  return static_cast<std::size_t>(std::unique(keys.begin(), keys.end()) - keys.begin());
}

std::vector<std::uint32_t> choose_per_block(const std::vector<Crossing>& crossings,
                                            const std::vector<Doubled>& mid, int block) {
  struct Entry {
    std::uint64_t key;
    double distance;
    std::uint32_t index;
  };
  std::vector<Entry> entries(crossings.size());
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    const auto offset = [block](int doubled) {
      return doubled - (block * (doubled / block) + 0.5 * block);
    };
    const double dx = offset(mid[m].x), dy = offset(mid[m].y), dz = offset(mid[m].z);
    entries[m] = {block_key(crossings[m], mid[m], block), dx * dx + dy * dy + dz * dz,
                  static_cast<std::uint32_t>(m)};
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    if (a.key != b.key) return a.key < b.key;
    if (a.distance != b.distance) return a.distance < b.distance;
    return a.index < b.index;
  });
  std::vector<std::uint32_t> picked;
  for (std::size_t e = 0; e < entries.size(); ++e) {
    if (e == 0 || entries[e].key != entries[e - 1].key) picked.push_back(entries[e].index);
  }
  return picked;
}

// Morton (Z-order) code of doubled coordinates below 1024: a space-filling
// curve order, so that an even stride along it thins a point set evenly.
std::uint64_t morton(const Doubled& d) {
  std::uint64_t code = 0;
  for (int bit = 9; bit >= 0; --bit) {
    code = (code << 3) | (std::uint64_t((d.x >> bit) & 1) << 2) |
           (std::uint64_t((d.y >> bit) & 1) << 1) | std::uint64_t((d.z >> bit) & 1);
  }
  return code;
}

// About n crossings spread over the whole boundary: the smallest blocks that
// still leave at least n occupied, one crossing per block, then (blocks come
// in steps) an even stride along the Morton order down to exactly n.
void choose_spread(const std::vector<Crossing>& crossings, const std::vector<Doubled>& mid,
                   int resolution, std::size_t n, std::vector<char>& chosen) {
  if (n == 0) return;
  if (n >= crossings.size()) {
    std::fill(chosen.begin(), chosen.end(), 1);
    return;
  }
  int lo = 1, hi = 2 * resolution;  // count(lo) >= n > count(hi), unless count(hi) >= n
  if (count_blocks(crossings, mid, hi) >= n) {
    lo = hi;
  } else {
    while (hi - lo > 1) {
      const int block = (lo + hi) / 2;
      if (count_blocks(crossings, mid, block) >= n) {
        lo = block;
      } else {
        hi = block;
      }
    }
  }
  std::vector<std::uint32_t> picked = choose_per_block(crossings, mid, lo);
  if (picked.size() > n) {
    std::sort(picked.begin(), picked.end(), [&](std::uint32_t a, std::uint32_t b) {
      const std::uint64_t ma = morton(mid[a]), mb = morton(mid[b]);
      return ma != mb ? ma < mb : a < b;
    });
    std::vector<std::uint32_t> kept(n);
    for (std::size_t i = 0; i < n; ++i) kept[i] = picked[i * picked.size() / n];
    picked = std::move(kept);
  }
  for (const std::uint32_t m : picked) chosen[m] = 1;
}

// Farthest-point sampling inside one cluster until it has `want` chosen
// crossings (Gonzalez's greedy 2-approximation of the k-centre problem).
void spread_in_cluster(const std::vector<Doubled>& doubled,
                       const std::vector<std::uint32_t>& members, std::size_t want,
                       std::vector<char>& chosen) {
  std::vector<Vec3> mid(members.size());
  for (std::size_t m = 0; m < members.size(); ++m) {
    const Doubled& d = doubled[members[m]];
    mid[m] = Vec3{double(d.x), double(d.y), double(d.z)};
  }
  std::vector<double> gap(members.size(), std::numeric_limits<double>::infinity());
  std::size_t have = 0;
  const auto take = [&](std::size_t m) {
    chosen[members[m]] = 1;
    ++have;
    for (std::size_t o = 0; o < members.size(); ++o) {
      gap[o] = std::min(gap[o], squared_distance(mid[o], mid[m]));
    }
  };
  for (std::size_t m = 0; m < members.size(); ++m) {
    if (chosen[members[m]]) take(m);
  }
  if (have == 0) {  // start from the crossing nearest the cluster's centroid
    Vec3 centroid;
    for (const Vec3& p : mid) centroid += p;
    centroid = centroid / double(mid.size());
    std::size_t best = 0;
    for (std::size_t m = 1; m < mid.size(); ++m) {
      if (squared_distance(mid[m], centroid) < squared_distance(mid[best], centroid)) best = m;
    }
    take(best);
  }
  while (have < want) {
    std::size_t far = 0;
    for (std::size_t m = 1; m < members.size(); ++m) {
      if (gap[m] > gap[far]) far = m;
    }
    if (gap[far] == 0.0) break;  // every crossing already chosen
    take(far);
  }
}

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

std::string format_point(const Vec3& p) {
  // Built by appending: GCC 12's -Wrestrict misfires on "literal" + string&&.
  std::string text = "(";
  text.append(format_number(p.x)).append(", ");
  text.append(format_number(p.y)).append(", ");
  text.append(format_number(p.z)).append(")");
  return text;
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

std::vector<SurfacePoint> LabeledDomain::initial_points(int n) const {
  std::vector<SurfacePoint> points = sample_boundary(n, kBaseResolution);
  // Resample when the grid is too coarse for n (a few points lost to the
  // duplicate filter do not count) or saw no boundary at all.
  const auto found = static_cast<long long>(points.size());
  if (points.empty() || 8 * found < 7 * static_cast<long long>(n)) {
    points = sample_boundary(n, kFineResolution);
  }
  return points;
}

std::vector<SurfacePoint> LabeledDomain::sample_boundary(int n, int resolution) const {
  if (resolution < 2 || resolution > kMaxResolution) {
    throw DomainError("sampling resolution " + std::to_string(resolution) + " is not in 2.." +
                      std::to_string(kMaxResolution));
  }
  n = std::max(n, 0);
  const Bbox box = bbox();
  const Grid grid{box.min, 2.0 * sphere_.radius / resolution, resolution};
  const int n1 = grid.n1();
  const std::uint32_t stride[3] = {1, static_cast<std::uint32_t>(n1),
                                   static_cast<std::uint32_t>(n1) * n1};

  std::vector<int> labels(static_cast<std::size_t>(n1) * n1 * n1);
  for (int k = 0; k < n1; ++k) {
    for (int j = 0; j < n1; ++j) {
      for (int i = 0; i < n1; ++i) {
        const std::uint32_t v = grid.id(i, j, k);
        labels[v] = subdomain(grid.position(v));
      }
    }
  }

  // Crossing grid edges, in increasing order of their id 3 * v + axis.
  std::vector<Crossing> crossings;
  std::vector<std::uint32_t> edge_ids;
  for (int k = 0; k < n1; ++k) {
    for (int j = 0; j < n1; ++j) {
      for (int i = 0; i < n1; ++i) {
        const std::uint32_t v = grid.id(i, j, k);
        const int ijk[3] = {i, j, k};
        for (int axis = 0; axis < 3; ++axis) {
          if (ijk[axis] == resolution) continue;
          const std::uint32_t w = v + stride[axis];
          if (labels[v] == labels[w]) continue;
          crossings.push_back({v, w, patch_index(labels[v], labels[w])});
          edge_ids.push_back(3 * v + static_cast<std::uint32_t>(axis));
        }
      }
    }
  }
  if (crossings.empty()) return {};

  // Clusters: crossings of the same patch on the edges of one cell belong
  // together; edges are shared by neighbouring cells, so a cluster follows a
  // connected patch component across the grid.
  UnionFind sets(crossings.size());
  const auto crossing_of = [&](std::uint32_t v, int axis) {
    const std::uint32_t id = 3 * v + static_cast<std::uint32_t>(axis);
    const auto it = std::lower_bound(edge_ids.begin(), edge_ids.end(), id);
    return static_cast<std::uint32_t>(it - edge_ids.begin());
  };
  for (int k = 0; k < resolution; ++k) {
    for (int j = 0; j < resolution; ++j) {
      for (int i = 0; i < resolution; ++i) {
        const std::uint32_t v0 = grid.id(i, j, k);
        bool uniform = true;
        for (int c = 1; c < 8 && uniform; ++c) {
          const std::uint32_t corner =
              v0 + (c & 1 ? stride[0] : 0) + (c & 2 ? stride[1] : 0) + (c & 4 ? stride[2] : 0);
          uniform = labels[corner] == labels[v0];
        }
        if (uniform) continue;
        std::uint32_t found[12];
        int count = 0;
        for (int axis = 0; axis < 3; ++axis) {
          const std::uint32_t s1 = stride[(axis + 1) % 3], s2 = stride[(axis + 2) % 3];
          for (const std::uint32_t start : {v0, v0 + s1, v0 + s2, v0 + s1 + s2}) {
            if (labels[start] != labels[start + stride[axis]]) {
              found[count++] = crossing_of(start, axis);
            }
          }
        }
        for (int a = 0; a < count; ++a) {
          for (int b = a + 1; b < count; ++b) {
            if (crossings[found[a]].patch == crossings[found[b]].patch) {
              sets.unite(found[a], found[b]);
            }
          }
        }
      }
    }
  }
  // Cluster numbers in order of each cluster's first crossing.
  std::vector<int> cluster_of_root(crossings.size(), -1);
  int clusters = 0;
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    const std::uint32_t root = sets.find(static_cast<std::uint32_t>(m));
    if (cluster_of_root[root] < 0) cluster_of_root[root] = clusters++;
    crossings[m].cluster = cluster_of_root[root];
  }
  std::vector<std::vector<std::uint32_t>> members(clusters);
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    members[crossings[m].cluster].push_back(static_cast<std::uint32_t>(m));
  }

  // Small clusters (a component about a cell across) have too few edge
  // crossings to spread points on: add the cell diagonals from their grid
  // vertices that cross the same patch (labels are already known there).
  for (int c = 0; c < clusters; ++c) {
    if (members[c].size() >= static_cast<std::size_t>(kPointsPerComponent)) continue;
    const int patch = crossings[members[c].front()].patch;
    std::set<std::pair<std::uint32_t, std::uint32_t>> segments;
    for (const std::uint32_t m : members[c]) {
      for (const std::uint32_t x : {crossings[m].u, crossings[m].v}) {
        int i, j, k;
        grid.coords(x, i, j, k);
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              if (std::abs(dx) + std::abs(dy) + std::abs(dz) < 2) continue;  // not a diagonal
              const int a = i + dx, b = j + dy, e = k + dz;
              if (a < 0 || b < 0 || e < 0 || a > resolution || b > resolution || e > resolution) {
                continue;
              }
              const std::uint32_t w = grid.id(a, b, e);
              if (patch_index(labels[x], labels[w]) != patch) continue;
              segments.insert({std::min(x, w), std::max(x, w)});
            }
          }
        }
      }
    }
    for (const auto& [u, w] : segments) {
      members[c].push_back(static_cast<std::uint32_t>(crossings.size()));
      crossings.push_back({u, w, patch, c});
    }
  }

  // Choose about n crossings spread over the boundary, then make sure every
  // cluster has its few.
  std::vector<Doubled> mid(crossings.size());
  for (std::size_t m = 0; m < crossings.size(); ++m) mid[m] = doubled_midpoint(grid, crossings[m]);
  std::vector<char> chosen(crossings.size(), 0);
  choose_spread(crossings, mid, resolution, static_cast<std::size_t>(n), chosen);
  for (int c = 0; c < clusters; ++c) {
    const std::size_t want =
        std::min(members[c].size(), static_cast<std::size_t>(kPointsPerComponent));
    std::size_t have = 0;
    for (const std::uint32_t m : members[c]) have += chosen[m];
    if (have < want) spread_in_cluster(mid, members[c], want, chosen);
  }

  // One point per cluster first (its lowest chosen crossing), then the rest
  // in crossing order.
  std::vector<std::uint32_t> order;
  std::vector<char> listed(crossings.size(), 0);
  for (int c = 0; c < clusters; ++c) {
    std::uint32_t first = std::numeric_limits<std::uint32_t>::max();
    for (const std::uint32_t m : members[c]) {
      if (chosen[m]) first = std::min(first, m);
    }
    order.push_back(first);
    listed[first] = 1;
  }
  for (std::size_t m = 0; m < crossings.size(); ++m) {
    if (chosen[m] && !listed[m]) order.push_back(static_cast<std::uint32_t>(m));
  }

  std::vector<SurfacePoint> points;
  points.reserve(order.size());
  for (const std::uint32_t m : order) {
    const std::optional<SurfacePoint> hit =
        intersect(grid.position(crossings[m].u), grid.position(crossings[m].v));
    if (hit) points.push_back(*hit);  // always, unless the labeling is not a function of p
  }

  // Crossings that end at a common grid vertex lying on the surface can
  // converge to one point: drop every point within the error bound of an
  // earlier one (sweep along x).
  std::vector<std::size_t> by_x(points.size());
  for (std::size_t i = 0; i < by_x.size(); ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) {
    if (points[a].point.x != points[b].point.x) return points[a].point.x < points[b].point.x;
    return a < b;
  });
  std::vector<char> dropped(points.size(), 0);
  const double tolerance2 = error_bound_ * error_bound_;
  for (std::size_t s = 0; s < by_x.size(); ++s) {
    for (std::size_t t = s + 1; t < by_x.size(); ++t) {
      const SurfacePoint& a = points[by_x[s]];
      const SurfacePoint& b = points[by_x[t]];
      if (b.point.x - a.point.x > error_bound_) break;
      if (squared_distance(a.point, b.point) <= tolerance2) {
        dropped[std::max(by_x[s], by_x[t])] = 1;
      }
    }
  }
  std::vector<SurfacePoint> result;
  result.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!dropped[i]) result.push_back(points[i]);
  }
  return result;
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
