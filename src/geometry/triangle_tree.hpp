// An axis-aligned bounding box tree over a triangle soup, with the queries the
// polyhedral domain oracle needs: first hit of a segment or ray, crossing
// counts, closest point and an exact inside test (geometry layer; the coming
// PolyhedralDomain in src/domain/ builds on it), and the generalized winding
// number of the robust mode (src/domain/robust_surface.cpp).
//
// Which triangles a segment, a ray or a point meets is decided with the exact
// predicates of predicates.hpp; only the returned intersection points,
// parameters and distances are computed in double. Degenerate conventions:
//
// - Segments and rays meet CLOSED triangles: a segment through an edge or a
//   vertex meets every triangle sharing it, a segment in a triangle's plane
//   meets it when it touches the closed triangle, an endpoint on a triangle
//   meets it. Hence a segment from a point inside a closed surface to a point
//   outside always reports a hit (it must touch the surface's point set, and
//   every surface point lies in some closed triangle). A touching segment (one
//   that grazes a vertex without crossing) reports a hit too.
// - Triangles whose three vertices are collinear (exactly) are never met by a
//   segment or ray and take no part in inside(); in a closed surface their
//   points lie on the edges of their non-degenerate neighbours. closest_point
//   handles them (as their edges).
// - side() decides with a ray from p towards +x whose origin is perturbed
//   symbolically to (p.x, p.y + eps, p.z + eps^2) (simulation of simplicity,
//   Edelsbrunner & Muecke 1990): the perturbed ray never passes through an
//   edge or vertex in the (y,z) projection, so every crossing is a transversal
//   crossing of one triangle's interior and parity (or the signed count, the
//   winding number) is exact. A point exactly on a (closed, non-degenerate)
//   triangle is reported as Side::kOnSurface, tested exactly. Chosen over
//   the generalized winding number (Jacobson, Kavan & Sorkine-Hornung,
//   "Robust inside-outside segmentation using generalized winding numbers",
//   2013) because it needs orient3d/orient2d signs and coordinate comparisons
//   only, so it is exact up to the surface itself, where a sum of solid angles
//   (atan2 in double) is only reliable at some distance from it. The price:
//   it assumes a closed surface (an open one gives a direction-dependent
//   answer), where the winding number degrades gracefully.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "geometry/vec3.hpp"

namespace tessa::geometry {

// Where a segment or ray first meets the surface. `t` is the parameter along
// a + t (b - a) (segments, in [0, 1]) or origin + t direction (rays, >= 0),
// computed in double (and raised to the entry of the triangle's bounding box
// when rounding put it below, which keeps the tree's pruning exact); `point` is
// a + t (b - a) moved to the nearest point of the closed triangle.
struct SurfaceHit {
  uint32_t triangle = 0;
  Vec3 point;
  double t = 0.0;
};

// The nearest point of the surface to a query point. `squared_distance` is
// |p - point|^2 in double, raised (by rounding-sized amounts at most) to the
// distance of the triangle's bounding box when that is larger, which keeps the
// tree's pruning exact.
struct ClosestPoint {
  uint32_t triangle = 0;
  Vec3 point;
  double squared_distance = 0.0;
};

enum class Side { kOutside, kInside, kOnSurface };

// Nearest point of the closed triangle (a, b, c) to p, in double; robust for
// degenerate triangles (collinear or repeated vertices: nearest point of the
// edges). Exposed for the tests and the oracle's projection.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Exact: does the closed segment [a, b] meet the closed triangle (t0, t1, t2)?
// (Conventions above; a == b is a point query; collinear triangles: false.)
bool segment_meets_triangle(const Vec3& a, const Vec3& b, const Vec3& t0, const Vec3& t1,
                            const Vec3& t2);
// Exact: does the ray from origin through `through` (origin != through) meet
// the closed triangle?
bool ray_meets_triangle(const Vec3& origin, const Vec3& through, const Vec3& t0, const Vec3& t1,
                        const Vec3& t2);
// Exact: does p lie on the closed triangle (collinear triangles: false)?
bool point_on_triangle(const Vec3& p, const Vec3& t0, const Vec3& t1, const Vec3& t2);

class TriangleTree {
 public:
  using Triangle = std::array<uint32_t, 3>;

