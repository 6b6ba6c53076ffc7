// The AABB tree over a triangle soup: build, exact segment/ray/point tests
// against closed triangles, and the traversals (geometry layer).
#include "geometry/triangle_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "geometry/predicates.hpp"
#include "tessa/error.hpp"
#include "util/format.hpp"

namespace tessa::geometry {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Relative slack of the double-precision box tests. They only prune the
// traversal (every answer is decided by the exact tests), so they must never
// reject a box that the segment exactly meets: the slab parameters carry a
// few roundings (relative error < 4u), and the slack is far above that.
constexpr double kSlack = 0x1p-40;

// Nearest point of the closed segment [a, b] to p; a == b gives a.
Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = squared_norm(ab);
  if (!(l2 > 0.0)) return a;
  const double t = std::clamp(dot(p - a, ab) / l2, 0.0, 1.0);
  return a + t * ab;
}

// Sign of the 2D orientation of (a, b, c) in the projection dropping `drop`.
int o2(const Vec3& a, const Vec3& b, const Vec3& c, int drop) {
  return orient2d_projected(a, b, c, drop);
}

// Axis of the largest |v_k| (first on ties): v's dominant coordinate.
int dominant_axis(const Vec3& v) {
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::fabs(v[i]) > std::fabs(v[k])) k = i;
  }
  return k;
}

// A projection under which the (non-collinear) triangle keeps non-zero area:
// the axis whose exact projected orientation is non-zero, preferring the
// normal's dominant axis (any non-zero one is exact; that one is best
// conditioned for the double-precision parameters).
int projection_axis(const Vec3& t0, const Vec3& t1, const Vec3& t2) {
  const int k = dominant_axis(cross(t1 - t0, t2 - t0));
  if (o2(t0, t1, t2, k) != 0) return k;
  for (int d = 0; d < 3; ++d) {
    if (o2(t0, t1, t2, d) != 0) return d;
  }
  return -1;
}

// Exact, in the projection `drop`, with (t0, t1, t2) of orientation s != 0:
// is p in the closed projected triangle?
bool in_triangle_2d(const Vec3& p, const Vec3& t0, const Vec3& t1, const Vec3& t2, int drop,
                    int s) {
  return o2(t0, t1, p, drop) * s >= 0 && o2(t1, t2, p, drop) * s >= 0 &&
         o2(t2, t0, p, drop) * s >= 0;
}

// Exact, in the projection `drop`: does the query a -> b (the closed segment,
// or the ray from a through b when `ray`) meet the closed edge [u, v]?
bool query_meets_edge_2d(const Vec3& a, const Vec3& b, bool ray, const Vec3& u, const Vec3& v,
                         int drop) {
  const int lu = o2(a, b, u, drop), lv = o2(a, b, v, drop);
  if (lu * lv > 0) return false;  // the edge lies on one side of the query's line
  if (lu == 0 && lv == 0) {
    // The edge is on the query's line: compare along an axis the line is not
    // orthogonal to (exact comparisons of coordinates).
    const int i = drop == 2 ? 0 : drop + 1, j = drop == 0 ? 2 : drop - 1;
    const int k = a[i] != b[i] ? i : j;
    const double lo = std::min(u[k], v[k]), hi = std::max(u[k], v[k]);
    if (b[k] > a[k]) return hi >= a[k] && (ray || lo <= b[k]);
    return lo <= a[k] && (ray || hi >= b[k]);
  }
  // The line crosses the closed edge; is the crossing on the query?
  const int sa = o2(u, v, a, drop);
  if (sa == 0) return true;
  if (!ray) return sa * o2(u, v, b, drop) <= 0;
  // o2(u,v,a + s(b-a)) = o2(u,v,a) + s cross(v-u, b-a), and that cross product
  // equals o2(a,b,u) - o2(a,b,v) (values): its sign is lu's, or -lv's.
  const int toward = lu != 0 ? lu : -lv;
  return toward == -sa;
}

// Exact, coplanar query and non-collinear triangle: does the query meet the
// closed triangle? (Projected on a plane where the triangle keeps its area,
// which is a bijection on their common plane.)
bool coplanar_query_meets(const Vec3& a, const Vec3& b, bool ray, const Vec3& t0, const Vec3& t1,
                          const Vec3& t2, int drop) {
  const int s = o2(t0, t1, t2, drop);
  if (in_triangle_2d(a, t0, t1, t2, drop, s)) return true;
  return query_meets_edge_2d(a, b, ray, t0, t1, drop) ||
         query_meets_edge_2d(a, b, ray, t1, t2, drop) ||
         query_meets_edge_2d(a, b, ray, t2, t0, drop);
}

