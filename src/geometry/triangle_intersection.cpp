// Exact tests of two closed triangles against each other (geometry layer).
//
// The reduction used throughout: two closed triangles meet iff an edge of one
// meets the other. (Not coplanar: both cut the line of the two planes in an
// interval whose endpoints lie on their edges, and two overlapping intervals
// share an endpoint of one of them. Coplanar: two convex polygons that meet
// either cross at their boundaries or one holds the other, edges included.)
#include "geometry/triangle_intersection.hpp"

#include <cmath>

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

// The 2D pre-tests below: a projection on a coordinate plane maps a common
// point of two triangles to a common point of their images, so images that do
// not meet prove the triangles do not. They cost orient2d signs (settled by
// the filter but for real 2D degeneracies), where the plane tests would pay
// the exact stage of orient3d for every coplanar pair: flat faces of many
// triangles, as CAD surfaces have, would otherwise cost several times more.

// A coordinate plane on which the triangle keeps a non-zero area (the normal's
// dominant axis first), and the sign of that area; -1 for a collinear one.
int proper_projection(const Vec3& a, const Vec3& b, const Vec3& c, int* sign) {
  const Vec3 n = cross(b - a, c - a);
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::fabs(n[i]) > std::fabs(n[k])) k = i;
  }
  for (int d = 0; d < 3; ++d) {
    const int drop = (k + d) % 3;
    *sign = orient2d_projected(a, b, c, drop);
    if (*sign != 0) return drop;
  }
  return -1;
}

// Exact, in projection `drop`, for (p0, p1, p2) of area sign s != 0: does one
// of its edges have q0, q1 and q2 strictly on its far side?
bool an_edge_separates(const Vec3& p0, const Vec3& p1, const Vec3& p2, int s, const Vec3& q0,
                       const Vec3& q1, const Vec3& q2, int drop) {
  const Vec3* p[3] = {&p0, &p1, &p2};
  for (int i = 0; i < 3; ++i) {
    const Vec3& u = *p[i];
    const Vec3& v = *p[(i + 1) % 3];
    if (orient2d_projected(u, v, q0, drop) * s < 0 && orient2d_projected(u, v, q1, drop) * s < 0 &&
        orient2d_projected(u, v, q2, drop) * s < 0) {
      return true;
    }
  }
  return false;
}

// Exact: are the images of the two triangles disjoint on the plane where the
// first keeps its area? (Separating axis theorem: two disjoint triangles of
// the plane are strictly separated by the line of an edge of one of them.)
bool projections_apart(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0,
                       const Vec3& q1, const Vec3& q2) {
  int sp = 0;
  const int drop = proper_projection(p0, p1, p2, &sp);
  if (drop < 0) return false;
  if (an_edge_separates(p0, p1, p2, sp, q0, q1, q2, drop)) return true;
  const int sq = orient2d_projected(q0, q1, q2, drop);
  return sq != 0 && an_edge_separates(q0, q1, q2, sq, p0, p1, p2, drop);
}

// Exact, in projection `drop`, for the cone from v spanned by a1, a2 with
// area sign s != 0: is x in the closed cone?
bool in_cone_2d(const Vec3& v, const Vec3& a1, const Vec3& a2, int s, const Vec3& x, int drop) {
  return orient2d_projected(v, a1, x, drop) * s >= 0 && orient2d_projected(v, x, a2, drop) * s >= 0;
}

// Exact: do the images of the triangles (v, p1, p2) and (v, q1, q2) meet only
// at v, on the plane where the first keeps its area? The triangles are
// star-shaped from v, so their images meet elsewhere iff their cones at v
// share a ray, iff a side of one cone lies in the other.
bool projections_meet_at_vertex_only(const Vec3& v, const Vec3& p1, const Vec3& p2, const Vec3& q1,
                                     const Vec3& q2) {
  int sp = 0;
  const int drop = proper_projection(v, p1, p2, &sp);
  if (drop < 0) return false;
  const int sq = orient2d_projected(v, q1, q2, drop);
  if (sq == 0) return false;  // the second is seen edge-on: no conclusion
  return !in_cone_2d(v, p1, p2, sp, q1, drop) && !in_cone_2d(v, p1, p2, sp, q2, drop) &&
         !in_cone_2d(v, q1, q2, sq, p1, drop) && !in_cone_2d(v, q1, q2, sq, p2, drop);
}

}  // namespace

bool triangles_meet(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& q0, const Vec3& q1,
                    const Vec3& q2) {
  if (projections_apart(p0, p1, p2, q0, q1, q2)) return false;
  // Apart in one plane's sense.
  if (strictly_one_side(p0, p1, p2, q0, q1, q2)) return false;
  if (strictly_one_side(q0, q1, q2, p0, p1, p2)) return false;
  return segment_meets_triangle(p0, p1, q0, q1, q2) || segment_meets_triangle(p1, p2, q0, q1, q2) ||
         segment_meets_triangle(p2, p0, q0, q1, q2) || segment_meets_triangle(q0, q1, p0, p1, p2) ||
         segment_meets_triangle(q1, q2, p0, p1, p2) || segment_meets_triangle(q2, q0, p0, p1, p2);
}

bool triangles_meet_beyond_vertex(const Vec3& v, const Vec3& p1, const Vec3& p2, const Vec3& q1,
                                  const Vec3& q2) {
  if (projections_meet_at_vertex_only(v, p1, p2, q1, q2)) return false;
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
  // Folded iff coplanar with p and q on the same side of uv. On a plane where
  // (u, v, p) keeps its area, q on the other side or on the line of uv rules
  // out both (coplanar, q would be on the line: (u, v, q) is no triangle),
  // without the exact orient3d a flat pair needs.
  int sp = 0;
  const int drop = proper_projection(u, v, p, &sp);
  if (drop < 0) return false;  // (u, v, p) collinear: not a triangle this test accepts
  if (orient2d_projected(u, v, q, drop) != sp) return false;
  // Same side: folded iff coplanar (two half-planes bounded by one line in
  // different planes meet on that line only).
  return orient3d(u, v, p, q) == 0;
}

}  // namespace tessa::geometry