  // How a node's triangles are split, always along the longest axis of their
  // centroids' box: at the median centroid (balanced, depth
  // ceil(log2(n / kLeafSize)) + 1), or by the binned surface area heuristic
  // (falls back to the median when a side would hold less than 1/16). Both
  // build in O(n log n); bench/bench_triangle_tree compares them.
  enum class Split { kMedian, kBinnedSah };

  // Builds the tree over the soup (indices must be < points.size() and points
  // inside the predicates' supported range, see in_supported_range; throws
  // InputError naming the point or triangle otherwise, LimitError past 2^31
  // triangles). Queries are exact for query points in that range too.
  // Top-down; leaves hold at most kLeafSize triangles. The answers do not
  // depend on `split` (only the speed does).
  TriangleTree(std::vector<Vec3> points, std::vector<Triangle> triangles,
               Split split = Split::kMedian);

  // First triangle met by the closed segment a -> b (smallest t, then smallest
  // triangle id), or nullopt.
  std::optional<SurfaceHit> first_hit(const Vec3& a, const Vec3& b) const;
  // The same over the listed triangle ids only (repeats allowed), with the
  // same per-triangle answer: first_hit's own when the list holds every
  // triangle the segment meets (a grid's candidates near the segment).
  std::optional<SurfaceHit> first_hit_among(const Vec3& a, const Vec3& b, const uint32_t* triangles,
                                            size_t count) const;
  // Same for the ray from origin along direction (non-zero, finite). The ray is
  // the one from origin through origin + direction (that point rounded once),
  // so that the exact predicates see two points; t is along that rounded
  // direction. nullopt when origin + direction rounds to origin.
  std::optional<SurfaceHit> ray_first_hit(const Vec3& origin, const Vec3& direction) const;
  // Number of triangles the closed segment meets (closed convention: a segment
  // through an edge counts both triangles, through a vertex every triangle
  // around it, a grazing touch counts). So it over-counts at edges and
  // vertices: a thin-wall test wants count >= 2 together with crosses_odd,
  // or a segment moved off the degeneracy.
  size_t count_crossings(const Vec3& a, const Vec3& b) const;
  // Exact: do a and b lie on different sides of the closed surface? The parity
  // of side()'s perturbed rays from a and b; a point on the surface takes the
  // side of its perturbed copy (p.x, p.y + eps, p.z + eps^2), so the answer is
  // defined and consistent for every pair.
  bool crosses_odd(const Vec3& a, const Vec3& b) const;

  // Nearest surface point (smallest squared distance, then smallest triangle
  // id); nullopt for an empty soup.
  std::optional<ClosestPoint> closest_point(const Vec3& p) const;

  // Exact side of p for a closed surface (see the conventions above).
  Side side(const Vec3& p) const;
  bool inside(const Vec3& p) const { return side(p) == Side::kInside; }
  // Signed crossings of side()'s perturbed ray: +1 for each triangle it leaves
  // through (normal (t1-t0)x(t2-t0) along +x), -1 for each it enters. For a
  // closed surface oriented outwards: 1 inside, 0 outside. Meaningless (any
  // value) for a point on the surface.
  int winding_number(const Vec3& p) const;
  // The triangles side()'s perturbed ray from p crosses (in no particular
  // order; each once), for domains that find a point's subdomain from the
  // parity of each subdomain's boundary triangles. `crossed` is cleared first.
  void x_crossings(const Vec3& p, std::vector<uint32_t>& crossed) const;
  // The same over the listed triangle ids (no repeats), keeping the crossings
  // before x = x_end (> p.x): x_crossings' answer on the ray's part up to
  // x_end when the list holds every triangle that part may cross and no
  // triangle passes through (x_end, p.y, p.z) (a point of a grid cell no
  // triangle comes near).
  void x_crossings_before(const Vec3& p, double x_end, const uint32_t* triangles, size_t count,
                          std::vector<uint32_t>& crossed) const;