// Exact test of the query a -> b (segment, or ray when `ray`) against the
// closed triangle; `coplanar` tells the caller which parameter formula fits.
bool query_meets_triangle(const Vec3& a, const Vec3& b, bool ray, const Vec3& t0, const Vec3& t1,
                          const Vec3& t2, bool* coplanar) {
  *coplanar = false;
  if (a == b) return !ray && point_on_triangle(a, t0, t1, t2);
  const int sa = orient3d(t0, t1, t2, a);
  const int sb = ray ? 0 : orient3d(t0, t1, t2, b);
  // Both ends strictly on one side of the plane: most candidates, decided by
  // two orientations. (A collinear triangle has every orientation zero.)
  if (sa * sb > 0) return false;
  if (collinear(t0, t1, t2)) return false;
  // Plücker signs of the query's line against the three edges (Plücker 1865;
  // the usual form of the test in Platis & Theoharis, "Fast ray-tetrahedron
  // intersection using Plücker coordinates", 2003): the line meets the closed
  // triangle iff they are not of mixed strict signs.
  const int e0 = orient3d(a, b, t0, t1), e1 = orient3d(a, b, t1, t2), e2 = orient3d(a, b, t2, t0);
  if (e0 == 0 && e1 == 0 && e2 == 0) {
    // The line lies in the triangle's plane.
    *coplanar = true;
    return coplanar_query_meets(a, b, ray, t0, t1, t2, projection_axis(t0, t1, t2));
  }
  const bool pos = e0 > 0 || e1 > 0 || e2 > 0, neg = e0 < 0 || e1 < 0 || e2 < 0;
  if (pos && neg) return false;
  if (!ray) return sa * sb <= 0;  // not both zero: the line is not in the plane
  if (sa == 0) return true;
  // orient3d(t0,t1,t2, a + s(b-a)) grows like s n.(b-a), and n.(b-a) is the
  // sum of the three Plücker values, whose common sign is known.
  return (pos ? 1 : -1) == -sa;
}

// Double-precision parameter of the first point of the query inside the
// triangle (the exact test already said there is one).
double hit_parameter(const Vec3& a, const Vec3& b, bool ray, const Vec3& t0, const Vec3& t1,
                     const Vec3& t2, bool coplanar) {
  const Vec3 w = b - a;
  const double t_hi = ray ? kInf : 1.0;
  if (!coplanar) {
    const Vec3 n = cross(t1 - t0, t2 - t0);
    const double t = -dot(n, a - t0) / dot(n, w);
    return std::isfinite(t) ? std::clamp(t, 0.0, t_hi) : 0.0;
  }
  const int drop = projection_axis(t0, t1, t2);
  if (in_triangle_2d(a, t0, t1, t2, drop, o2(t0, t1, t2, drop))) return 0.0;
  // Entry through an edge: the smallest parameter of the edges the query meets.
  const int i = drop == 2 ? 0 : drop + 1, j = drop == 0 ? 2 : drop - 1;
  const std::array<const Vec3*, 3> c = {&t0, &t1, &t2};
  double best = t_hi;
  for (int e = 0; e < 3; ++e) {
    const Vec3& u = *c[e];
    const Vec3& v = *c[(e + 1) % 3];
    if (!query_meets_edge_2d(a, b, ray, u, v, drop)) continue;
    const double ei = v[i] - u[i], ej = v[j] - u[j];
    const double den = w[i] * ej - w[j] * ei;
    double t = ((u[i] - a[i]) * ej - (u[j] - a[j]) * ei) / den;
    if (!std::isfinite(t) || den == 0.0) {
      // Along the edge: the nearer of its endpoints.
      const int k = std::fabs(w[i]) >= std::fabs(w[j]) ? i : j;
      t = std::min((u[k] - a[k]) / w[k], (v[k] - a[k]) / w[k]);
    }
    if (std::isfinite(t)) best = std::min(best, std::clamp(t, 0.0, t_hi));
  }
  return std::isfinite(best) ? best : 0.0;  // a ray whose parameters all overflowed
}

// Slab test, conservative (kSlack): the parameter interval [lo, hi] of the
// line a + t w inside the box, intersected with [0, t_max]; false when empty.
bool slab(const Vec3& lo_c, const Vec3& hi_c, const Vec3& a, const Vec3& w, double t_max,
          double* t_enter) {
  double lo = 0.0, hi = t_max;
  for (int k = 0; k < 3; ++k) {
    if (w[k] == 0.0) {
      if (a[k] < lo_c[k] || a[k] > hi_c[k]) return false;
      continue;
    }
    double t0 = (lo_c[k] - a[k]) / w[k], t1 = (hi_c[k] - a[k]) / w[k];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0 - kSlack * std::fabs(t0));
    hi = std::min(hi, t1 + kSlack * std::fabs(t1));
    if (lo > hi) return false;
  }
  *t_enter = lo;
  return true;
}

double box_squared_distance(const Vec3& lo, const Vec3& hi, const Vec3& p) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = p[k] < lo[k] ? lo[k] - p[k] : (p[k] > hi[k] ? p[k] - hi[k] : 0.0);
    d2 += d * d;
  }
  return d2;
}

// Sign of o2(u, v, q) for q = p + (0, eps, eps^2) in the (y, z) projection:
// the exact sign, or when it is zero the sign of its first non-vanishing
// perturbation term. o2 = (v-u).y (q-u).z - (v-u).z (q-u).y gains
// -(v-u).z eps + (v-u).y eps^2; both coefficients are exact comparisons.
int perturbed_o2_yz(const Vec3& u, const Vec3& v, const Vec3& p) {
  const int s = o2(u, v, p, 0);
  if (s != 0) return s;
  if (v.z != u.z) return v.z < u.z ? 1 : -1;
  return (v.y > u.y) - (v.y < u.y);
}

