// Exact tests of two closed triangles against each other (geometry layer).
//
// The reduction used throughout: two closed triangles meet iff an edge of one
// meets the other. (Not coplanar: both cut the line of the two planes in an
// interval whose endpoints lie on their edges, and two overlapping intervals
// share an endpoint of one of them. Coplanar: two convex polygons that meet
// either cross at their boundaries or one holds the other, edges included.)
#include "geometry/triangle_intersection.hpp"

#include "geometry/predicates.hpp"
#include "geometry/triangle_tree.hpp"

namespace tessa::geometry {
namespace {

// True when a, b and c lie strictly on one side of the plane (t0, t1, t2).
bool strictly_one_side(const Vec3& t0, const Vec3& t1, const Vec3& t2, const Vec3& a, const Vec3& b,
                       const Vec3& c) {
  const int sa = orient3d(t0, t1, t2, a);
  if (sa == 0) return false;
  return orient3d(t0, t1, t2, b) == sa && orient3d(t0, t1, t2, c) == sa;
}

}  // namespace

bool triangles_meet(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0, const Vec3& q1,
                    const Vec3& q2) {
  // The common case, far apart in one plane's sense, first.
  if (strictly_one_side(p0, p1, p2, q0, q1, q2)) return false;
  if (strictly_one_side(q0, q1, q2, p0, p1, p2)) return false;
  return segment_meets_triangle(p0, p1, q0, q1, q2) || segment_meets_triangle(p1, p2, q0, q1, q2) ||
         segment_meets_triangle(p2, p0, q0, q1, q2) || segment_meets_triangle(q0, q1, p0, p1, p2) ||
         segment_meets_triangle(q1, q2, p0, p1, p2) || segment_meets_triangle(q2, q0, p0, p1, p2);
}

bool triangles_meet_beyond_vertex(const Vec3& v, const Vec3& p1, const Vec3& p2, const Vec3& q1,
                                  const Vec3& q2) {
  // Both triangles' far corners strictly on one side of the other's plane:
  // that plane holds v only.
  const int s1 = orient3d(v, p1, p2, q1);
  if (s1 != 0 && orient3d(v, p1, p2, q2) == s1) return false;
  const int s2 = orient3d(v, q1, q2, p1);
  if (s2 != 0 && orient3d(v, q1, q2, p2) == s2) return false;
  // The intersection is convex and holds v; when it holds more, its other
  // extreme point lies on the edge opposite v in one of them (the edges from
  // v leave v in their own direction and meet the other triangle's edges
  // from v only at v, or along a common ray whose nearer end is p_i or q_i).
  return segment_meets_triangle(p1, p2, v, q1, q2) || segment_meets_triangle(q1, q2, v, p1, p2);
}

bool triangles_meet_beyond_edge(const Vec3& u, const Vec3& v, const Vec3& p, const Vec3& q) {
  // Not coplanar: two half-planes bounded by the same line in different
  // planes meet on that line only.
  if (orient3d(u, v, p, q) != 0) return false;
  // Coplanar: folded iff p and q are on the same side of uv, in a projection
  // that keeps the (non-degenerate) triangle's area.
  for (int drop = 0; drop < 3; ++drop) {
    const int sp = orient2d_projected(u, v, p, drop);
    if (sp != 0) return orient2d_projected(u, v, q, drop) == sp;
  }
  return false;  // (u, v, p) collinear: not a triangle this test accepts
}

}  // namespace tessa::geometry