  size_t triangle_count() const { return triangles_.size(); }
  size_t node_count() const { return nodes_.size(); }
  int depth() const { return depth_; }

  static constexpr uint32_t kLeafSize = 4;

  // The generalized winding number at p (Jacobson, Kavan & Sorkine-Hornung
  // 2013): the sum of the triangles' signed solid angles at p over 4 pi, each
  // by Van Oosterom & Strackee's formula ("The solid angle of a plane
  // triangle", 1983) with atan2; positive for a triangle whose normal
  // (t1-t0)x(t2-t0) points away from p. A closed surface oriented outwards
  // gives 1 inside, 0 outside; an open one, non-integers in between; a soup
  // counts overlaps (two copies: 2 inside). Unlike side() it is computed in
  // double and unreliable within rounding distance of the surface (a point on
  // a triangle gets that triangle's 0, not its +-1/2).
  //
  // Fast by the hierarchical approximation of Barill, Dickson, Schmidt, Levin
  // & Jacobson, "Fast winding numbers for soups and clouds" (2018): a node
  // whose expansion centre is farther from p than `accuracy` times its radius
  // (every corner below lies within the radius) is taken as its dipole
  // expansion to second order (the area-vector sum and its first and second
  // moments, built with the tree), other nodes are descended, leaves summed exactly. Larger
  // `accuracy` is slower and closer to the exact sum; infinity gives the
  // exact sum; values below 1 (where the expansion diverges) are taken as 1.
  // Thread-safe for concurrent calls; 0 for an empty soup. Measured accuracy
  // and speed: tests/geometry/winding_number_test.cpp and docs/surfaces.md.
  double generalized_winding_number(const Vec3& p, double accuracy = 2.0) const;

  // Calls visit(i, j) once for every pair of distinct triangle ids whose
  // bounding boxes meet (closed boxes: touching counts), i and j in no
  // particular order, pairs in no particular order (deterministic for a given
  // tree). Exact: the boxes are those of the corners' coordinates, compared
  // without rounding, so every pair of triangles that meet is visited. A
  // simultaneous descent of the tree against itself with an explicit stack;
  // the surface checks find self-intersection candidates with it.
  template <typename Visit>
  void for_each_overlapping_pair(Visit&& visit) const;

 private:
  struct Box {
    Vec3 lo, hi;
  };
  // Flat node: an inner node's children are nodes [first, first + 1]; a
  // leaf's triangles are slots [first, first + count) of order_/corners_.
  struct Node {
    Box box;
    uint32_t first = 0;
    uint32_t count = 0;  // 0 for inner nodes
  };
  uint32_t sah_split(uint32_t begin, uint32_t end, int axis, const Box& cbox,
                     const std::vector<Vec3>& centroid, const std::vector<Box>& tri_box);
  // Bounding box of exact corner coordinates (min/max round nothing).
  static Box box_of(const std::array<Vec3, 3>& c);
  // into becomes the box of into and b (exact: min/max round nothing).
  static void extend(Box& into, const Box& b);
  // Sum of the box's side lengths (which of two boxes is larger, roughly).
  static double half_extent_sum(const Box& b) {
    return (b.hi.x - b.lo.x) + (b.hi.y - b.lo.y) + (b.hi.z - b.lo.z);
  }
  template <typename Visit>
  void for_each_candidate_on_line(const Vec3& a, const Vec3& w, double t_max, const double* t_best,
                                  Visit&& visit) const;
  std::optional<SurfaceHit> first_hit_impl(const Vec3& a, const Vec3& b, bool ray) const;
  // One candidate slot of first_hit_impl: kept in `best` when it is met
  // earlier (then smaller id) than what best holds.
  void consider_hit(uint32_t slot, const Vec3& a, const Vec3& b, bool ray,
                    std::optional<SurfaceHit>& best, double& t_best) const;
  // side(), winding_number() and x_crossings() share one traversal, which
  // calls on_crossing(triangle id, sign) for each triangle crossed.
  template <typename OnCrossing>
  void walk_ray_x(const Vec3& p, bool* on_surface, OnCrossing&& on_crossing) const;
  void ray_x(const Vec3& p, bool* on_surface, int* winding, int* parity) const;
  // The perturbed ray from p crosses slot s: the sign of the triangle's
  // normal along x (+1 leaving, -1 entering), else 0.
  int x_crossing(uint32_t slot, const Vec3& p) const;