// Exact: is p in the bounding box of the three corners?
bool in_closed_box(const std::array<Vec3, 3>& c, const Vec3& p) {
  for (int k = 0; k < 3; ++k) {
    if (p[k] < std::min({c[0][k], c[1][k], c[2][k]}) ||
        p[k] > std::max({c[0][k], c[1][k], c[2][k]}))
      return false;
  }
  return true;
}

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the vertices, edges and face (Ericson, "Real-Time
  // Collision Detection", 2005, section 5.1.5), falling back to the edges when
  // the face's barycentric denominator vanishes (degenerate triangle).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  const double den = va + vb + vc;
  if (den > 0.0 && std::isfinite(den)) {
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return closest_on_segment(p, a, b);
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return closest_on_segment(p, a, c);
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return closest_on_segment(p, b, c);
    const double v = vb / den, w = vc / den;
    if (v >= 0.0 && w >= 0.0 && v + w <= 1.0) return a + v * ab + w * ac;
  }
  // Degenerate or rounding-confused: the best of the three edges.
  const std::array<Vec3, 3> q = {closest_on_segment(p, a, b), closest_on_segment(p, b, c),
                                 closest_on_segment(p, c, a)};
  size_t best = 0;
  for (size_t i = 1; i < 3; ++i) {
    if (squared_distance(p, q[i]) < squared_distance(p, q[best])) best = i;
  }
  return q[best];
}

bool point_on_triangle(const Vec3& p, const Vec3& t0, const Vec3& t1, const Vec3& t2) {
  if (collinear(t0, t1, t2) || orient3d(t0, t1, t2, p) != 0) return false;
  const int drop = projection_axis(t0, t1, t2);
  return in_triangle_2d(p, t0, t1, t2, drop, o2(t0, t1, t2, drop));
}

bool segment_meets_triangle(const Vec3& a, const Vec3& b, const Vec3& t0, const Vec3& t1,
                            const Vec3& t2) {
  bool coplanar = false;
  return query_meets_triangle(a, b, false, t0, t1, t2, &coplanar);
}

bool ray_meets_triangle(const Vec3& origin, const Vec3& through, const Vec3& t0, const Vec3& t1,
                        const Vec3& t2) {
  bool coplanar = false;
  return query_meets_triangle(origin, through, true, t0, t1, t2, &coplanar);
}

namespace {
double half_area(const Vec3& lo, const Vec3& hi) {
  const Vec3 e = hi - lo;
  return e.x * e.y + e.y * e.z + e.z * e.x;
}
}  // namespace

// Binned surface area heuristic (Wald, "On fast construction of SAH-based
// bounding volume hierarchies", 2007): centroids in kBins bins along `axis`,
// the split plane between bins that minimizes area(L) n(L) + area(R) n(R),
// then a partition. Returns the first slot of the right part, or 0 to ask for
// the median: when the centroids do not spread, or when the best split leaves
// fewer than 1/16 of the triangles on one side, which bounds the depth by
// log_{16/15} n and keeps the build O(n log n).
uint32_t TriangleTree::sah_split(uint32_t begin, uint32_t end, int axis, const Box& cbox,
                                 const std::vector<Vec3>& centroid,
                                 const std::vector<Box>& tri_box) {
  constexpr int kBins = 16;
  const double lo = cbox.lo[axis], extent = cbox.hi[axis] - lo;
  if (!(extent > 0.0)) return 0;
  const double scale = kBins / extent;
  auto bin_of = [&](uint32_t t) {
    return std::min(kBins - 1, static_cast<int>((centroid[t][axis] - lo) * scale));
  };
  std::array<Box, kBins> bin_box;
  std::array<uint32_t, kBins> bin_count{};
  for (uint32_t s = begin; s < end; ++s) {
    const uint32_t t = order_[s];
    const int b = bin_of(t);
    if (bin_count[b]++ == 0) {
      bin_box[b] = tri_box[t];
    } else {
      extend(bin_box[b], tri_box[t]);
    }
  }
  // Sweep from the right for the suffix costs, then from the left.
  std::array<double, kBins> right_cost{};
  Box acc{};
  uint32_t n_acc = 0;
  for (int b = kBins - 1; b > 0; --b) {
    if (bin_count[b] > 0) {
      if (n_acc == 0) {
        acc = bin_box[b];
      } else {
        extend(acc, bin_box[b]);
      }
      n_acc += bin_count[b];
    }
    right_cost[b] = n_acc > 0 ? half_area(acc.lo, acc.hi) * n_acc : 0.0;
  }
  std::array<uint32_t, kBins> left_count{};
  double best_cost = kInf;
  int best_bin = -1;  // the right part starts at bin best_bin
  n_acc = 0;
  for (int b = 0; b + 1 < kBins; ++b) {
    if (bin_count[b] > 0) {
      if (n_acc == 0) {
        acc = bin_box[b];
      } else {
        extend(acc, bin_box[b]);
      }
      n_acc += bin_count[b];
    }
    left_count[b] = n_acc;
    const double cost = (n_acc > 0 ? half_area(acc.lo, acc.hi) * n_acc : 0.0) + right_cost[b + 1];
    if (cost < best_cost) {
      best_cost = cost;
      best_bin = b + 1;
    }
  }
  const uint32_t count = end - begin;
  if (best_bin < 0) return 0;
  const uint32_t n_left = left_count[best_bin - 1];
  if (n_left < count / 16 + 1 || count - n_left < count / 16 + 1) return 0;
  // std::partition is deterministic for a given input order, so is the tree.
  const auto it = std::partition(order_.begin() + begin, order_.begin() + end,
                                 [&](uint32_t t) { return bin_of(t) < best_bin; });
  return static_cast<uint32_t>(it - order_.begin());
}

TriangleTree::TriangleTree(std::vector<Vec3> points, std::vector<Triangle> triangles, Split split)
    : points_(std::move(points)), triangles_(std::move(triangles)) {
  const size_t n = triangles_.size();
  if (n >= std::numeric_limits<uint32_t>::max() / 2) {
    throw LimitError("triangle tree: " + std::to_string(n) + " triangles, more than " +
                     std::to_string(std::numeric_limits<uint32_t>::max() / 2 - 1));
  }
  // The exact predicates are exact only inside their supported range.
  for (size_t i = 0; i < points_.size(); ++i) {
    if (!in_supported_range(points_[i])) {
      throw InputError("triangle tree: point " + std::to_string(i) + " " +
                       util::format_point(points_[i]) +
                       " is not finite or outside the exact predicates' range");
    }
  }
  for (size_t i = 0; i < n; ++i) {
    for (uint32_t v : triangles_[i]) {
      if (v >= points_.size())
        throw InputError("triangle tree: triangle " + std::to_string(i) + " has vertex " +
                         std::to_string(v) + ", not below the " + std::to_string(points_.size()) +
                         " points");
    }
  }
  if (n == 0) return;

  std::vector<Vec3> centroid(n);
  std::vector<Box> tri_box(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = points_[triangles_[i][0]];
    const Vec3& b = points_[triangles_[i][1]];
    const Vec3& c = points_[triangles_[i][2]];
    // Exact boxes, so a box always contains its triangle.
    tri_box[i] = box_of({a, b, c});
    centroid[i] = (a + b + c) / 3.0;
  }
  order_.resize(n);
  for (size_t i = 0; i < n; ++i) order_[i] = static_cast<uint32_t>(i);

  // Top-down with an explicit stack of (node, slot range, depth). A median
  // split halves every range, so the depth is ceil(log2(n / kLeafSize)) and
  // each level costs O(n) (nth_element): O(n log n) in all. Children are
  // allocated as a pair, so an inner node stores only its first child.
  struct Task {
    uint32_t node, begin, end;
    int depth;
  };
  nodes_.reserve(2 * (n / kLeafSize + 1));
  nodes_.emplace_back();
  std::vector<Task> stack = {{0, 0, static_cast<uint32_t>(n), 1}};
  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    depth_ = std::max(depth_, task.depth);
    Box box = tri_box[order_[task.begin]];
    Box cbox = {centroid[order_[task.begin]], centroid[order_[task.begin]]};
    for (uint32_t s = task.begin + 1; s < task.end; ++s) {
      const uint32_t t = order_[s];
      extend(box, tri_box[t]);
      for (int k = 0; k < 3; ++k) {
        cbox.lo[k] = std::min(cbox.lo[k], centroid[t][k]);
        cbox.hi[k] = std::max(cbox.hi[k], centroid[t][k]);
      }
    }
    nodes_[task.node].box = box;
    const uint32_t count = task.end - task.begin;
    if (count <= kLeafSize) {
      nodes_[task.node].first = task.begin;
      nodes_[task.node].count = count;
      continue;
    }
    const int axis = dominant_axis(cbox.hi - cbox.lo);
    uint32_t mid = 0;
    if (split == Split::kBinnedSah) {
      mid = sah_split(task.begin, task.end, axis, cbox, centroid, tri_box);
    }
    if (mid == 0) {
      mid = task.begin + count / 2;
      // Ties in the centroid coordinate are broken by triangle id, so the tree
      // (and every answer's tie-break) does not depend on nth_element's choices.
      std::nth_element(order_.begin() + task.begin, order_.begin() + mid, order_.begin() + task.end,
                       [&](uint32_t x, uint32_t y) {
                         const double cx = centroid[x][axis], cy = centroid[y][axis];
                         return cx < cy || (cx == cy && x < y);
                       });
    }
    const uint32_t left = static_cast<uint32_t>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    nodes_[task.node].first = left;
    stack.push_back({left + 1, mid, task.end, task.depth + 1});
    stack.push_back({left, task.begin, mid, task.depth + 1});
  }
  corners_.resize(n);
  degenerate_.resize(n);
  slot_of_.resize(n);
  for (size_t s = 0; s < n; ++s) {
    slot_of_[order_[s]] = static_cast<uint32_t>(s);
    const Triangle& t = triangles_[order_[s]];
    corners_[s] = {points_[t[0]], points_[t[1]], points_[t[2]]};
    degenerate_[s] = collinear(corners_[s][0], corners_[s][1], corners_[s][2]) ? 1 : 0;
  }
}

void TriangleTree::extend(Box& into, const Box& b) {
  for (int k = 0; k < 3; ++k) {
    into.lo[k] = std::min(into.lo[k], b.lo[k]);
    into.hi[k] = std::max(into.hi[k], b.hi[k]);
  }
}