  std::vector<Vec3> points_;
  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
  std::vector<uint32_t> order_;               // slot -> triangle id
  std::vector<std::array<Vec3, 3>> corners_;  // slot -> vertex coordinates
  std::vector<uint8_t> degenerate_;           // slot -> collinear vertices
  std::vector<uint32_t> slot_of_;             // triangle id -> slot
  int depth_ = 0;

  // The far field of a node for generalized_winding_number, about the
  // area-weighted centroid `centre` of its triangles: with a_t the area
  // vector (t1-t0)x(t2-t0)/2 and d = x - centre over triangle t, the zeroth,
  // first and second moments sum_t a_t (`dipole`), sum_t a_t mean_t(d)^T
  // (`moment`, row-major [3i+j]) and sum_t a_t mean_t(d_j d_k) (`second`,
  // [6i + jk], jk the symmetric pair 00 01 02 11 12 22); `radius` bounds the
  // distance from centre to every corner below. Per node, built with it.
  struct Expansion {
    Vec3 centre, dipole;
    std::array<double, 9> moment{};
    std::array<double, 18> second{};
    double radius = 0.0;
  };
  // Built on the first winding-number query (once, thread-safely): the other
  // users of the tree (the polyhedral domain) never pay for them.
  void build_expansions() const;
  mutable std::vector<Expansion> expansion_;
  mutable std::unique_ptr<std::once_flag> expansions_once_ = std::make_unique<std::once_flag>();
};

template <typename Visit>
void TriangleTree::for_each_overlapping_pair(Visit&& visit) const {
  if (nodes_.empty()) return;
  auto meet = [](const Box& a, const Box& b) {
    return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y &&
           a.lo.z <= b.hi.z && b.lo.z <= a.hi.z;
  };
  // Pairs of nodes whose triangles may overlap; (n, n) stands for the pairs
  // inside node n.
  std::vector<std::pair<uint32_t, uint32_t>> stack;
  stack.reserve(4 * static_cast<size_t>(depth_) + 4);
  stack.emplace_back(0, 0);
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    const Node& na = nodes_[a];
    const Node& nb = nodes_[b];
    if (a == b) {
      if (na.count > 0) {
        for (uint32_t s = na.first; s < na.first + na.count; ++s) {
          const Box bs = box_of(corners_[s]);
          for (uint32_t r = s + 1; r < na.first + na.count; ++r) {
            if (meet(bs, box_of(corners_[r]))) visit(order_[s], order_[r]);
          }
        }
        continue;
      }
      const uint32_t l = na.first, r = na.first + 1;
      stack.emplace_back(l, l);
      stack.emplace_back(r, r);
      if (meet(nodes_[l].box, nodes_[r].box)) stack.emplace_back(l, r);
      continue;
    }
    if (na.count > 0 && nb.count > 0) {
      for (uint32_t s = na.first; s < na.first + na.count; ++s) {
        const Box bs = box_of(corners_[s]);
        if (!meet(bs, nb.box)) continue;
        for (uint32_t r = nb.first; r < nb.first + nb.count; ++r) {
          if (meet(bs, box_of(corners_[r]))) visit(order_[s], order_[r]);
        }
      }
      continue;
    }
    // Descend the inner node (the larger box when both are inner nodes).
    const bool split_a =
        nb.count > 0 || (na.count == 0 && half_extent_sum(na.box) >= half_extent_sum(nb.box));
    const uint32_t split = split_a ? a : b, other = split_a ? b : a;
    const Node& ns = nodes_[split];
    for (uint32_t c = ns.first; c < ns.first + 2; ++c) {
      if (meet(nodes_[c].box, nodes_[other].box)) stack.emplace_back(c, other);
    }
  }
}

}  // namespace tessa::geometry