TriangleTree::Box TriangleTree::box_of(const std::array<Vec3, 3>& c) {
  Box b;
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = std::min({c[0][k], c[1][k], c[2][k]});
    b.hi[k] = std::max({c[0][k], c[1][k], c[2][k]});
  }
  return b;
}

template <typename Visit>
void TriangleTree::for_each_candidate_on_line(const Vec3& a, const Vec3& w, double t_max,
                                              const double* t_best, Visit&& visit) const {
  if (nodes_.empty()) return;
  // Near child first, so that first_hit finds a good t_best early and prunes.
  std::vector<std::pair<uint32_t, double>> stack;
  stack.reserve(2 * static_cast<size_t>(depth_) + 2);
  double t0 = 0.0;
  if (!slab(nodes_[0].box.lo, nodes_[0].box.hi, a, w, t_max, &t0)) return;
  stack.emplace_back(0, t0);
  while (!stack.empty()) {
    const auto [id, t_enter] = stack.back();
    stack.pop_back();
    // Exact pruning: every triangle below has its parameter raised to at
    // least its own box's entry (first_hit_impl), which is >= this one.
    if (t_best && t_enter > *t_best) continue;
    const Node& node = nodes_[id];
    if (node.count > 0) {
      for (uint32_t s = node.first; s < node.first + node.count; ++s) visit(s);
      continue;
    }
    double tl = 0.0, tr = 0.0;
    const bool hl = slab(nodes_[node.first].box.lo, nodes_[node.first].box.hi, a, w, t_max, &tl);
    const bool hr =
        slab(nodes_[node.first + 1].box.lo, nodes_[node.first + 1].box.hi, a, w, t_max, &tr);
    if (hl && hr) {
      if (tl <= tr) {
        stack.emplace_back(node.first + 1, tr);
        stack.emplace_back(node.first, tl);
      } else {
        stack.emplace_back(node.first, tl);
        stack.emplace_back(node.first + 1, tr);
      }
    } else if (hl) {
      stack.emplace_back(node.first, tl);
    } else if (hr) {
      stack.emplace_back(node.first + 1, tr);
    }
  }
}

void TriangleTree::consider_hit(uint32_t s, const Vec3& a, const Vec3& b, bool ray,
                                std::optional<SurfaceHit>& best, double& t_best) const {
  if (degenerate_[s]) return;
  const Vec3 w = b - a;
  const auto& c = corners_[s];
  bool coplanar = false;
  if (!query_meets_triangle(a, b, ray, c[0], c[1], c[2], &coplanar)) return;
  double t = a == b ? 0.0 : hit_parameter(a, b, ray, c[0], c[1], c[2], coplanar) + 0.0;
  // Raised to the (rounded, lowered) entry of the triangle's box: a no-op
  // but for rounding, and it makes the traversal's pruning exact, so the
  // answer is the brute-force scan's, bit for bit. (Box entries grow
  // monotonically from a node to its children: every rounding is monotone.)
  const Box tb = box_of(c);
  double t_box = 0.0;
  if (slab(tb.lo, tb.hi, a, w, ray ? kInf : 1.0, &t_box)) t = std::max(t, t_box);
  const uint32_t id = order_[s];
  if (!best || t < best->t || (t == best->t && id < best->triangle)) {
    best = SurfaceHit{id, closest_point_on_triangle(a + t * w, c[0], c[1], c[2]), t};
    t_best = t;
  }
}

std::optional<SurfaceHit> TriangleTree::first_hit_impl(const Vec3& a, const Vec3& b,
                                                       bool ray) const {
  std::optional<SurfaceHit> best;
  double t_best = kInf;
  for_each_candidate_on_line(a, b - a, ray ? kInf : 1.0, &t_best,
                             [&](uint32_t s) { consider_hit(s, a, b, ray, best, t_best); });
  return best;
}

std::optional<SurfaceHit> TriangleTree::first_hit_among(const Vec3& a, const Vec3& b,
                                                        const uint32_t* triangles,
                                                        size_t count) const {
  std::optional<SurfaceHit> best;
  double t_best = kInf;
  // The segment's box against each triangle's (exact comparisons): most
  // candidates of the cells around a segment are beside it.
  const Vec3 lo{std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
  const Vec3 hi{std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
  for (size_t i = 0; i < count; ++i) {
    const uint32_t s = slot_of_[triangles[i]];
    const auto& c = corners_[s];
    bool apart = false;
    for (int k = 0; k < 3 && !apart; ++k)
      apart = std::max({c[0][k], c[1][k], c[2][k]}) < lo[k] ||
              std::min({c[0][k], c[1][k], c[2][k]}) > hi[k];
    if (!apart) consider_hit(s, a, b, false, best, t_best);
  }
  return best;
}

std::optional<SurfaceHit> TriangleTree::first_hit(const Vec3& a, const Vec3& b) const {
  return first_hit_impl(a, b, false);
}

std::optional<SurfaceHit> TriangleTree::ray_first_hit(const Vec3& origin,
                                                      const Vec3& direction) const {
  const Vec3 through = origin + direction;
  if (through == origin) return std::nullopt;  // direction zero (or lost to rounding)
  return first_hit_impl(origin, through, true);
}

size_t TriangleTree::count_crossings(const Vec3& a, const Vec3& b) const {
  size_t count = 0;
  for_each_candidate_on_line(a, b - a, 1.0, nullptr, [&](uint32_t s) {
    if (degenerate_[s]) return;
    const auto& c = corners_[s];
    if (segment_meets_triangle(a, b, c[0], c[1], c[2])) ++count;
  });
  return count;
}

std::optional<ClosestPoint> TriangleTree::closest_point(const Vec3& p) const {
  if (nodes_.empty()) return std::nullopt;
  std::optional<ClosestPoint> best;
  double d_best = kInf;
  std::vector<std::pair<uint32_t, double>> stack;
  stack.reserve(2 * static_cast<size_t>(depth_) + 2);
  stack.emplace_back(0, box_squared_distance(nodes_[0].box.lo, nodes_[0].box.hi, p));
  while (!stack.empty()) {
    const auto [id, d_box] = stack.back();
    stack.pop_back();
    // Exact pruning, as in first_hit: a triangle's distance is raised to at
    // least its box's, which is >= every enclosing box's (monotone roundings).
    if (d_box > d_best) continue;
    const Node& node = nodes_[id];
    if (node.count > 0) {
      for (uint32_t s = node.first; s < node.first + node.count; ++s) {
        const auto& c = corners_[s];
        const Box tb = box_of(c);
        const double d_tri_box = box_squared_distance(tb.lo, tb.hi, p);
        if (d_tri_box > d_best) continue;  // cannot win, not even a tie
        const Vec3 q = closest_point_on_triangle(p, c[0], c[1], c[2]);
        const double d2 = std::max(squared_distance(p, q), d_tri_box);
        const uint32_t tri = order_[s];
        if (!best || d2 < d_best || (d2 == d_best && tri < best->triangle)) {
          best = ClosestPoint{tri, q, d2};
          d_best = d2;
        }
      }
      continue;
    }
    const uint32_t l = node.first, r = node.first + 1;
    const double dl = box_squared_distance(nodes_[l].box.lo, nodes_[l].box.hi, p);
    const double dr = box_squared_distance(nodes_[r].box.lo, nodes_[r].box.hi, p);
    // Nearer child on top of the stack; a child farther than the best so far
    // is not pushed at all.
    const bool near_l = dl <= d_best, near_r = dr <= d_best;
    if (dl <= dr) {
      if (near_r) stack.emplace_back(r, dr);
      if (near_l) stack.emplace_back(l, dl);
    } else {
      if (near_l) stack.emplace_back(l, dl);
      if (near_r) stack.emplace_back(r, dr);
    }
  }
  return best;
}

template <typename OnCrossing>
void TriangleTree::walk_ray_x(const Vec3& p, bool* on_surface, OnCrossing&& on_crossing) const {
  *on_surface = false;
  if (nodes_.empty()) return;
  // Every box the perturbed ray may cross contains (p.y, p.z) in its closed
  // (y, z) range and reaches x >= p.x; exact comparisons. Boxes containing p
  // are among them, so the same walk finds the triangles p lies on.
  auto reaches = [&](const Box& b) {
    return b.hi.x >= p.x && b.lo.y <= p.y && p.y <= b.hi.y && b.lo.z <= p.z && p.z <= b.hi.z;
  };
  std::vector<uint32_t> stack;
  stack.reserve(2 * static_cast<size_t>(depth_) + 2);
  if (reaches(nodes_[0].box)) stack.push_back(0);
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (node.count == 0) {
      if (reaches(nodes_[node.first].box)) stack.push_back(node.first);
      if (reaches(nodes_[node.first + 1].box)) stack.push_back(node.first + 1);
      continue;
    }
    for (uint32_t s = node.first; s < node.first + node.count; ++s) {
      if (degenerate_[s]) continue;
      const auto& c = corners_[s];
      if (!*on_surface && in_closed_box(c, p) && point_on_triangle(p, c[0], c[1], c[2])) {
        *on_surface = true;
      }
      const int st = x_crossing(s, p);
      if (st != 0) on_crossing(order_[s], st);
    }
  }
}

int TriangleTree::x_crossing(uint32_t s, const Vec3& p) const {
  const auto& c = corners_[s];
  // Vertical triangles (zero area in (y, z)) are never crossed by the
  // perturbed ray: it meets their projected segment nowhere.
  const int st = o2(c[0], c[1], c[2], 0);
  if (st == 0) return 0;
  if (perturbed_o2_yz(c[0], c[1], p) != st || perturbed_o2_yz(c[1], c[2], p) != st ||
      perturbed_o2_yz(c[2], c[0], p) != st) {
    return 0;
  }
  // orient3d(c, p + s e_x) = orient3d(c, p) + s n.x with sign(n.x) = st:
  // the plane lies ahead when orient3d(c, p) has the sign -st; zero means
  // p is on the closed triangle (side() finds that apart).
  return orient3d(c[0], c[1], c[2], p) == -st ? st : 0;
}

void TriangleTree::x_crossings_before(const Vec3& p, double x_end, const uint32_t* triangles,
                                      size_t count, std::vector<uint32_t>& crossed) const {
  crossed.clear();
  const Vec3 end{x_end, p.y, p.z};
  for (size_t i = 0; i < count; ++i) {
    const uint32_t s = slot_of_[triangles[i]];
    if (degenerate_[s]) continue;
    const int st = x_crossing(s, p);
    if (st == 0) continue;
    // Past the plane at `end` (the linear relation above at s = x_end - p.x):
    // the crossing lies before x_end.
    const auto& c = corners_[s];
    if (orient3d(c[0], c[1], c[2], end) == st) crossed.push_back(triangles[i]);
  }
}

void TriangleTree::ray_x(const Vec3& p, bool* on_surface, int* winding, int* parity) const {
  *winding = 0;
  *parity = 0;
  walk_ray_x(p, on_surface, [&](uint32_t, int st) {
    *winding += st;
    *parity ^= 1;
  });
}

void TriangleTree::x_crossings(const Vec3& p, std::vector<uint32_t>& crossed) const {
  crossed.clear();
  bool on = false;
  walk_ray_x(p, &on, [&](uint32_t triangle, int) { crossed.push_back(triangle); });
}

bool TriangleTree::crosses_odd(const Vec3& a, const Vec3& b) const {
  bool on = false;
  int wa = 0, wb = 0, pa = 0, pb = 0;
  ray_x(a, &on, &wa, &pa);
  ray_x(b, &on, &wb, &pb);
  return pa != pb;
}

Side TriangleTree::side(const Vec3& p) const {
  bool on = false;
  int winding = 0, parity = 0;
  ray_x(p, &on, &winding, &parity);
  if (on) return Side::kOnSurface;
  return parity ? Side::kInside : Side::kOutside;
}

int TriangleTree::winding_number(const Vec3& p) const {
  bool on = false;
  int winding = 0, parity = 0;
  ray_x(p, &on, &winding, &parity);
  return winding;
}

namespace {

constexpr double kFourPi = 4.0 * 3.14159265358979323846;

// Signed solid angle of the triangle c at p (Van Oosterom & Strackee 1983):
// tan(omega / 2) = det[a b d] / (|a||b||d| + (a.b)|d| + (a.d)|b| + (b.d)|a|)
// with a, b, d the corners relative to p; atan2 keeps the quadrant, so omega
// spans (-2 pi, 2 pi]. 0 at a corner or in the triangle's plane.
double solid_angle(const Vec3& p, const std::array<Vec3, 3>& c) {
  const Vec3 a = c[0] - p, b = c[1] - p, d = c[2] - p;
  const double la = norm(a), lb = norm(b), ld = norm(d);
  const double det = dot(a, cross(b, d));
  const double den = la * lb * ld + dot(a, b) * ld + dot(a, d) * lb + dot(b, d) * la;
  return 2.0 * std::atan2(det, den);
}

// moment += u v^T (row-major).
void add_outer(std::array<double, 9>& moment, const Vec3& u, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) moment[3 * i + j] += u[i] * v[j];
  }
}

// The symmetric pairs (j, k), j <= k, in the order of Expansion::second.
constexpr int kPairJ[6] = {0, 0, 0, 1, 1, 2}, kPairK[6] = {0, 1, 2, 1, 2, 2};
constexpr int kPair[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

// second[6i + jk] += a_i q_jk for a symmetric q given by its six pairs.
void add_second(std::array<double, 18>& second, const Vec3& a, const std::array<double, 6>& q) {
  for (int i = 0; i < 3; ++i) {
    for (int jk = 0; jk < 6; ++jk) second[6 * i + jk] += a[i] * q[jk];
  }
}

// Mean of d d^T over the triangle with corners u (relative to the centre):
// (sum_a u_a u_a^T + s s^T) / 12 with s = u_0 + u_1 + u_2 (exact for the
// linear parametrization; a point triangle gives u u^T).
std::array<double, 6> mean_outer(const std::array<Vec3, 3>& u) {
  const Vec3 s = u[0] + u[1] + u[2];
  std::array<double, 6> q{};
  for (int jk = 0; jk < 6; ++jk) {
    const int j = kPairJ[jk], k = kPairK[jk];
    q[jk] = (u[0][j] * u[0][k] + u[1][j] * u[1][k] + u[2][j] * u[2][k] + s[j] * s[k]) / 12.0;
  }
  return q;
}

}  // namespace

void TriangleTree::build_expansions() const {
  // Children come after their parent in nodes_, so one backward pass sees
  // both children of an inner node done. Leaves sum their triangles; an inner
  // node shifts its children's moments to its own centre (d = d_child + t,
  // t = c_child - c): sum a d^T = M_child + N t^T and
  // sum a d_j d_k = S_child + M_ij t_k + M_ik t_j + N_i t_j t_k.
  expansion_.assign(nodes_.size(), Expansion{});
  std::vector<double> area(nodes_.size(), 0.0);  // unsigned, weighs the centres
  for (size_t k = nodes_.size(); k-- > 0;) {
    const Node& node = nodes_[k];
    Expansion& e = expansion_[k];
    const Vec3 box_centre = 0.5 * (node.box.lo + node.box.hi);
    if (node.count > 0) {
      Vec3 weighted{0, 0, 0};
      for (uint32_t s = node.first; s < node.first + node.count; ++s) {
        const auto& c = corners_[s];
        const Vec3 a = 0.5 * cross(c[1] - c[0], c[2] - c[0]);
        const double len = norm(a);
        e.dipole += a;
        area[k] += len;
        weighted += (len / 3.0) * (c[0] + c[1] + c[2]);
      }
      e.centre = area[k] > 0.0 ? weighted / area[k] : box_centre;
      for (uint32_t s = node.first; s < node.first + node.count; ++s) {
        const auto& c = corners_[s];
        const Vec3 a = 0.5 * cross(c[1] - c[0], c[2] - c[0]);
        const std::array<Vec3, 3> u = {c[0] - e.centre, c[1] - e.centre, c[2] - e.centre};
        add_outer(e.moment, a, (u[0] + u[1] + u[2]) / 3.0);
        add_second(e.second, a, mean_outer(u));
        for (const Vec3& v : u) e.radius = std::max(e.radius, norm(v));
      }
      continue;
    }
    const double al = area[node.first], ar = area[node.first + 1];
    area[k] = al + ar;
    const Expansion& l = expansion_[node.first];
    const Expansion& r = expansion_[node.first + 1];
    e.centre = area[k] > 0.0 ? (al * l.centre + ar * r.centre) / area[k] : box_centre;
    double from_children = 0.0;
    for (const Expansion* child : {&l, &r}) {
      const Vec3 t = child->centre - e.centre;
      e.dipole += child->dipole;
      for (int i = 0; i < 9; ++i) e.moment[i] += child->moment[i];
      add_outer(e.moment, child->dipole, t);
      for (int i = 0; i < 3; ++i) {
        for (int jk = 0; jk < 6; ++jk) {
          const int j = kPairJ[jk], kk = kPairK[jk];
          e.second[6 * i + jk] += child->second[6 * i + jk] + child->moment[3 * i + j] * t[kk] +
                                  child->moment[3 * i + kk] * t[j] +
                                  child->dipole[i] * t[j] * t[kk];
        }
      }
      from_children = std::max(from_children, child->radius + norm(t));
    }
    // The children's spheres bound the corners, and so does the box (its
    // farthest corner from the centre); the smaller bound is kept.
    Vec3 far{0, 0, 0};
    for (int i = 0; i < 3; ++i) {
      far[i] = std::max(e.centre[i] - node.box.lo[i], node.box.hi[i] - e.centre[i]);
    }
    e.radius = std::min(from_children, norm(far));
  }
}

double TriangleTree::generalized_winding_number(const Vec3& p, double accuracy) const {
  if (nodes_.empty()) return 0.0;
  std::call_once(*expansions_once_, [this] { build_expansions(); });
  // Compared squared; infinity * 0 is NaN and never compares greater, so an
  // infinite accuracy descends everywhere.
  const double beta = accuracy < 1.0 ? 1.0 : accuracy;
  const double beta2 = beta * beta;
  double omega = 0.0;  // sum of solid angles
  std::vector<uint32_t> stack;
  stack.reserve(2 * static_cast<size_t>(depth_) + 2);
  stack.push_back(0);
  while (!stack.empty()) {
    const uint32_t id = stack.back();
    stack.pop_back();
    const Expansion& e = expansion_[id];
    const Vec3 r = e.centre - p;  // from p to the sources
    const double d2 = squared_norm(r);
    if (d2 > beta2 * (e.radius * e.radius) && d2 > 0.0) {
      // Each area element a at x contributes a.g(x - p), g(r) = r / |r|^3;
      // Taylor in d = x - centre about r = centre - p, with the moments:
      // N.g + M_ij dg_i/dr_j + S_ijk d2g_i/dr_j dr_k / 2, where
      // dg_i/dr_j = delta_ij / |r|^3 - 3 r_i r_j / |r|^5 and
      // d2g_i/dr_j dr_k = -3 (delta_ij r_k + delta_ik r_j + delta_jk r_i) / |r|^5
      //                   + 15 r_i r_j r_k / |r|^7.
      const double inv2 = 1.0 / d2, inv3 = inv2 / std::sqrt(d2);
      const auto& m = e.moment;
      const auto& q = e.second;
      double rmr = 0.0, a = 0.0, b = 0.0, c = 0.0;
      for (int i = 0; i < 3; ++i) {
        rmr += r[i] * (m[3 * i] * r[0] + m[3 * i + 1] * r[1] + m[3 * i + 2] * r[2]);
        const double* qi = &q[6 * i];
        for (int k = 0; k < 3; ++k) a += r[k] * qi[kPair[i][k]];
        b += r[i] * (qi[0] + qi[3] + qi[5]);
        const double rqr = qi[0] * r[0] * r[0] + qi[3] * r[1] * r[1] + qi[5] * r[2] * r[2] +
                           2.0 * (qi[1] * r[0] * r[1] + qi[2] * r[0] * r[2] + qi[4] * r[1] * r[2]);
        c += r[i] * rqr;
      }
      const double order0 = dot(e.dipole, r);
      const double order1 = (m[0] + m[4] + m[8]) - 3.0 * rmr * inv2;
      const double order2 = 0.5 * (-3.0 * (2.0 * a + b) + 15.0 * c * inv2) * inv2;
      omega += (order0 + order1 + order2) * inv3;
      continue;
    }
    const Node& node = nodes_[id];
    if (node.count > 0) {
      for (uint32_t s = node.first; s < node.first + node.count; ++s) {
        omega += solid_angle(p, corners_[s]);
      }
      continue;
    }
    stack.push_back(node.first + 1);
    stack.push_back(node.first);
  }
  return omega / kFourPi;
}

}  // namespace tessa::geometry
